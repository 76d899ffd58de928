// lodlab core, internal: the quadric with appearance attributes that pure QEM uses on a mesh with
// attributes (include only from core/*.cpp; docs/attributes.md, the attribute quadric).
//
// Garland & Heckbert 1998 ("Simplifying surfaces with color and texture using quadric error
// metrics") extend the quadric of 1997 from R^3 to R^(3+m), a point carrying m attribute values;
// Hoppe 1999 ("New quadric metric for simplifying meshes with appearance attributes") measures
// the same thing more faithfully: the squared distance of p to the face's plane, as before, plus
// for each attribute j the squared difference between the value s_j a point carries and the
// value the face interpolates at p,
//     Q_f(p, s) = w_f (n.p + d)^2 + w_f sum_j (g_j.p + d_j - s_j)^2,
// where g_j is the gradient of attribute j over the face (in its plane, so the interpolated value
// at p is that at p's projection) and d_j its offset, solved from the three corners' values, and
// w_f the face's area. Summed over faces, the attribute part of Q is the sparse matrix of Hoppe
// 1999: per attribute a 3-vector B_j = -sum w g_j, a scalar bs_j = -sum w d_j and the shared
// diagonal alpha = sum w, beside a 3x3 block in p. For a fixed p the best s_j is
//     s_j = -(B_j.p + bs_j) / alpha,
// the area-weighted mean of what the faces interpolate at p; at a vertex of the input that is the
// vertex's own value, since every face interpolates its corner exactly. Putting it back leaves a
// quadric in p alone (the Schur complement), which is added to the geometric one, so the optimal
// placement of the position accounts for the attributes too.
//
// The geometric part stays per vertex (quadric.h); the attribute part is kept per wedge (Hoppe
// 1999's wedges: attributes are discontinuous across seams), so a seam vertex's charts are fitted
// apart. Each attribute group (normals, texture coordinates, colours) has its own quadric, scaled
// so that a median attribute error weighs the group's weight times a median collapse (the same
// reading of the weights as the half-edge measures' attribute term, seams.h).
#pragma once

#include "lodlab/mesh.h"
#include "simplify/live_mesh.h"
#include "simplify/quadric.h"
#include "util/planar.h"
#include "util/vec3.h"

#include <array>
#include <cmath>
#include <utility>
#include <vector>

namespace lod {
namespace detail {

/// The attribute part of the quadric of one attribute group (at most 4 values) at one wedge.
struct AttributeQuadric {
    static constexpr int kMaxValues = 4;
    Quadric pp;                        ///< sum w (g_j.p + d_j)^2 as a quadric in p
    std::array<Vec3, kMaxValues> b;    ///< per value j: -sum w g_j
    std::array<double, kMaxValues> bs; ///< per value j: -sum w d_j
    double alpha;                      ///< sum w

    AttributeQuadric() : b{}, bs{}, alpha(0) {}

    /// The quadric of m values stored at `in` (see store()), widened to doubles. Every field is
    /// written once, as it is constructed: zeroing the object first and adding to it made each
    /// read wait on the zeroing's bulk stores, and this runs for every candidate's wedges.
    static AttributeQuadric from_stored(int m, const float* in) { return AttributeQuadric(m, in); }

    AttributeQuadric& operator+=(const AttributeQuadric& o) {
        pp += o.pp;
        for (int j = 0; j < kMaxValues; ++j) {
            b[size_t(j)] = b[size_t(j)] + o.b[size_t(j)];
            bs[size_t(j)] += o.bs[size_t(j)];
        }
        alpha += o.alpha;
        return *this;
    }

    /// The face term of m values over the triangle p[0..2] of weight w, the values s[c][j] at its
    /// corners; false (and nothing added) when the triangle is degenerate.
    bool add_face(const Vec3 p[3], const float* const s[3], int m, double w) {
        Vec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
        double a11 = dot(e1, e1), a12 = dot(e1, e2), a22 = dot(e2, e2);
        double det = a11 * a22 - a12 * a12;
        if (!(det > 1e-30 * a11 * a22) || !(w > 0)) return false;
        for (int j = 0; j < m; ++j) {
            // g = x e1 + y e2 with g.e1 = s1 - s0, g.e2 = s2 - s0: in the plane, exact at the corners
            double r1 = double(s[1][j]) - s[0][j], r2 = double(s[2][j]) - s[0][j];
            double x = (a22 * r1 - a12 * r2) / det, y = (a11 * r2 - a12 * r1) / det;
            Vec3 g = x * e1 + y * e2;
            double d = double(s[0][j]) - dot(g, p[0]);
            pp += Quadric::plane(g, d, w); // w (g.p + d)^2: a plane's form, g not unit
            b[size_t(j)] = b[size_t(j)] - w * g;
            bs[size_t(j)] -= w * d;
        }
        alpha += w;
        return true;
    }

