// lodlab core: each measure's term (Ng & Wong §4, docs/measures.md) and the blended cost (§6).
#include "simplify/measure_terms.h"

#include <algorithm>
#include <cmath>

namespace lod {
namespace detail {

namespace {

// In the paper's names (Fig. 3): v1 = v (removed), v6 = w (target), v2 = a, v3 = b;
// u1 = v1 - v2, u2 = v1 - v3, u3 = v6 - v1.

// Eq. 1 as the prose of §4.1 reads it: "the summation of the average length of the triangle t132
// and the length of the edge e16" (our default reading).
// |u1|, |u2| do not depend on the target and |u3| not on the triangle: all three are cached.
double dclod(const Survivor& s) { return s.theta * (0.5 * (s.fan->l_va + s.fan->l_vb) + s.l_vw); }

// Eq. 1 as printed, |0.5 (u1 + u2) + u3|, which equals |w - (a + b)/2|: v drops out.
double dclod_printed(const Survivor& s) {
    Vec3 u1 = s.pv - s.fan->pa, u2 = s.pv - s.fan->pb, u3 = s.pw - s.pv;
    return s.theta * length(0.5 * (u1 + u2) + u3);
}

// Eq. 3: theta |v1 - c|; our reading: c is the centroid of the base triangle T'_k = (w, a, b)
// (Fig. 6), since the printed (v1 + v2 + v3)/3 ignores the target.
double tclod(const Survivor& s) {
    Vec3 c = (1.0 / 3.0) * (s.pw + s.fan->pa + s.fan->pb);
    return s.theta * length(s.pv - c);
}

// Eq. 3 as printed: c = (v1 + v2 + v3)/3, the centroid of the old triangle.
double tclod_printed(const Survivor& s) {
    Vec3 c = (1.0 / 3.0) * (s.pv + s.fan->pa + s.fan->pb);
    return s.theta * length(s.pv - c);
}

// Eq. 5: theta |(u1 x u2) . w|, u1 = v6 - v2, u2 = v3 - v2, w = v1 - v2 (6 x the volume).
double vollod(const Survivor& s) {
    Vec3 a = s.fan->pa, b = s.fan->pb;
    return s.theta * std::fabs(dot(cross(s.pw - a, b - a), s.pv - a));
}

// Eq. 7: d_k = |v . n|, the distance from v1 to the plane of the new triangle. The three readings
// differ only in the silhouette weight C(x/2) and where it applies.
double plane_distance(const Survivor& s) { return std::fabs(dot(s.pv - s.fan->pa, s.n_new)); }
// ... times C(phi_v / 2) of the vertex, applied to the sum (MeasureTerm::silhouette_weight)
double pvlod(const Survivor& s) { return plane_distance(s); }
// ... with x = theta_k of Eq. 1, per triangle
double pvlod_theta(const Survivor& s) { return plane_distance(s) * cos_taylor4(0.5 * s.theta); }
// ... with x = the fan's corner angle at v, per triangle
double pvlod_corner(const Survivor& s) { return plane_distance(s) * s.fan->corner; }

// Reconstruction of Hussain et al. 2003a: theta times the mean of the triangles' mean edge
// lengths before and after.
double fmlod(const Survivor& s) {
    const FanEntry& f = *s.fan;
    double l_old = (f.l_va + f.l_vb + f.l_ab) / 3.0;
    double l_new = (length(f.pa - s.pw) + length(f.pb - s.pw) + f.l_ab) / 3.0;
    return s.theta * 0.5 * (l_old + l_new);
}

// Reconstruction of Hussain et al. 2004: theta times the mean area before and after.
double melod(const Survivor& s) { return s.theta * 0.5 * (s.fan->area_old + s.area_new); }

// Reconstruction of Hussain et al. 2003b: theta times the area of the new triangle.
double fmslod(const Survivor& s) { return s.theta * s.area_new; }

// The terms every measure shares, of the survivor T_k -> T'_k = (w, a, b).
inline void fill_survivor(const FanEntry& f, Survivor& sv) {
    Vec3 c_new = cross(f.pa - sv.pw, f.pb - sv.pw);
    double len = length(c_new); // one square root for the area and the normal
    sv.fan = &f;
    sv.area_new = 0.5 * len;
    sv.n_new = len > 0 ? (1.0 / len) * c_new : Vec3{};
    sv.theta = 1.0 - dot(f.n_old, sv.n_new);
}

template <TermFn Term> double fan_sum(const FanEntry* f, const FanEntry* end, Survivor& sv, uint32_t w) {
    double s = 0;
    for (; f != end; ++f) {
        if (f->a == w || f->b == w) continue; // the triangle vanishes
        fill_survivor(*f, sv);
        s += Term(sv);
    }
    return s;
}

#define LODLAB_TERM(fn) fn, &fan_sum<fn>

// One row a measure, in Measure id order: what it is called and where it comes from
// (MeasureInfo), then its term. Table 1 of the paper gives DCLOD 1, TCLOD 15, VolLOD 16000,
// PVLOD 2; it gives no ratio for the three older measures or QSlim: 1 is our choice (use
// --ratios auto to balance). Adding a measure: its enum id in lodlab/measures.h, its function
// above, its row here.
const MeasureTerm kMeasureTerms[] = {
    {Measure::DCLOD,
     {"dclod", "DCLOD", "Ng & Wong Eq. 1 (Centre), Eq. 2 (Boundary)",
      "sum theta_k (0.5(|u1|+|u2|) + |u3|): the prose, 'average length of the triangle plus the edge'", false, 1.0,
      Measure::DCLOD},
     LODLAB_TERM(dclod),
     false,
     kNeedsEdgeLengths},
    {Measure::TCLOD,
     {"tclod", "TCLOD", "Ng & Wong Eq. 3 (Centre), Eq. 4 (Boundary)",
      "sum theta_k |v - c'_k|, c'_k the centroid of the base triangle (w+a+b)/3 (Fig. 6)", false, 15.0, Measure::TCLOD},
     LODLAB_TERM(tclod),
     false,
     0},
    {Measure::VolLOD,
     {"vollod", "VolLOD", "Ng & Wong Eq. 5 (Centre), Eq. 6 (Boundary)",
      "sum theta_k |((w-a) x (b-a)) . (v-a)| (6 x the tetrahedron's volume)", false, 16000.0, Measure::VolLOD},
     LODLAB_TERM(vollod),
     false,
     0},
    {Measure::PVLOD,
     {"pvlod", "PVLOD", "Ng & Wong Eq. 7 (Centre), Eq. 8 (Boundary)",
      "C(phi_v/2) sum d_k, phi_v Low & Tan's largest angle between two edges at v", false, 2.0, Measure::PVLOD},
     LODLAB_TERM(pvlod),
     true,
     0},
    {Measure::FMLOD,
     {"fmlod", "FMLOD (reconstruction)", "Hussain et al. 2003a, reconstructed",
      "sum theta_k (L_k + L'_k)/2, L the mean edge length", true, 1.0, Measure::FMLOD},
     LODLAB_TERM(fmlod),
     false,
     kNeedsEdgeLengths},
    {Measure::MELOD,
     {"melod", "MELOD (reconstruction)", "Hussain et al. 2004, reconstructed", "sum theta_k (A_k + A'_k)/2", true, 1.0,
      Measure::MELOD},
     LODLAB_TERM(melod),
     false,
     0},
    {Measure::FMSLOD,
     {"fmslod", "FMSLOD (reconstruction)", "Hussain et al. 2003b, reconstructed", "sum theta_k A'_k", true, 1.0,
      Measure::FMSLOD},
     LODLAB_TERM(fmslod),
     false,
     0},
    {Measure::QEM,
     {"qem", "QEM (QSlim)", "Garland & Heckbert 1997", "quadric error, full edge collapse, optimal placement", false,
      1.0, Measure::QEM},
     nullptr,
     nullptr,
     false,
     0}, // Garland & Heckbert's quadric: see CostModel::costs
    {Measure::DCLODPrinted,
     {"dclod-printed", "DCLOD (printed)", "Ng & Wong Eq. 1 as printed",
      "sum theta_k |0.5(u1+u2) + u3| = |w - (a+b)/2|: v drops out", false, 1.0, Measure::DCLOD},
     LODLAB_TERM(dclod_printed),
     false,
     0},
    {Measure::TCLODPrinted,
     {"tclod-printed", "TCLOD (printed)", "Ng & Wong Eq. 3 as printed", "sum theta_k |v - (v+a+b)/3|", false, 15.0,
      Measure::TCLOD},
     LODLAB_TERM(tclod_printed),
     false,
     0},
    {Measure::PVLODTheta,
     {"pvlod-theta", "PVLOD (theta)", "Ng & Wong Eq. 7, theta of Eq. 1",
      "sum d_k C(theta_k/2), theta_k = 1 - n_k . n'_k", false, 2.0, Measure::PVLOD},
     LODLAB_TERM(pvlod_theta),
     false,
     0},
    {Measure::PVLODCorner,
     {"pvlod-corner", "PVLOD (corner)", "Ng & Wong Eq. 7, corner angle",
      "sum d_k C(alpha_k/2), alpha_k the angle of T_k at v", false, 2.0, Measure::PVLOD},
     LODLAB_TERM(pvlod_corner),
     false,
     kNeedsCornerAngle},
};
#undef LODLAB_TERM
static_assert(sizeof(kMeasureTerms) / sizeof(kMeasureTerms[0]) == kMeasureCount, "a term for every measure");

} // namespace

const MeasureTerm& measure_term(Measure m) { return kMeasureTerms[int(m)]; }

} // namespace detail

const MeasureInfo& measure_info(Measure m) { return detail::kMeasureTerms[int(m)].info; }

namespace detail {

void CostModel::init(const std::array<double, kMeasureCount>& weights, const std::vector<Quadric>* quadrics) {
    weight_ = weights;
    quadrics_ = quadrics;
    active_mask_ = 0;
    terms_.clear();
    active_.clear();
    needs_ = 0;
    for (int m = 0; m < kMeasureCount; ++m) {
        if (!(weights[m] > 0)) continue;
        active_mask_ |= 1u << m;
        active_.push_back(m);
        if (kMeasureTerms[m].term) terms_.push_back(&kMeasureTerms[m]);
        needs_ |= kMeasureTerms[m].needs;
    }
}

void CostModel::gather_fan(const LiveMesh& mesh, uint32_t v) {
    fan_.clear();
    Vec3 pv = mesh.pos[v];
    const uint32_t* tris = mesh.adj.begin(v);
    for (uint32_t i = 0; i < mesh.adj.count(v); ++i) {
        const uint32_t* t = mesh.corners(tris[i]);
        int k = corner_of(t, v);
        FanEntry f;
        f.a = t[(k + 1) % 3];
        f.b = t[(k + 2) % 3];
        f.pa = mesh.pos[f.a];
        f.pb = mesh.pos[f.b];
        const LiveMesh::TriangleGeometry& g = mesh.tri_geometry[tris[i]];
        f.area_old = 0.5 * g.cross_length;
        f.n_old = g.normal;
        if (needs_ & kNeedsEdgeLengths) {
            f.l_va = length(pv - f.pa);
            f.l_vb = length(pv - f.pb);
            f.l_ab = length(f.pb - f.pa);
        } else {
            f.l_va = f.l_vb = f.l_ab = 0;
        }
        if (needs_ & kNeedsCornerAngle) {
            double c = dot(normalized(f.pa - pv), normalized(f.pb - pv));
            f.corner = cos_taylor4(0.5 * std::acos(std::max(-1.0, std::min(1.0, c))));
        } else {
            f.corner = 1.0;
        }
        fan_.push_back(f);
    }
}

void CostModel::costs(const LiveMesh& mesh, const std::vector<RingEntry>& ring_v, uint32_t v, uint32_t w,
                      double phi_factor, CandidateCost* out, bool with_per) const {
    Vec3 pv = mesh.pos[v], pw = mesh.pos[w];
    double s[kMeasureCount] = {};
    Survivor sv;
    sv.pv = pv;
    sv.pw = pw;
    sv.l_vw = length(pw - pv);
    if (terms_.size() == 1) {
        s[int(terms_[0]->measure)] = terms_[0]->fan_sum(fan_.data(), fan_.data() + fan_.size(), sv, w);
    } else {
        // a blend: the shared terms once per survivor, then each active measure's term
        for (const FanEntry& f : fan_) {
            if (f.a == w || f.b == w) continue; // the triangle vanishes
            fill_survivor(f, sv);
            for (const MeasureTerm* t : terms_)
                s[int(t->measure)] += t->term(sv);
        }
    }
    for (const MeasureTerm* t : terms_)
        if (t->silhouette_weight) s[int(t->measure)] *= phi_factor;
    if (mesh.cls[v] == VertexClass::Boundary) {
        // Eqs. 2, 4, 6, 8: 50 Phi |v1 - v2| + 2 sum(...). Our reading of Phi (Fig. 4): the angle
        // at w between the old boundary edge (w, v) and the new one (w, v_other).
        uint32_t other = kNone;
        for (const RingEntry& r : ring_v)
            if (r.edge_triangles == 1 && r.vertex != w) other = r.vertex;
        double phi = 0;
        if (other != kNone) {
            Vec3 e_old = normalized(pv - pw), e_new = normalized(mesh.pos[other] - pw);
            phi = std::acos(std::max(-1.0, std::min(1.0, dot(e_old, e_new))));
        }
        double outline = 50.0 * phi * length(pv - pw);
        for (int m = 0; m < kMeasureCount; ++m)
            if (m != int(Measure::QEM)) s[m] = outline + 2.0 * s[m];
        out->outline_turn = phi;
    }
    if (active(Measure::QEM)) {
        // QEM inside a blend: the quadric error of the half-edge collapse, at w's position.
        Quadric q = (*quadrics_)[v];
        q += (*quadrics_)[w];
        s[int(Measure::QEM)] = q.error(pw);
    }
    double total = 0;
    for (int m : active_)
        total += weight_[m] * s[m];
    if (with_per) std::copy(s, s + kMeasureCount, out->per.begin());
    out->total = total;
    out->placement = pw;
}

double CostModel::max_edge_angle_factor(const LiveMesh& mesh, const std::vector<RingEntry>& ring_v, uint32_t v) {
    // The largest angle between two edges at v -> Low & Tan's silhouette weight cos(phi/2),
    // through the paper's order-4 Taylor polynomial (§4.4, Eq. 7). Our reading: phi is Low &
    // Tan's maximum angle between a pair of edges incident at the vertex.
    unit_edges_.clear();
    for (const RingEntry& r : ring_v)
        unit_edges_.push_back(normalized(mesh.pos[r.vertex] - mesh.pos[v]));
    double min_cos = 1.0;
    for (size_t i = 0; i < unit_edges_.size(); ++i)
        for (size_t j = i + 1; j < unit_edges_.size(); ++j)
            min_cos = std::min(min_cos, dot(unit_edges_[i], unit_edges_[j]));
    double phi = std::acos(std::max(-1.0, std::min(1.0, min_cos)));
    return cos_taylor4(phi / 2.0);
}

} // namespace detail
} // namespace lod