    /// The best values for position p (above); false when no face ever contributed.
    bool values_at(Vec3 p, int m, double* s) const {
        if (!(alpha > 0)) return false;
        for (int j = 0; j < m; ++j)
            s[j] = -(dot(b[size_t(j)], p) + bs[size_t(j)]) / alpha;
        return true;
    }

    /// The quadric in p that is left once every value takes its best: pp minus
    /// sum_j (B_j.p + bs_j)^2 / alpha.
    Quadric reduced(int m) const {
        Quadric q = pp;
        if (!(alpha > 0)) return q;
        double inv = 1.0 / alpha;
        for (int j = 0; j < m; ++j) // (B_j.p + bs_j)^2 / alpha
            q.add(Quadric::plane(b[size_t(j)], bs[size_t(j)], inv), -1.0);
        return q;
    }

private:
    AttributeQuadric(int m, const float* in)
        : pp{in[0], in[1], in[2], in[3], in[4], in[5], in[6], in[7], in[8], in[9]},
          b{{value_b(m, in, 0), value_b(m, in, 1), value_b(m, in, 2), value_b(m, in, 3)}},
          bs{{value_bs(m, in, 0), value_bs(m, in, 1), value_bs(m, in, 2), value_bs(m, in, 3)}}, alpha(in[10]) {}
    static Vec3 value_b(int m, const float* in, int j) {
        const float* o = in + 11 + 4 * j;
        return j < m ? Vec3{o[0], o[1], o[2]} : Vec3{};
    }
    static double value_bs(int m, const float* in, int j) { return j < m ? double(in[11 + 4 * j + 3]) : 0.0; }

public:
    /// The floats a stored quadric of m values takes (see WedgeAttributes: pp, alpha, then per
    /// value its B_j and bs_j).
    static constexpr int stored_size(int m) { return 11 + 4 * m; }
    void store(int m, float* out) const {
        const double pq[10] = {pp.a00, pp.a01, pp.a02, pp.a03, pp.a11, pp.a12, pp.a13, pp.a22, pp.a23, pp.a33};
        for (int i = 0; i < 10; ++i)
            out[i] = float(pq[i]);
        out[10] = float(alpha);
        for (int j = 0; j < m; ++j) {
            float* o = out + 11 + 4 * j;
            const Vec3& bj = b[size_t(j)];
            o[0] = float(bj.x), o[1] = float(bj.y), o[2] = float(bj.z), o[3] = float(bs[size_t(j)]);
        }
    }
    /// *this += the quadric of m values stored at `in`.
    void add_stored(int m, const float* in) {
        Quadric q;
        q.a00 = in[0], q.a01 = in[1], q.a02 = in[2], q.a03 = in[3], q.a11 = in[4];
        q.a12 = in[5], q.a13 = in[6], q.a22 = in[7], q.a23 = in[8], q.a33 = in[9];
        pp += q;
        alpha += in[10];
        for (int j = 0; j < m; ++j) {
            const float* o = in + 11 + 4 * j;
            b[size_t(j)] = b[size_t(j)] + Vec3{o[0], o[1], o[2]};
            bs[size_t(j)] += o[3];
        }
    }
};

/// The attribute quadrics of every wedge of a mesh, and the values they give a moved vertex's
/// wedges. Groups, in the order their values are laid out: normals (3), texture coordinates (2),
/// colours (4), those the mesh has. The quadrics are kept unscaled: the best values do not depend
/// on a group's weight, only the cost does (it scales by the weight). They are stored as floats,
/// each group in 11 + 4 m of them (pp, alpha, B_j and bs_j: 168 B a wedge with normals and
/// texture coordinates, where AttributeQuadric's doubles take 432 B), and widened to doubles for
/// every sum and solve; meshoptimizer keeps its attribute quadrics in floats too. Positions are
/// normalised to a unit diagonal, so the stored terms are of moderate size.
class WedgeAttributes {
public:
    enum GroupKind { kNormals = 0, kUvs = 1, kColours = 2 };

    /// Builds the quadrics from the input's faces over the live mesh's (normalised) positions.
    void init(const Mesh& input, const LiveMesh& mesh) {
        groups_.clear();
        stride_ = 0;
        const Wedges& w = input.wedges;
        if (w.empty()) return;
        if (!w.normal.empty()) groups_.push_back({kNormals, 3, &w.normal});
        if (!w.uv.empty()) groups_.push_back({kUvs, 2, &w.uv});
        if (!w.color.empty()) groups_.push_back({kColours, 4, &w.color});
        for (const Group& g : groups_)
            stride_ += g.size;
        if (groups_.empty()) return;
        const size_t ng = groups_.size(), nw = w.count();
        uv_now_ = w.uv;
        offset_.clear();
        record_ = 0;
        for (const Group& g : groups_) {
            offset_.push_back(record_);
            record_ += size_t(AttributeQuadric::stored_size(g.size));
        }
        q_.assign(nw * record_, 0.0f);
        for (size_t t = 0; t < mesh.triangle_count(); ++t) {
            const uint32_t* c = mesh.corners(uint32_t(t));
            Vec3 p[3] = {mesh.pos[c[0]], mesh.pos[c[1]], mesh.pos[c[2]]};
            double area = 0.5 * length(cross(p[1] - p[0], p[2] - p[0]));
            const uint32_t* wedge = &w.corner[3 * t];
            for (size_t g = 0; g < ng; ++g) {
                const std::vector<float>& src = *groups_[g].source;
                const int m = groups_[g].size;
                const float* s[3] = {&src[size_t(m) * wedge[0]], &src[size_t(m) * wedge[1]],
                                     &src[size_t(m) * wedge[2]]};
                AttributeQuadric face;
                if (!face.add_face(p, s, m, area)) continue;
                for (int k = 0; k < 3; ++k)
                    add_to(wedge[k], g, face);
            }
        }
    }
    bool active() const { return !groups_.empty(); }
    /// Asks the cache for wedge x's quadrics (all groups) ahead of their use: a candidate's target
    /// is a neighbour whose records lie anywhere in memory, and the evaluation of a fan waits on
    /// them one after another otherwise.
    void prefetch(uint32_t x) const {
        const float* at = q_.data() + record_ * x;
        for (size_t f = 0; f < record_; f += 16) // a cache line holds 16 floats
            __builtin_prefetch(at + f);
    }
    bool has_uvs() const { return !uv_now_.empty(); }
    /// Wedge x's texture coordinate now (the input's, or the last one commit() fitted).
    const float* uv_now(uint32_t x) const { return &uv_now_[2 * size_t(x)]; }
    /// A triangle of the fan a collapse changes, in texture space, before the collapse, with the
    /// wedge of the target its chart maps onto (for the clamp in commit()).
    struct UvTriangle {
        uint32_t wedge;
        float uv[3][2];
    };
    /// Values per wedge (normals, then texture coordinates, then colours, those present).
    int stride() const { return stride_; }
    size_t group_count() const { return groups_.size(); }
    GroupKind group_kind(size_t g) const { return groups_[g].kind; }
    /// Per group: the factor of its error in the cost (0: it places nothing, its values are still fitted).
    void set_weights(const std::vector<double>& weight) { weight_ = weight; }

    /// The attribute part of the collapse whose wedge map is `map` (wedge of the removed vertex ->
    /// wedge of the target; seams.h) onto a target with the wedges `targets`, reduced to a quadric
    /// in the position and weighted.
    Quadric collapse_quadric(const std::vector<std::pair<uint32_t, uint32_t>>& map,
                             const std::vector<uint32_t>& targets) const {
        Quadric sum;
        for (size_t g = 0; g < groups_.size(); ++g) {
            double k = g < weight_.size() ? weight_[g] : 0.0;
            if (!(k > 0)) continue;
            for (uint32_t t : targets)
                sum.add(merged(map, t, g).reduced(groups_[g].size), k);
        }
        return sum;
    }

    /// Per group, the unweighted error of the collapse at position p (for the calibration).
    void group_errors(const std::vector<std::pair<uint32_t, uint32_t>>& map, const std::vector<uint32_t>& targets,
                      Vec3 p, std::vector<double>* out) const {
        out->assign(groups_.size(), 0.0);
        for (size_t g = 0; g < groups_.size(); ++g)
            for (uint32_t t : targets)
                (*out)[g] += merged(map, t, g).reduced(groups_[g].size).error(p);
    }

    /// After the collapse: merges the removed vertex's quadrics into the target's wedges and fits
    /// each of `targets` at p; appends each wedge and its stride() values (normals unit, colours
    /// clamped to [0, 1]). A texture coordinate is kept inside its chart: where the fit falls
    /// outside every triangle of `fan` (the changed fan before the collapse, in texture space)
    /// that maps onto its wedge, it takes the nearest point of those triangles. The quadric's
    /// value is the mean of the faces' linear fields carried to p, and where a chart is strongly
    /// distorted that mean can leave the chart and sample another's texels.
    void commit(const std::vector<std::pair<uint32_t, uint32_t>>& map, const std::vector<uint32_t>& targets, Vec3 p,
                const std::vector<UvTriangle>& fan, std::vector<uint32_t>* wedges, std::vector<float>* values) {
        const size_t ng = groups_.size();
        for (const auto& m : map)
            for (size_t g = 0; g < ng; ++g)
                add_to(m.second, g, load(m.first, g));
        for (uint32_t t : targets) {
            wedges->push_back(t);
            for (size_t g = 0; g < ng; ++g) {
                const Group& gr = groups_[g];
                double s[AttributeQuadric::kMaxValues];
                if (!load(t, g).values_at(p, gr.size, s)) { // no face: keep the wedge's value
                    for (int j = 0; j < gr.size; ++j)
                        s[j] = (*gr.source)[size_t(gr.size) * t + size_t(j)];
                    if (gr.kind == kUvs) s[0] = uv_now_[2 * size_t(t)], s[1] = uv_now_[2 * size_t(t) + 1];
                }
                if (gr.kind == kUvs) {
                    clamp_to_fan(fan, t, s);
                    uv_now_[2 * size_t(t)] = float(s[0]);
                    uv_now_[2 * size_t(t) + 1] = float(s[1]);
                }
                if (gr.kind == kNormals) {
                    double l = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
                    if (l > 0)
                        for (int j = 0; j < 3; ++j)
                            s[j] /= l;
                } else if (gr.kind == kColours) {
                    for (int j = 0; j < 4; ++j)
                        s[j] = std::min(1.0, std::max(0.0, s[j]));
                }
                for (int j = 0; j < gr.size; ++j)
                    values->push_back(float(s[j]));
            }
        }
    }

private:
    // s (a texture coordinate) into the union of fan's triangles of wedge x: unchanged when one
    // holds it, else the nearest point on their edges; unchanged when x has none.
    static void clamp_to_fan(const std::vector<UvTriangle>& fan, uint32_t x, double* s) {
        double best = INFINITY, at[2] = {s[0], s[1]};
        for (const UvTriangle& f : fan) {
            if (f.wedge != x) continue;
            const float* q[3] = {f.uv[0], f.uv[1], f.uv[2]};
            double b1, b2;
            const double eps = 1e-9;
            if (barycentric_2d(q, s, &b1, &b2) && b1 >= -eps && b2 >= -eps && b1 + b2 <= 1 + eps)
                return; // inside: kept
            for (int k = 0; k < 3; ++k) {
                const float* a = q[k];
                const float* b = q[(k + 1) % 3];
                double ab[2] = {double(b[0]) - a[0], double(b[1]) - a[1]}, ap[2] = {s[0] - a[0], s[1] - a[1]};
                double len = ab[0] * ab[0] + ab[1] * ab[1];
                double u = len > 0 ? std::min(1.0, std::max(0.0, (ap[0] * ab[0] + ap[1] * ab[1]) / len)) : 0.0;
                double x0 = a[0] + u * ab[0], y0 = a[1] + u * ab[1];
                double dist = (s[0] - x0) * (s[0] - x0) + (s[1] - y0) * (s[1] - y0);
                if (dist < best) best = dist, at[0] = x0, at[1] = y0;
            }
        }
        s[0] = at[0];
        s[1] = at[1];
    }

    struct Group {
        GroupKind kind;
        int size;
        const std::vector<float>* source; // the input's values (the input outlives the engine)
    };
    AttributeQuadric merged(const std::vector<std::pair<uint32_t, uint32_t>>& map, uint32_t target, size_t g) const {
        AttributeQuadric q = load(target, g);
        for (const auto& m : map)
            if (m.second == target) q.add_stored(groups_[g].size, stored(m.first, g));
        return q;
    }
    float* stored(uint32_t wedge, size_t g) { return &q_[record_ * wedge + offset_[g]]; }
    const float* stored(uint32_t wedge, size_t g) const { return &q_[record_ * wedge + offset_[g]]; }
    /// Group g's quadric at the wedge, widened to doubles.
    AttributeQuadric load(uint32_t wedge, size_t g) const {
        return AttributeQuadric::from_stored(groups_[g].size, stored(wedge, g));
    }
    /// The wedge's group-g quadric += q (summed in doubles, stored back as floats).
    void add_to(uint32_t wedge, size_t g, AttributeQuadric q) {
        q.add_stored(groups_[g].size, stored(wedge, g));
        q.store(groups_[g].size, stored(wedge, g));
    }

    std::vector<Group> groups_;
    int stride_ = 0;
    std::vector<float> q_;       // record_ floats per wedge: each group's stored quadric
    size_t record_ = 0;          // floats per wedge
    std::vector<size_t> offset_; // per group, where its quadric starts in a wedge's record
    std::vector<float> uv_now_;  // per wedge, its texture coordinate now (2 floats), or empty
    std::vector<double> weight_;
};

} // namespace detail
} // namespace lod
