// lodlab core: classification, legality and the collapse engine shared by all measures.
//
// Ng & Wong, "Adaptive Model Simplification in Real-Time Rendering for Visualization", §3:
//   (1) filter noise, classify vertices   (2) user parameters   (3) evaluate every vertex
//   (4) priority queue, vertex linked to its neighbours   (5) collapse the cheapest vertex,
//   update   (6) terminate   (7) re-assemble.
// The operator is the half-edge collapse v -> w (paper: v1 -> v6): v is removed, the two
// triangles on edge (v,w) vanish and every other triangle of v's fan is re-attached to w:
//
/*
            a ------- b                        a ------- b
           / \  T_k  / \                      / \  T'_k / \
         ...  \     /  ...      v -> w      ...  \     /  ...
               \   /           ======>            \   /
          o1 ---- v ---- o2                 o1 ---- w ---- o2
            \     |     /                     (the triangles (v,w,o1)
             \    |    /                       and (v,w,o2) vanish)
                  w
*/
//
// Pure QEM (Garland & Heckbert 1997) runs a full edge collapse instead: w moves to the optimal
// position p of the summed quadric.
#include "simplify.h"
#include "metro.h"
#include "vec3.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

namespace lod {

namespace {

using detail::Vec3;

// Symmetric 4x4 quadric (Garland & Heckbert 1997, Eq. 2), upper triangle.
struct Quadric {
    double a00 = 0, a01 = 0, a02 = 0, a03 = 0, a11 = 0, a12 = 0, a13 = 0, a22 = 0, a23 = 0, a33 = 0;

    static Quadric plane(Vec3 n, double d, double weight) {
        Quadric q;
        q.a00 = weight * n.x * n.x;
        q.a01 = weight * n.x * n.y;
        q.a02 = weight * n.x * n.z;
        q.a03 = weight * n.x * d;
        q.a11 = weight * n.y * n.y;
        q.a12 = weight * n.y * n.z;
        q.a13 = weight * n.y * d;
        q.a22 = weight * n.z * n.z;
        q.a23 = weight * n.z * d;
        q.a33 = weight * d * d;
        return q;
    }
    Quadric& operator+=(const Quadric& o) {
        a00 += o.a00;
        a01 += o.a01;
        a02 += o.a02;
        a03 += o.a03;
        a11 += o.a11;
        a12 += o.a12;
        a13 += o.a13;
        a22 += o.a22;
        a23 += o.a23;
        a33 += o.a33;
        return *this;
    }
    double error(Vec3 p) const {
        double e = a00 * p.x * p.x + 2 * a01 * p.x * p.y + 2 * a02 * p.x * p.z + 2 * a03 * p.x + a11 * p.y * p.y +
                   2 * a12 * p.y * p.z + 2 * a13 * p.y + a22 * p.z * p.z + 2 * a23 * p.z + a33;
        return std::max(e, 0.0);
    }
    // Minimiser on the segment a + t (b - a), t in [0, 1] (a 1-D quadratic in t).
    bool segment_optimum(Vec3 a, Vec3 b, Vec3* p) const {
        Vec3 d = b - a;
        // Q(a + t d) = Q(a) + 2 t (A a + c).d + t^2 d.A d
        Vec3 Aa{a00 * a.x + a01 * a.y + a02 * a.z + a03, a01 * a.x + a11 * a.y + a12 * a.z + a13,
                a02 * a.x + a12 * a.y + a22 * a.z + a23};
        Vec3 Ad{a00 * d.x + a01 * d.y + a02 * d.z, a01 * d.x + a11 * d.y + a12 * d.z,
                a02 * d.x + a12 * d.y + a22 * d.z};
        double curvature = dot(d, Ad);
        if (!(curvature > 0)) return false;
        double t = std::max(0.0, std::min(1.0, -dot(Aa, d) / curvature));
        *p = a + t * d;
        return true;
    }
    // Minimiser of the quadric (3x3 solve, Garland & Heckbert §4); false when ill-conditioned.
    bool optimum(Vec3* p) const {
        double m00 = a00, m01 = a01, m02 = a02, m11 = a11, m12 = a12, m22 = a22;
        double c0 = m11 * m22 - m12 * m12, c1 = m02 * m12 - m01 * m22, c2 = m01 * m12 - m02 * m11;
        double det = m00 * c0 + m01 * c1 + m02 * c2;
        double scale = std::fabs(m00) + std::fabs(m11) + std::fabs(m22);
        if (!(std::fabs(det) > 1e-9 * scale * scale * scale) || scale == 0) return false;
        double inv = 1.0 / det;
        double i00 = c0 * inv, i01 = c1 * inv, i02 = c2 * inv;
        double i11 = (m00 * m22 - m02 * m02) * inv, i12 = (m02 * m01 - m00 * m12) * inv;
        double i22 = (m00 * m11 - m01 * m01) * inv;
        p->x = -(i00 * a03 + i01 * a13 + i02 * a23);
        p->y = -(i01 * a03 + i11 * a13 + i12 * a23);
        p->z = -(i02 * a03 + i12 * a13 + i22 * a23);
        return std::isfinite(p->x) && std::isfinite(p->y) && std::isfinite(p->z);
    }
};

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr uint32_t kNone = UINT32_MAX;
// A vertex with more incident triangles than this is locked (see classify_fan).
constexpr uint32_t kMaxFanTriangles = 512;

// Taylor polynomial of cos to order 4 (paper §4.4: "Cos(X) = 1 - X^2/2 + X^4/24").
// A cone of unit normals: every normal within `angle` (radians) of `axis`. pmp-library's
// normal-deviation idea (after Sander et al. 2000's normal cones): each triangle keeps the cone of
// the original normals of the surface it has come to stand for, so that a collapse can be refused
// when a triangle would face too far from any of them. Floats: 16 bytes a triangle.
struct NormalCone {
    float x = 0, y = 0, z = 1, angle = 0;
    Vec3 axis() const { return {x, y, z}; }
};

inline double angle_between(Vec3 a, Vec3 b) { return std::acos(std::max(-1.0, std::min(1.0, dot(a, b)))); }

// The smallest cone holding both (exact for two cones on the sphere).
inline NormalCone merge_cones(const NormalCone& a, const NormalCone& b) {
    Vec3 axis_a = a.axis(), axis_b = b.axis();
    double between = angle_between(axis_a, axis_b);
    if (between + b.angle <= a.angle) return a;
    if (between + a.angle <= b.angle) return b;
    double angle = 0.5 * (between + a.angle + b.angle);
    NormalCone c;
    if (angle >= M_PI || between < 1e-12) {
        c = a;
        c.angle = float(std::min(angle, M_PI));
        return c;
    }
    // rotate axis_a towards axis_b by (angle - a.angle), in the plane of the two axes
    double t = angle - a.angle;
    Vec3 ortho = normalized(axis_b - dot(axis_a, axis_b) * axis_a);
    Vec3 axis = std::cos(t) * axis_a + std::sin(t) * ortho;
    c.x = float(axis.x), c.y = float(axis.y), c.z = float(axis.z), c.angle = float(angle);
    return c;
}

inline double cos_taylor4(double x) {
    double x2 = x * x;
    return 1.0 - x2 / 2.0 + x2 * x2 / 24.0;
}

// Indexed binary min-heap of vertices keyed by (cost, vertex id): ties broken by id so that
// every run is deterministic.
class VertexHeap {
public:
    explicit VertexHeap(size_t n) : position_(n, kNone), key_(n, kInf) {}
    bool empty() const { return heap_.empty(); }
    uint32_t top() const { return heap_[0]; }
    double key(uint32_t v) const { return key_[v]; }
    bool contains(uint32_t v) const { return position_[v] != kNone; }
    void update(uint32_t v, double key) {
        key_[v] = key;
        if (position_[v] == kNone) {
            position_[v] = uint32_t(heap_.size());
            heap_.push_back(v);
            up(position_[v]);
        } else {
            up(position_[v]);
            down(position_[v]);
        }
    }
    void erase(uint32_t v) {
        uint32_t i = position_[v];
        if (i == kNone) return;
        uint32_t last = heap_.back();
        heap_.pop_back();
        position_[v] = kNone;
        if (last != v) {
            heap_[i] = last;
            position_[last] = i;
            up(i);
            down(i);
        }
    }

private:
    bool less(uint32_t a, uint32_t b) const { return key_[a] < key_[b] || (key_[a] == key_[b] && a < b); }
    void up(uint32_t i) {
        while (i > 0) {
            uint32_t parent = (i - 1) / 2;
            if (!less(heap_[i], heap_[parent])) break;
            swap(i, parent);
            i = parent;
        }
    }
    void down(uint32_t i) {
        for (;;) {
            uint32_t l = 2 * i + 1, r = l + 1, m = i;
            if (l < heap_.size() && less(heap_[l], heap_[m])) m = l;
            if (r < heap_.size() && less(heap_[r], heap_[m])) m = r;
            if (m == i) break;
            swap(i, m);
            i = m;
        }
    }
    void swap(uint32_t i, uint32_t j) {
        std::swap(heap_[i], heap_[j]);
        position_[heap_[i]] = i;
        position_[heap_[j]] = j;
    }
    std::vector<uint32_t> heap_;
    std::vector<uint32_t> position_;
    std::vector<double> key_;
};

// Per-vertex list of incident triangles in one arena; a list that outgrows its slot moves to
// the end of the arena with twice the room (amortised O(1) append, no per-vertex allocation).
// Each corner remembers where it sits in its vertex's list, so removal is O(1) too, even
// around a vertex of very high valence.
class Adjacency {
public:
    void build(const std::vector<uint32_t>& tri, size_t vertex_count) {
        tri_ = &tri;
        begin_.assign(vertex_count, 0);
        count_.assign(vertex_count, 0);
        capacity_.assign(vertex_count, 0);
        where_.assign(tri.size(), 0);
        for (uint32_t v : tri)
            ++capacity_[v];
        size_t offset = 0;
        for (size_t v = 0; v < vertex_count; ++v) {
            begin_[v] = offset;
            offset += capacity_[v];
        }
        arena_.assign(offset + vertex_count / 4 + 16, 0);
        for (size_t c = 0; c < tri.size(); ++c) {
            uint32_t v = tri[c];
            where_[c] = count_[v];
            arena_[begin_[v] + count_[v]++] = uint32_t(c / 3);
        }
    }
    const uint32_t* begin(uint32_t v) const { return &arena_[begin_[v]]; }
    uint32_t count(uint32_t v) const { return count_[v]; }
    /// Adds triangle t, which must already hold v in one corner.
    void append(uint32_t v, uint32_t t) {
        if (count_[v] == capacity_[v]) {
            uint32_t cap = std::max<uint32_t>(4, capacity_[v] * 2);
            size_t at = arena_.size();
            arena_.resize(at + cap);
            std::copy(arena_.begin() + begin_[v], arena_.begin() + begin_[v] + count_[v], arena_.begin() + at);
            begin_[v] = at;
            capacity_[v] = cap;
        }
        where_[corner(t, v)] = count_[v];
        arena_[begin_[v] + count_[v]++] = t;
    }
    /// Removes triangle t, which must still hold v in one corner.
    void remove(uint32_t v, uint32_t t) {
        uint32_t i = where_[corner(t, v)];
        uint32_t last = arena_[begin_[v] + --count_[v]];
        arena_[begin_[v] + i] = last;
        where_[corner(last, v)] = i;
    }
    void clear(uint32_t v) { count_[v] = 0; }

private:
    size_t corner(uint32_t t, uint32_t v) const {
        const uint32_t* c = &(*tri_)[3 * size_t(t)];
        return 3 * size_t(t) + (c[0] == v ? 0 : c[1] == v ? 1 : 2);
    }
    const std::vector<uint32_t>* tri_ = nullptr;
    std::vector<size_t> begin_;
    std::vector<uint32_t> count_, capacity_, where_, arena_;
};

struct RingEntry {
    uint32_t vertex;
    uint32_t edge_triangles; // how many alive triangles hold the edge (centre, vertex)
};

// ===========================================================================================
// Classification
// ===========================================================================================

// Classifies vertex v from its incident triangles: the directed link edges (a -> b) of the
// triangles (v, a, b) must form one cycle (Centre) or one path (Boundary).
VertexClass classify_fan(uint32_t v, const uint32_t* tris, uint32_t count, const std::vector<uint32_t>& tri,
                         std::vector<std::pair<uint32_t, uint32_t>>& links) {
    links.clear();
    // Hubs are locked: every measure's evaluation is O(valence^2) per vertex, and so is
    // collapsing onto a hub, which would let one pathological vertex stall the whole run.
    if (count > kMaxFanTriangles) return VertexClass::Locked;
    for (uint32_t i = 0; i < count; ++i) {
        const uint32_t* t = &tri[3 * tris[i]];
        int k = t[0] == v ? 0 : t[1] == v ? 1 : 2;
        links.emplace_back(t[(k + 1) % 3], t[(k + 2) % 3]);
    }
    if (links.empty()) return VertexClass::Locked;
    // Each link vertex may start at most one link edge and end at most one.
    size_t n = links.size();
    size_t starts_without_end = 0, ends_without_start = 0;
    uint32_t path_start = links[0].first;
    for (size_t i = 0; i < n; ++i) {
        size_t as_start = 0, as_end = 0, other_start = 0, other_end = 0;
        for (size_t j = 0; j < n; ++j) {
            if (links[j].first == links[i].first) ++as_start;
            if (links[j].second == links[i].first) ++as_end;
            if (links[j].second == links[i].second) ++other_end;
            if (links[j].first == links[i].second) ++other_start;
        }
        if (as_start != 1 || other_end != 1 || as_end > 1 || other_start > 1) return VertexClass::Locked;
        if (as_end == 0) {
            ++starts_without_end;
            path_start = links[i].first;
        }
        if (other_start == 0) ++ends_without_start;
    }
    if (starts_without_end > 1 || starts_without_end != ends_without_start) return VertexClass::Locked;
    // Walk from the start; one chain must visit every link edge (else two fans: pinched).
    size_t visited = 0;
    uint32_t current = path_start;
    for (size_t step = 0; step < n; ++step) {
        size_t next = n;
        for (size_t j = 0; j < n; ++j)
            if (links[j].first == current) next = j;
        if (next == n) break;
        ++visited;
        current = links[next].second;
        if (current == path_start) break;
    }
    if (visited != n) return VertexClass::Locked;
    return starts_without_end == 0 ? VertexClass::Centre : VertexClass::Boundary;
}

} // namespace

Classification classify_vertices(const Mesh& mesh) {
    Adjacency adj;
    adj.build(mesh.indices, mesh.vertex_count());
    Classification c;
    c.classes.resize(mesh.vertex_count());
    std::vector<std::pair<uint32_t, uint32_t>> links;
    std::vector<uint32_t> neighbours;
    for (uint32_t v = 0; v < mesh.vertex_count(); ++v) {
        c.classes[v] = classify_fan(v, adj.begin(v), adj.count(v), mesh.indices, links);
        if (c.classes[v] == VertexClass::Centre)
            ++c.centre_count;
        else if (c.classes[v] == VertexClass::Boundary)
            ++c.boundary_count;
        else
            ++c.locked_count;
        // Boundary edges (v, x), x > v: x appears in exactly one of v's triangles. O(k log k).
        neighbours.clear();
        const uint32_t* tris = adj.begin(v);
        for (uint32_t i = 0; i < adj.count(v); ++i)
            for (int k = 0; k < 3; ++k)
                if (mesh.indices[3 * tris[i] + k] != v) neighbours.push_back(mesh.indices[3 * tris[i] + k]);
        std::sort(neighbours.begin(), neighbours.end());
        for (size_t i = 0; i < neighbours.size();) {
            size_t j = i;
            while (j < neighbours.size() && neighbours[j] == neighbours[i])
                ++j;
            if (j - i == 1 && neighbours[i] > v) ++c.boundary_edge_count;
            i = j;
        }
    }
    return c;
}

namespace {

// ===========================================================================================
// The engine
// ===========================================================================================

// Per-candidate geometry of the half-edge collapse v -> w shared by the measures.
struct CandidateCost {
    double total = kInf;                     // blended cost
    std::array<double, kMeasureCount> per{}; // each measure's raw cost (for --ratios auto)
    Vec3 placement;                          // QEM: where w goes
    double outline_turn = 0;                 // Boundary vertex: Phi of Eqs. 2, 4, 6, 8 (radians)
};

class Engine {
public:
    Engine(const Mesh& mesh, const SimplifyOptions& options) : mesh_(mesh), options_(options) {}

    CollapseTrace run();
    CandidateReport probe(uint32_t v, uint32_t w);

private:
    void init(CollapseTrace& trace);
    // --- topology -------------------------------------------------------------------------
    void gather_ring(uint32_t v, std::vector<RingEntry>& ring);
    bool topology_legal(uint32_t v, uint32_t w, uint32_t* opposite_count);
    bool geometry_legal(uint32_t v, uint32_t w, Vec3 p, bool full_collapse);
    // --- costs ----------------------------------------------------------------------------
    void measure_costs(uint32_t v, uint32_t w, double phi_factor, CandidateCost* out);
    double evaluate(uint32_t v, uint32_t* target, Vec3* placement, std::array<double, kMeasureCount>* best_per);
    bool evaluate_candidate(uint32_t v, uint32_t w, double phi_factor, CandidateCost* out);
    void candidate_cost(uint32_t v, uint32_t w, double phi_factor, CandidateCost* out);
    void qem_cost(uint32_t v, uint32_t w, CandidateCost* out);
    bool candidate_legal(uint32_t v, uint32_t w, Vec3 p);
    NormalCone absorbed_cone(uint32_t t, const uint32_t* vanishing, uint32_t n_vanishing) const;
    uint32_t vanishing_triangles(uint32_t moving, uint32_t other, uint32_t out[2]) const;
    bool faces_original(uint32_t v, uint32_t w, Vec3 p);
    void gather_fan(uint32_t v);
    double max_edge_angle_factor(uint32_t v);
    // --- mutation ---------------------------------------------------------------------------
    void collapse(uint32_t v, uint32_t w, Vec3 p, CollapseTrace& trace);
    void validate(size_t collapse_index) const;
    void setup_quadrics();

    const Mesh& mesh_;
    const SimplifyOptions& options_;
    size_t vertex_count_ = 0;
    std::vector<Vec3> pos_; // normalised to a unit bounding-box diagonal
    Vec3 centre_;
    double scale_ = 1; // file units per normalised unit
    std::vector<uint32_t> tri_;
    std::vector<uint8_t> tri_alive_;
    std::vector<float> tri_error_;     // accumulated displacement bound per triangle
    std::vector<float> tri_deviation_; // accumulated plane-distance estimate per triangle
    double level_deviation_ = 0;
    Adjacency adj_;
    std::vector<VertexClass> class_;
    std::vector<uint8_t> vertex_alive_;
    std::vector<uint32_t> target_;
    std::vector<Quadric> quadric_;
    std::array<double, kMeasureCount> weight_{}; // p_m * r_m
    uint32_t active_mask_ = 0;
    bool pure_qem_ = false;
    bool need_phi_ = false;
    double cos_max_angle_ = 0;
    bool use_cones_ = false;
    double max_deviation_ = M_PI;                // radians
    std::vector<NormalCone> cone_;               // per triangle: the original normals it stands for
    std::unique_ptr<ClosestPointTree> original_; // fold check: the input surface (normalised)
    std::vector<uint32_t> fold_hint_;            // per triangle: its last nearest original triangle
    std::vector<uint32_t> banned_;               // per vertex: a target the fold check refused
    std::vector<uint32_t> mark_;
    std::vector<uint32_t> slot_;
    uint32_t epoch_ = 0;
    std::vector<RingEntry> ring_v_, ring_w_, ring_tmp_;
    struct FanEntry {
        uint32_t a, b;   // T_k = (v, a, b), counter-clockwise
        Vec3 pa, pb;     // their positions
        Vec3 n_old;      // unit normal of T_k
        double area_old; // area of T_k
        double l_old;    // mean edge length of T_k (FMLOD only)
        double corner;   // C(alpha_k / 2), alpha_k the angle of T_k at v (pvlod-corner only)
    };
    std::vector<FanEntry> fan_;
    struct Candidate {
        double cost;
        double turn; // Boundary vertex: Phi, which picks the target before the cost does
        uint32_t ring_index;
        Vec3 placement;
    };
    // Paper §4.1 on a Boundary vertex: "Vertex v1 can either be collapsed onto v2 or v9. We will
    // choose the smaller Phi value": Phi first, then the cost. Everything else: the cost.
    bool phi_first(uint32_t v) const {
        return class_[v] == VertexClass::Boundary && !pure_qem_ &&
               options_.boundary_target == BoundaryTarget::SmallerTurn;
    }
    static bool precedes(const Candidate& x, const Candidate& y, bool by_turn) {
        if (by_turn && x.turn != y.turn) return x.turn < y.turn;
        if (x.cost != y.cost) return x.cost < y.cost;
        return x.ring_index < y.ring_index;
    }
    std::vector<Candidate> candidates_;
    std::vector<Vec3> unit_edges_;
    std::vector<uint32_t> scratch_;
    double level_error_ = 0;
    // checker state
    long long euler_ = 0;
    size_t boundary_components_ = 0;
    std::vector<Vec3> tri_normal_;

    void count_topology(long long* euler, size_t* boundary_components) const;
};

uint32_t next_epoch(std::vector<uint32_t>& mark, uint32_t& epoch) {
    if (++epoch == 0) {
        std::fill(mark.begin(), mark.end(), 0);
        epoch = 1;
    }
    return epoch;
}

// The distinct neighbours of v, each with the number of live triangles on the edge to it.
// O(valence); `mark`/`slot` are per-vertex scratch stamped with `epoch`.
void collect_ring(const Adjacency& adj, const std::vector<uint32_t>& tri, uint32_t v, std::vector<uint32_t>& mark,
                  std::vector<uint32_t>& slot, uint32_t& epoch, std::vector<RingEntry>& ring) {
    ring.clear();
    uint32_t e = next_epoch(mark, epoch);
    const uint32_t* tris = adj.begin(v);
    for (uint32_t i = 0; i < adj.count(v); ++i) {
        const uint32_t* t = &tri[3 * tris[i]];
        for (int k = 0; k < 3; ++k) {
            uint32_t x = t[k];
            if (x == v) continue;
            if (mark[x] != e) {
                mark[x] = e;
                slot[x] = uint32_t(ring.size());
                ring.push_back({x, 0});
            }
            ++ring[slot[x]].edge_triangles;
        }
    }
}

void Engine::gather_ring(uint32_t v, std::vector<RingEntry>& ring) {
    collect_ring(adj_, tri_, v, mark_, slot_, epoch_, ring);
}

// SPEC §2 topology: link condition, boundary stays on boundary, no 3-edge boundary loop
// vanishes, no duplicate triangle. Expects ring_v_ = ring of v (gather_ring(v)).
bool Engine::topology_legal(uint32_t v, uint32_t w, uint32_t* opposite_count) {
    if (adj_.count(w) + adj_.count(v) > 2 * kMaxFanTriangles) return false; // keeps every fan bounded
    const std::vector<RingEntry>& rv = ring_v_;
    uint32_t vw_triangles = 0;
    uint32_t other_boundary = kNone; // v's other boundary neighbour
    for (const RingEntry& r : rv) {
        if (r.vertex == w)
            vw_triangles = r.edge_triangles;
        else if (r.edge_triangles == 1)
            other_boundary = r.vertex;
    }
    if (class_[v] == VertexClass::Boundary) {
        if (vw_triangles != 1) return false; // a Boundary vertex moves along its boundary only
        // Onto a locked (non-manifold) vertex, a boundary collapse can join boundary loops
        // that meet there: refused, the outline around a pinch stays as it is.
        if (class_[w] == VertexClass::Locked) return false;
    } else if (vw_triangles != 2) {
        return false;
    }
    // Opposite vertices of the triangles on edge (v, w).
    uint32_t opposite[2] = {kNone, kNone};
    uint32_t n_opp = 0;
    const uint32_t* tris = adj_.begin(v);
    for (uint32_t i = 0; i < adj_.count(v); ++i) {
        const uint32_t* t = &tri_[3 * tris[i]];
        if (t[0] != w && t[1] != w && t[2] != w) continue;
        uint32_t o = t[0] != v && t[0] != w ? t[0] : t[1] != v && t[1] != w ? t[1] : t[2];
        if (n_opp < 2) opposite[n_opp] = o;
        ++n_opp;
    }
    if (n_opp != vw_triangles) return false;
    *opposite_count = n_opp;
    // Link condition (Dey et al. 1999; Hoppe 1996): ring(v) ∩ ring(w) == the opposite vertices.
    uint32_t e = next_epoch(mark_, epoch_);
    for (const RingEntry& r : rv)
        mark_[r.vertex] = e;
    const uint32_t* wt = adj_.begin(w);
    for (uint32_t i = 0; i < adj_.count(w); ++i) {
        const uint32_t* t = &tri_[3 * wt[i]];
        for (int k = 0; k < 3; ++k) {
            uint32_t x = t[k];
            if (x != w && x != v && mark_[x] == e && x != opposite[0] && x != opposite[1]) return false;
        }
    }
    // Both opposites must indeed be common (they are, by construction). A 3-edge boundary loop
    // (v, w, other) must not vanish: w's edge to v's other boundary neighbour must not be a
    // boundary edge as well.
    if (class_[v] == VertexClass::Boundary && other_boundary != kNone) {
        uint32_t held = 0;
        for (uint32_t i = 0; i < adj_.count(w); ++i) {
            const uint32_t* t = &tri_[3 * wt[i]];
            held += (t[0] == other_boundary) + (t[1] == other_boundary) + (t[2] == other_boundary);
        }
        if (held == 1) return false;
    }
    // A surviving triangle (v, o1, o2) would become (w, o1, o2): refuse if w already has it.
    if (n_opp == 2) {
        bool v_has = false, w_has = false;
        for (uint32_t i = 0; i < adj_.count(v); ++i) {
            const uint32_t* t = &tri_[3 * tris[i]];
            bool a = t[0] == opposite[0] || t[1] == opposite[0] || t[2] == opposite[0];
            bool b = t[0] == opposite[1] || t[1] == opposite[1] || t[2] == opposite[1];
            if (a && b) v_has = true;
        }
        if (v_has) {
            for (uint32_t i = 0; i < adj_.count(w); ++i) {
                const uint32_t* t = &tri_[3 * wt[i]];
                bool a = t[0] == opposite[0] || t[1] == opposite[0] || t[2] == opposite[0];
                bool b = t[0] == opposite[1] || t[1] == opposite[1] || t[2] == opposite[1];
                if (a && b) w_has = true;
            }
            if (w_has) return false;
        }
    }
    return true;
}

// SPEC §2 geometry: no surviving triangle flips (normal turns more than the configured angle)
// or becomes degenerate. `full_collapse`: w's own triangles move to p too (QEM).
bool Engine::geometry_legal(uint32_t v, uint32_t w, Vec3 p, bool full_collapse) {
    auto check = [&](uint32_t moving, uint32_t other) {
        const uint32_t* tris = adj_.begin(moving);
        uint32_t vanishing[2] = {kNone, kNone};
        uint32_t n_vanishing = use_cones_ ? vanishing_triangles(moving, other, vanishing) : 0;
        for (uint32_t i = 0; i < adj_.count(moving); ++i) {
            const uint32_t* t = &tri_[3 * tris[i]];
            if (t[0] == other || t[1] == other || t[2] == other) continue; // vanishes
            int k = t[0] == moving ? 0 : t[1] == moving ? 1 : 2;
            Vec3 a = pos_[t[(k + 1) % 3]], b = pos_[t[(k + 2) % 3]], m = pos_[moving];
            Vec3 n_old = cross(a - m, b - m);
            Vec3 n_new = cross(a - p, b - p);
            double len_new = length(n_new), len_old = length(n_old);
            Vec3 e0 = a - p, e1 = b - p, e2 = b - a;
            double longest = std::max(dot(e0, e0), std::max(dot(e1, e1), dot(e2, e2)));
            if (!(len_new > 1e-10 * longest)) return false; // degenerate sliver
            if (dot(n_old, n_new) < cos_max_angle_ * len_old * len_new) return false;
            if (use_cones_) {
                // SPEC §2: the new normal must stay within the deviation limit of every original
                // normal the triangle will stand for, its own cone's and those of the vanishing
                // triangles it takes over (the ones it shares an edge with).
                NormalCone cone = absorbed_cone(tris[i], vanishing, n_vanishing);
                if (angle_between((1.0 / len_new) * n_new, cone.axis()) + cone.angle > max_deviation_) return false;
            }
        }
        return true;
    };
    if (!check(v, w)) return false;
    if (full_collapse && !check(w, v)) return false;
    return true;
}

// The (at most two) triangles of `moving`'s fan that hold the edge (moving, other): the ones a
// collapse along that edge removes.
uint32_t Engine::vanishing_triangles(uint32_t moving, uint32_t other, uint32_t out[2]) const {
    uint32_t n = 0;
    const uint32_t* tris = adj_.begin(moving);
    for (uint32_t i = 0; i < adj_.count(moving) && n < 2; ++i) {
        const uint32_t* t = &tri_[3 * tris[i]];
        if (t[0] == other || t[1] == other || t[2] == other) out[n++] = tris[i];
    }
    return n;
}

// The cone of triangle t once the vanishing triangles next to it (sharing an edge) are merged in.
NormalCone Engine::absorbed_cone(uint32_t t, const uint32_t* vanishing, uint32_t n_vanishing) const {
    NormalCone cone = cone_[t];
    const uint32_t* c = &tri_[3 * t];
    for (uint32_t j = 0; j < n_vanishing; ++j) {
        const uint32_t* d = &tri_[3 * vanishing[j]];
        int shared = 0;
        for (int x = 0; x < 3; ++x)
            shared += (d[x] == c[0]) + (d[x] == c[1]) + (d[x] == c[2]);
        if (shared == 2) cone = merge_cones(cone, cone_[vanishing[j]]);
    }
    return cone;
}

// SPEC §2 / issue 10: no surviving triangle may end up facing away from the original surface
// nearest to it (the fold that a chain of per-collapse normal tests lets through: thin parts whose
// two sides pass each other, folds that build up). Tested at the centroid of each triangle the
// collapse changes, against the closest original triangle. O(log F) per triangle.
bool Engine::faces_original(uint32_t v, uint32_t w, Vec3 p) {
    auto check = [&](uint32_t moving, uint32_t other) {
        const uint32_t* tris = adj_.begin(moving);
        for (uint32_t i = 0; i < adj_.count(moving); ++i) {
            uint32_t t = tris[i];
            const uint32_t* c = &tri_[3 * t];
            if (c[0] == other || c[1] == other || c[2] == other) continue; // vanishes
            Vec3 q[3];
            for (int k = 0; k < 3; ++k)
                q[k] = c[k] == moving ? p : pos_[c[k]];
            Vec3 n = cross(q[1] - q[0], q[2] - q[0]);
            // the centroid and a point towards each corner (barycentric 2/3, 1/6, 1/6)
            for (int s = 0; s < 4; ++s) {
                Vec3 at = s == 0 ? (1.0 / 3.0) * (q[0] + q[1] + q[2])
                                 : (2.0 / 3.0) * q[s - 1] + (1.0 / 6.0) * (q[s % 3] + q[(s + 1) % 3]);
                double xyz[3] = {at.x, at.y, at.z}, nearest[3];
                original_->squared_distance(xyz, &fold_hint_[t]);
                original_->unit_normal(fold_hint_[t], nearest);
                if (n.x * nearest[0] + n.y * nearest[1] + n.z * nearest[2] < 0) return false;
            }
        }
        return true;
    };
    return check(v, w) && (!pure_qem_ || check(w, v));
}

// Largest angle between two edges at v -> Low & Tan's silhouette weight cos(phi/2), through
// the paper's order-4 Taylor polynomial (§4.4, Eq. 7). Our reading: phi is Low & Tan's
// maximum angle between a pair of edges incident at the vertex.
double Engine::max_edge_angle_factor(uint32_t v) {
    unit_edges_.clear();
    for (const RingEntry& r : ring_v_)
        unit_edges_.push_back(normalized(pos_[r.vertex] - pos_[v]));
    double min_cos = 1.0;
    for (size_t i = 0; i < unit_edges_.size(); ++i)
        for (size_t j = i + 1; j < unit_edges_.size(); ++j)
            min_cos = std::min(min_cos, dot(unit_edges_[i], unit_edges_[j]));
    double phi = std::acos(std::max(-1.0, std::min(1.0, min_cos)));
    return cos_taylor4(phi / 2.0);
}

// The parts of each triangle T_k = (v, a, b) of v's fan that do not depend on the target:
// computed once per evaluation of v instead of once per candidate.
void Engine::gather_fan(uint32_t v) {
    fan_.clear();
    Vec3 pv = pos_[v];
    const uint32_t* tris = adj_.begin(v);
    bool fm = (active_mask_ & (1u << int(Measure::FMLOD))) != 0;
    bool corner = (active_mask_ & (1u << int(Measure::PVLODCorner))) != 0;
    for (uint32_t i = 0; i < adj_.count(v); ++i) {
        const uint32_t* t = &tri_[3 * tris[i]];
        int k = t[0] == v ? 0 : t[1] == v ? 1 : 2;
        FanEntry f;
        f.a = t[(k + 1) % 3];
        f.b = t[(k + 2) % 3];
        f.pa = pos_[f.a];
        f.pb = pos_[f.b];
        Vec3 c_old = cross(f.pa - pv, f.pb - pv);
        f.area_old = 0.5 * length(c_old);
        f.n_old = normalized(c_old);
        f.l_old = fm ? (length(f.pa - pv) + length(f.pb - pv) + length(f.pb - f.pa)) / 3.0 : 0.0;
        if (corner) {
            double c = dot(normalized(f.pa - pv), normalized(f.pb - pv));
            f.corner = cos_taylor4(0.5 * std::acos(std::max(-1.0, std::min(1.0, c))));
        } else {
            f.corner = 1.0;
        }
        fan_.push_back(f);
    }
}

// The measures of SPEC §3 for the half-edge collapse v -> w, summed over the surviving
// triangles T_k = (v, a, b) -> T'_k = (w, a, b).
void Engine::measure_costs(uint32_t v, uint32_t w, double phi_factor, CandidateCost* out) {
    // Expects fan_ = gather_fan(v).
    Vec3 pv = pos_[v], pw = pos_[w];
    double s[kMeasureCount] = {};
    for (const FanEntry& f : fan_) {
        if (f.a == w || f.b == w) continue; // the triangle vanishes
        Vec3 a = f.pa, b = f.pb;
        Vec3 c_new = cross(a - pw, b - pw);
        double area_old = f.area_old, area_new = 0.5 * length(c_new);
        Vec3 n_old = f.n_old, n_new = normalized(c_new);
        // theta_k = 1 - n_k . n'_k, "borrowed from Hussain et al. (2003a)" (paper, below Eq. 1)
        double theta = 1.0 - dot(n_old, n_new);
        auto active = [&](Measure m) { return (active_mask_ & (1u << int(m))) != 0; };
        // u1 = v1 - v2, u2 = v1 - v3, u3 = v6 - v1 in the paper's names (Fig. 3): v1 = v, v6 = w
        Vec3 u1 = pv - a, u2 = pv - b, u3 = pw - pv;
        if (active(Measure::DCLOD)) {
            // Eq. 1 as the prose of §4.1 reads it: "the summation of the average length of the
            // triangle t132 and the length of the edge e16" (our default reading)
            s[int(Measure::DCLOD)] += theta * (0.5 * (length(u1) + length(u2)) + length(u3));
        }
        if (active(Measure::DCLODPrinted)) {
            // Eq. 1 as printed, |0.5 (u1 + u2) + u3|, which equals |w - (a + b)/2|: v drops out
            s[int(Measure::DCLODPrinted)] += theta * length(0.5 * (u1 + u2) + u3);
        }
        if (active(Measure::TCLOD)) {
            // Eq. 3: theta |v1 - c|; our reading: c is the centroid of the base triangle
            // T'_k = (w, a, b) (Fig. 6), since the printed (v1+v2+v3)/3 ignores the target.
            Vec3 c = (1.0 / 3.0) * (pw + a + b);
            s[int(Measure::TCLOD)] += theta * length(pv - c);
        }
        if (active(Measure::TCLODPrinted)) {
            // Eq. 3 as printed: c = (v1 + v2 + v3)/3, the centroid of the old triangle
            Vec3 c = (1.0 / 3.0) * (pv + a + b);
            s[int(Measure::TCLODPrinted)] += theta * length(pv - c);
        }
        if (active(Measure::VolLOD)) {
            // Eq. 5: theta |(u1 x u2) . w|, u1 = v6 - v2, u2 = v3 - v2, w = v1 - v2 (6 x volume)
            s[int(Measure::VolLOD)] += theta * std::fabs(dot(cross(pw - a, b - a), pv - a));
        }
        // Eq. 7: d_k = |v . n|, the distance from v1 to the plane of the new triangle; the three
        // readings differ only in the silhouette weight C(x/2) and where it applies
        double d = std::fabs(dot(pv - a, n_new));
        if (active(Measure::PVLOD)) s[int(Measure::PVLOD)] += d; // times C(phi_v/2) below
        if (active(Measure::PVLODTheta)) s[int(Measure::PVLODTheta)] += d * cos_taylor4(0.5 * theta);
        if (active(Measure::PVLODCorner)) s[int(Measure::PVLODCorner)] += d * f.corner;
        if (active_mask_ & (1u << int(Measure::FMLOD))) {
            // Reconstruction of Hussain et al. 2003a: theta times the mean of the triangles'
            // mean edge lengths before and after.
            double l_old = f.l_old;
            double l_new = (length(a - pw) + length(b - pw) + length(b - a)) / 3.0;
            s[int(Measure::FMLOD)] += theta * 0.5 * (l_old + l_new);
        }
        if (active_mask_ & (1u << int(Measure::MELOD))) {
            // Reconstruction of Hussain et al. 2004: theta times the mean area before and after.
            s[int(Measure::MELOD)] += theta * 0.5 * (area_old + area_new);
        }
        if (active_mask_ & (1u << int(Measure::FMSLOD))) {
            // Reconstruction of Hussain et al. 2003b: theta times the area of the new triangle.
            s[int(Measure::FMSLOD)] += theta * area_new;
        }
    }
    s[int(Measure::PVLOD)] *= phi_factor;
    if (class_[v] == VertexClass::Boundary) {
        // Eqs. 2, 4, 6, 8: 50 Phi |v1 - v2| + 2 sum(...). Our reading of Phi (Fig. 4): the angle
        // at w between the old boundary edge (w, v) and the new one (w, v_other).
        uint32_t other = kNone;
        for (const RingEntry& r : ring_v_)
            if (r.edge_triangles == 1 && r.vertex != w) other = r.vertex;
        double phi = 0;
        if (other != kNone) {
            Vec3 e_old = normalized(pv - pw), e_new = normalized(pos_[other] - pw);
            phi = std::acos(std::max(-1.0, std::min(1.0, dot(e_old, e_new))));
        }
        double outline = 50.0 * phi * length(pv - pw);
        for (int m = 0; m < kMeasureCount; ++m)
            if (m != int(Measure::QEM)) s[m] = outline + 2.0 * s[m];
        out->outline_turn = phi;
    }
    if (active_mask_ & (1u << int(Measure::QEM))) {
        Quadric q = quadric_[v];
        q += quadric_[w];
        s[int(Measure::QEM)] = q.error(pw);
    }
    double total = 0;
    for (int m = 0; m < kMeasureCount; ++m) {
        out->per[m] = s[m];
        if (active_mask_ & (1u << m)) total += weight_[m] * s[m];
    }
    out->total = total;
    out->placement = pw;
}

// Pure QEM: full edge collapse with optimal placement (Garland & Heckbert 1997 §4). Where the
// target may not move (locked, or a Boundary target of a Centre vertex) p = w.
void Engine::qem_cost(uint32_t v, uint32_t w, CandidateCost* out) {
    Quadric q = quadric_[v];
    q += quadric_[w];
    Vec3 p = pos_[w];
    bool may_move =
        class_[w] != VertexClass::Locked && !(class_[w] == VertexClass::Boundary && class_[v] != VertexClass::Boundary);
    if (may_move) {
        Vec3 candidates[3] = {pos_[w], pos_[v], 0.5 * (pos_[v] + pos_[w])};
        double best = kInf;
        Vec3 opt;
        if (class_[v] == VertexClass::Boundary) {
            // A boundary collapse keeps the outline on the old outline: the optimum is
            // sought on the segment [w, v] only (SPEC §2: boundaries are kept).
            if (q.segment_optimum(pos_[w], pos_[v], &opt)) {
                best = q.error(opt);
                p = opt;
            }
        } else if (q.optimum(&opt) &&
                   length(opt - 0.5 * (pos_[v] + pos_[w])) < 2.0 * length(pos_[v] - pos_[w]) + 1e-12) {
            best = q.error(opt);
            p = opt;
        }
        for (Vec3 c : candidates) {
            double e = q.error(c);
            if (e < best) {
                best = e;
                p = c;
            }
        }
    }
    out->total = q.error(p);
    out->per = {};
    out->per[int(Measure::QEM)] = out->total;
    out->placement = p;
}

// The cost of v -> w, legal or not. Expects ring_v_ (and, for the vertex measures, fan_) of v.
void Engine::candidate_cost(uint32_t v, uint32_t w, double phi_factor, CandidateCost* out) {
    if (pure_qem_)
        qem_cost(v, w, out);
    else
        measure_costs(v, w, phi_factor, out);
}

bool Engine::candidate_legal(uint32_t v, uint32_t w, Vec3 p) {
    uint32_t n_opp = 0;
    return topology_legal(v, w, &n_opp) && geometry_legal(v, w, p, pure_qem_);
}

bool Engine::evaluate_candidate(uint32_t v, uint32_t w, double phi_factor, CandidateCost* out) {
    if (!pure_qem_) gather_fan(v);
    candidate_cost(v, w, phi_factor, out);
    return candidate_legal(v, w, out->placement);
}

// Paper §3 step (3): the vertex cost is the smallest cost over its legal collapses. The costs
// of all candidates come first (cheap, from the cached fan); legality, which is dearer, is
// tested in cost order and stops at the first legal one. Ties go to the earlier neighbour, as
// a plain scan would.
double Engine::evaluate(uint32_t v, uint32_t* target, Vec3* placement, std::array<double, kMeasureCount>* best_per) {
    *target = kNone;
    if (class_[v] == VertexClass::Locked || !vertex_alive_[v]) return kInf;
    gather_ring(v, ring_v_);
    if (!pure_qem_) gather_fan(v);
    double phi_factor = need_phi_ ? max_edge_angle_factor(v) : 1.0;
    bool boundary = class_[v] == VertexClass::Boundary;
    const bool by_turn = phi_first(v);
    if (best_per) {
        // --ratios auto wants every legal candidate's per-measure costs.
        best_per->fill(kInf);
        Candidate best{kInf, kInf, 0, Vec3()};
        for (uint32_t i = 0; i < ring_v_.size(); ++i) {
            const RingEntry& r = ring_v_[i];
            if (boundary && r.edge_triangles != 1) continue;
            if (!banned_.empty() && r.vertex == banned_[v]) continue; // the fold check refused it
            CandidateCost c;
            candidate_cost(v, r.vertex, phi_factor, &c);
            if (!candidate_legal(v, r.vertex, c.placement)) continue;
            for (int m = 0; m < kMeasureCount; ++m)
                (*best_per)[m] = std::min((*best_per)[m], c.per[m]);
            Candidate here{c.total, c.outline_turn, i, c.placement};
            if (c.total < kInf && (!(best.cost < kInf) || precedes(here, best, by_turn))) {
                best = here;
                *target = r.vertex;
                *placement = c.placement;
            }
        }
        return best.cost;
    }
    candidates_.clear();
    for (uint32_t i = 0; i < ring_v_.size(); ++i) {
        const RingEntry& r = ring_v_[i];
        // An interior edge has two triangles, a boundary edge one (anything else is refused by
        // topology_legal anyway).
        if (r.edge_triangles != (boundary ? 1u : 2u)) continue;
        CandidateCost c;
        candidate_cost(v, r.vertex, phi_factor, &c);
        if (!(c.total < kInf)) continue; // NaN or infinite: never chosen
        if (!banned_.empty() && r.vertex == banned_[v]) continue;
        candidates_.push_back({c.total, c.outline_turn, i, c.placement});
    }
    // Selection rather than a sort: the cheapest candidate is nearly always legal.
    while (!candidates_.empty()) {
        size_t m = 0;
        for (size_t i = 1; i < candidates_.size(); ++i)
            if (precedes(candidates_[i], candidates_[m], by_turn)) m = i;
        Candidate c = candidates_[m];
        uint32_t w = ring_v_[c.ring_index].vertex;
        if (candidate_legal(v, w, c.placement)) {
            *target = w;
            *placement = c.placement;
            return c.cost;
        }
        candidates_[m] = candidates_.back();
        candidates_.pop_back();
    }
    return kInf;
}

void Engine::setup_quadrics() {
    // Garland & Heckbert 1997: area-weighted face quadrics, plus, for every boundary edge, a
    // plane through the edge perpendicular to its face, weighted heavily (§6.1 "boundary
    // constraints") so that the outline is preserved.
    quadric_.assign(vertex_count_, Quadric());
    size_t nt = tri_.size() / 3;
    for (size_t t = 0; t < nt; ++t) {
        Vec3 p0 = pos_[tri_[3 * t]], p1 = pos_[tri_[3 * t + 1]], p2 = pos_[tri_[3 * t + 2]];
        Vec3 c = cross(p1 - p0, p2 - p0);
        double area = 0.5 * length(c);
        if (area <= 0) continue;
        Vec3 n = normalized(c);
        Quadric q = Quadric::plane(n, -dot(n, p0), area);
        for (int k = 0; k < 3; ++k)
            quadric_[tri_[3 * t + k]] += q;
    }
    for (uint32_t v = 0; v < vertex_count_; ++v) {
        gather_ring(v, ring_v_);
        for (const RingEntry& r : ring_v_) {
            if (r.edge_triangles != 1 || r.vertex < v) continue;
            // the face that holds the boundary edge (v, r.vertex)
            const uint32_t* tris = adj_.begin(v);
            for (uint32_t i = 0; i < adj_.count(v); ++i) {
                const uint32_t* t = &tri_[3 * tris[i]];
                if (t[0] != r.vertex && t[1] != r.vertex && t[2] != r.vertex) continue;
                Vec3 a = pos_[v], b = pos_[r.vertex];
                Vec3 fn = normalized(cross(pos_[t[1]] - pos_[t[0]], pos_[t[2]] - pos_[t[0]]));
                Vec3 edge = b - a;
                Vec3 n = normalized(cross(edge, fn));
                double weight = 1000.0 * dot(edge, edge);
                Quadric q = Quadric::plane(n, -dot(n, a), weight);
                quadric_[v] += q;
                quadric_[r.vertex] += q;
                break;
            }
        }
    }
}

void Engine::collapse(uint32_t v, uint32_t w, Vec3 p, CollapseTrace& trace) {
    // Paper §3 step (5): eliminate v, re-attach its fan to w.
    double move_v = length(pos_[v] - p);
    double move_w = length(pos_[w] - p);
    scratch_.assign(adj_.begin(v), adj_.begin(v) + adj_.count(v));
    float worst = float(level_error_);
    // Deviation estimate: how far the removed vertex (and, for QEM, the moved target) lies from
    // the planes of the new triangles, the same distance PVLOD's d_k measures (Eq. 7).
    double step = 0;
    Vec3 pv = pos_[v], pw = pos_[w];
    for (uint32_t t : scratch_) {
        const uint32_t* c = &tri_[3 * t];
        if (c[0] == w || c[1] == w || c[2] == w) continue;
        int k = c[0] == v ? 0 : c[1] == v ? 1 : 2;
        Vec3 a = pos_[c[(k + 1) % 3]], b = pos_[c[(k + 2) % 3]];
        Vec3 n = normalized(cross(a - p, b - p));
        step = std::max(step, std::fabs(dot(pv - a, n)));
        if (pure_qem_) step = std::max(step, std::fabs(dot(pw - a, n)));
    }
    if (use_cones_) {
        // the survivors next to the two vanishing triangles take over their original normals
        uint32_t vanishing[2] = {kNone, kNone};
        uint32_t n_vanishing = vanishing_triangles(v, w, vanishing);
        for (uint32_t t : scratch_) {
            const uint32_t* c = &tri_[3 * t];
            if (!(c[0] == w || c[1] == w || c[2] == w)) cone_[t] = absorbed_cone(t, vanishing, n_vanishing);
        }
        if (pure_qem_) // w moves too: its survivors next to the vanishing pair, as geometry_legal merged them
            for (uint32_t i = 0; i < adj_.count(w); ++i) {
                uint32_t t = adj_.begin(w)[i];
                const uint32_t* c = &tri_[3 * t];
                if (!(c[0] == v || c[1] == v || c[2] == v)) cone_[t] = absorbed_cone(t, vanishing, n_vanishing);
            }
    }
    float worst_dev = float(level_deviation_);
    float dead_dev = 0;
    for (uint32_t t : scratch_) {
        const uint32_t* c = &tri_[3 * t];
        if (c[0] == w || c[1] == w || c[2] == w) dead_dev = std::max(dead_dev, tri_deviation_[t]);
    }
    for (uint32_t t : scratch_) {
        uint32_t* c = &tri_[3 * t];
        if (c[0] == w || c[1] == w || c[2] == w) {
            tri_alive_[t] = 0;
            for (int k = 0; k < 3; ++k)
                if (c[k] != v) adj_.remove(c[k], t);
            trace.dead_triangles.push_back(t);
            continue;
        }
        int k = c[0] == v ? 0 : c[1] == v ? 1 : 2;
        c[k] = w;
        trace.corners.push_back(uint32_t(3 * t + k));
        adj_.append(w, t);
        tri_error_[t] = float(tri_error_[t] + move_v);
        worst = std::max(worst, tri_error_[t]);
        tri_deviation_[t] = float(std::max(tri_deviation_[t], dead_dev) + step);
        worst_dev = std::max(worst_dev, tri_deviation_[t]);
    }
    adj_.clear(v);
    vertex_alive_[v] = 0;
    if (pure_qem_) {
        const uint32_t* tris = adj_.begin(w);
        for (uint32_t i = 0; i < adj_.count(w); ++i) {
            uint32_t t = tris[i];
            // triangles that came from v already carry move_v; w's own ones move by move_w
            bool from_v = std::find(scratch_.begin(), scratch_.end(), t) != scratch_.end();
            if (!from_v) {
                tri_error_[t] = float(tri_error_[t] + move_w);
                tri_deviation_[t] = float(tri_deviation_[t] + step);
            }
            worst = std::max(worst, tri_error_[t]);
            worst_dev = std::max(worst_dev, tri_deviation_[t]);
        }
        pos_[w] = p;
        quadric_[w] += quadric_[v];
        Vec3 file = scale_ * p + centre_;
        trace.new_position.push_back(float(file.x));
        trace.new_position.push_back(float(file.y));
        trace.new_position.push_back(float(file.z));
    }
    level_error_ = worst;
    level_deviation_ = worst_dev;
    trace.deviation.push_back(float(level_deviation_));
    trace.removed_vertex.push_back(v);
    trace.target_vertex.push_back(w);
    trace.dead_offsets.push_back(uint32_t(trace.dead_triangles.size()));
    trace.corner_offsets.push_back(uint32_t(trace.corners.size()));
    trace.error.push_back(float(level_error_));
}

// ===========================================================================================
// Connectivity checker (geometry-central's validateConnectivity in spirit): run after every
// collapse by the tests.
// ===========================================================================================

void Engine::count_topology(long long* euler, size_t* boundary_components) const {
    // V - E + F over the live mesh, and the number of connected pieces of boundary edges.
    size_t nt = tri_.size() / 3;
    long long f = 0;
    std::vector<uint32_t> parent(vertex_count_);
    for (uint32_t i = 0; i < vertex_count_; ++i)
        parent[i] = i;
    auto find = [&](uint32_t x) {
        while (parent[x] != x)
            x = parent[x] = parent[parent[x]];
        return x;
    };
    std::vector<uint8_t> used(vertex_count_, 0);
    for (size_t t = 0; t < nt; ++t) {
        if (!tri_alive_[t]) continue;
        ++f;
        for (int k = 0; k < 3; ++k)
            used[tri_[3 * t + k]] = 1;
    }
    long long v_count = 0, e_count = 0;
    std::vector<uint8_t> on_boundary(vertex_count_, 0);
    std::vector<RingEntry> ring;
    std::vector<uint32_t> mark(vertex_count_, 0), slot(vertex_count_, 0);
    uint32_t epoch = 0;
    for (uint32_t v = 0; v < vertex_count_; ++v) {
        if (!used[v]) continue;
        ++v_count;
        collect_ring(adj_, tri_, v, mark, slot, epoch, ring);
        for (const RingEntry& r : ring) {
            if (r.vertex > v) ++e_count;
            if (r.edge_triangles == 1) {
                on_boundary[v] = 1;
                uint32_t a = find(v), b = find(r.vertex);
                if (a != b) parent[a] = b;
            }
        }
    }
    size_t comps = 0;
    for (uint32_t v = 0; v < vertex_count_; ++v)
        if (on_boundary[v] && find(v) == v) ++comps;
    *euler = v_count - e_count + f;
    *boundary_components = comps;
}

void Engine::validate(size_t index) const {
    auto fail = [&](const std::string& what) {
        std::ostringstream ss;
        ss << "invariant broken after collapse " << index << ": " << what;
        throw std::logic_error(ss.str());
    };
    size_t nt = tri_.size() / 3;
    for (size_t t = 0; t < nt; ++t) {
        if (!tri_alive_[t]) continue;
        const uint32_t* c = &tri_[3 * t];
        if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2])
            fail("triangle " + std::to_string(t) + " has a repeated vertex");
        for (int k = 0; k < 3; ++k)
            if (!vertex_alive_[c[k]]) fail("triangle " + std::to_string(t) + " uses a removed vertex");
        Vec3 n = cross(pos_[c[1]] - pos_[c[0]], pos_[c[2]] - pos_[c[0]]);
        if (!(length(n) > 0)) {
            // Only a collapse that makes a triangle degenerate is a fault: with an extreme
            // coordinate range (1e17 beside 1) the unit-diagonal normalisation can leave input
            // triangles degenerate from the start.
            if (dot(tri_normal_[t], tri_normal_[t]) > 0) fail("triangle " + std::to_string(t) + " became degenerate");
            continue;
        }
        if (dot(normalized(n), tri_normal_[t]) < cos_max_angle_ - 1e-9)
            fail("triangle " + std::to_string(t) + " flipped");
    }
    std::vector<std::pair<uint32_t, uint32_t>> links;
    for (uint32_t v = 0; v < vertex_count_; ++v) {
        if (!vertex_alive_[v] || class_[v] == VertexClass::Locked) continue;
        VertexClass now = classify_fan(v, adj_.begin(v), adj_.count(v), tri_, links);
        if (now != class_[v])
            fail("vertex " + std::to_string(v) + " changed class (fan no longer a single " +
                 (class_[v] == VertexClass::Centre ? "cycle)" : "path)"));
    }
    long long euler;
    size_t comps;
    count_topology(&euler, &comps);
    if (euler != euler_)
        fail("Euler characteristic changed from " + std::to_string(euler_) + " to " + std::to_string(euler));
    if (comps != boundary_components_)
        fail("boundary loops changed from " + std::to_string(boundary_components_) + " to " + std::to_string(comps));
}

void Engine::init(CollapseTrace& trace) {
    vertex_count_ = mesh_.vertex_count();
    tri_ = mesh_.indices;
    size_t nt = tri_.size() / 3;
    tri_alive_.assign(nt, 1);
    tri_error_.assign(nt, 0.0f);
    tri_deviation_.assign(nt, 0.0f);
    vertex_alive_.assign(vertex_count_, 1);
    mark_.assign(vertex_count_, 0);
    slot_.assign(vertex_count_, 0);
    target_.assign(vertex_count_, kNone);
    cos_max_angle_ = std::cos(options_.max_normal_angle_degrees * M_PI / 180.0);
    use_cones_ = options_.max_normal_deviation_degrees > 0;
    max_deviation_ = options_.max_normal_deviation_degrees * M_PI / 180.0;

    // SPEC §4: costs are computed on the mesh scaled to a unit bounding-box diagonal.
    double lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};
    for (size_t i = 0; i < vertex_count_; ++i)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], double(mesh_.positions[3 * i + k]));
            hi[k] = std::max(hi[k], double(mesh_.positions[3 * i + k]));
        }
    centre_ = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
    double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                            (hi[2] - lo[2]) * (hi[2] - lo[2]));
    scale_ = diag > 0 ? diag : 1.0;
    pos_.resize(vertex_count_);
    for (size_t i = 0; i < vertex_count_; ++i) {
        Vec3 p{mesh_.positions[3 * i], mesh_.positions[3 * i + 1], mesh_.positions[3 * i + 2]};
        pos_[i] = (1.0 / scale_) * (p - centre_);
    }
    adj_.build(tri_, vertex_count_);
    if (options_.refuse_folds) {
        Mesh normalised;
        normalised.indices = tri_;
        normalised.positions.resize(3 * vertex_count_);
        for (size_t i = 0; i < vertex_count_; ++i) {
            normalised.positions[3 * i] = float(pos_[i].x);
            normalised.positions[3 * i + 1] = float(pos_[i].y);
            normalised.positions[3 * i + 2] = float(pos_[i].z);
        }
        original_ = std::make_unique<ClosestPointTree>(normalised);
        fold_hint_.assign(nt, UINT32_MAX);
        banned_.assign(vertex_count_, kNone);
    }
    if (use_cones_) {
        cone_.resize(nt);
        for (size_t t = 0; t < nt; ++t) {
            Vec3 n =
                normalized(cross(pos_[tri_[3 * t + 1]] - pos_[tri_[3 * t]], pos_[tri_[3 * t + 2]] - pos_[tri_[3 * t]]));
            cone_[t] = {float(n.x), float(n.y), float(n.z), 0.0f};
        }
    }
    trace.classification = classify_vertices(mesh_);
    class_ = trace.classification.classes;

    // Blend (paper §6): cost = sum_m p_m r_m cost_m with p the normalised weights.
    const MethodDescriptor& method = options_.method;
    auto p = method.normalized_weights();
    pure_qem_ = method.is_pure_qem();
    for (int m = 0; m < kMeasureCount; ++m)
        if (p[m] > 0) active_mask_ |= 1u << m;
    need_phi_ = (active_mask_ & (1u << int(Measure::PVLOD))) != 0;
    if (active_mask_ & (1u << int(Measure::QEM))) setup_quadrics();
    bool single = method.active_count() == 1;
    for (int m = 0; m < kMeasureCount; ++m) {
        trace.ratios[m] = single ? 1.0 : measure_info(Measure(m)).paper_ratio;
        weight_[m] = p[m] * trace.ratios[m];
    }
}

CandidateReport Engine::probe(uint32_t v, uint32_t w) {
    CandidateReport report;
    CollapseTrace trace;
    init(trace);
    report.ratios = trace.ratios;
    if (v >= vertex_count_ || w >= vertex_count_ || class_[v] == VertexClass::Locked) return report;
    gather_ring(v, ring_v_);
    bool neighbour = false;
    for (const RingEntry& r : ring_v_)
        neighbour |= r.vertex == w;
    if (!neighbour) return report;
    double phi = need_phi_ ? max_edge_angle_factor(v) : 1.0;
    CandidateCost c;
    report.legal = evaluate_candidate(v, w, phi, &c);
    if (report.legal) {
        report.total = c.total;
        report.per_measure = c.per;
        report.placement = {float(scale_ * c.placement.x + centre_.x), float(scale_ * c.placement.y + centre_.y),
                            float(scale_ * c.placement.z + centre_.z)};
        report.outline_turn = c.outline_turn;
    }
    Vec3 chosen_placement;
    evaluate(v, &report.chosen_target, &chosen_placement, nullptr);
    return report;
}

CollapseTrace Engine::run() {
    auto start = std::chrono::steady_clock::now();
    CollapseTrace trace;
    init(trace);
    const MethodDescriptor& method = options_.method;
    auto p = method.normalized_weights();
    bool single = method.active_count() == 1;
    size_t nt = tri_.size() / 3;

    // Initial evaluation (step 3). With --ratios auto the per-measure costs are collected
    // first and r_m = 1 / median(initial costs of m) (SPEC §4).
    VertexHeap heap(vertex_count_);
    std::vector<Vec3> placement(pure_qem_ ? vertex_count_ : 0);
    if (!single && method.ratio_mode == RatioMode::Auto) {
        for (int m = 0; m < kMeasureCount; ++m)
            weight_[m] = (active_mask_ & (1u << m)) ? 1.0 : 0.0;
        std::vector<std::vector<double>> per(kMeasureCount);
        for (uint32_t v = 0; v < vertex_count_; ++v) {
            uint32_t t;
            Vec3 pl;
            std::array<double, kMeasureCount> best_per;
            evaluate(v, &t, &pl, &best_per);
            if (t == kNone) continue;
            for (int m = 0; m < kMeasureCount; ++m)
                if ((active_mask_ & (1u << m)) && std::isfinite(best_per[m]) && best_per[m] > 0)
                    per[m].push_back(best_per[m]);
        }
        for (int m = 0; m < kMeasureCount; ++m) {
            double r = 1.0;
            if (!per[m].empty()) {
                std::nth_element(per[m].begin(), per[m].begin() + per[m].size() / 2, per[m].end());
                r = 1.0 / per[m][per[m].size() / 2];
            }
            trace.ratios[m] = (active_mask_ & (1u << m)) ? r : 1.0;
            weight_[m] = p[m] * trace.ratios[m];
        }
    }
    std::vector<uint32_t> stuck; // alive, unlocked vertices with no legal collapse right now
    auto refresh = [&](uint32_t v) {
        Vec3 pl;
        double c = evaluate(v, &target_[v], &pl, nullptr);
        if (pure_qem_) placement[v] = pl;
        if (target_[v] == kNone) {
            heap.erase(v);
            if (vertex_alive_[v] && class_[v] != VertexClass::Locked) stuck.push_back(v);
        } else {
            heap.update(v, c);
        }
    };
    for (uint32_t v = 0; v < vertex_count_; ++v)
        refresh(v);

    if (options_.check_invariants) {
        count_topology(&euler_, &boundary_components_);
        tri_normal_.resize(nt);
        for (size_t t = 0; t < nt; ++t)
            tri_normal_[t] =
                normalized(cross(pos_[tri_[3 * t + 1]] - pos_[tri_[3 * t]], pos_[tri_[3 * t + 2]] - pos_[tri_[3 * t]]));
    }

    // Every vertex but a handful goes: room for all collapses up front (no regrowth copies).
    trace.removed_vertex.reserve(vertex_count_);
    trace.target_vertex.reserve(vertex_count_);
    trace.dead_offsets.reserve(vertex_count_ + 1);
    trace.corner_offsets.reserve(vertex_count_ + 1);
    trace.dead_triangles.reserve(nt);
    trace.corners.reserve(2 * nt);
    trace.error.reserve(vertex_count_);
    trace.deviation.reserve(vertex_count_);
    trace.cost.reserve(vertex_count_);
    trace.dead_offsets.push_back(0);
    trace.corner_offsets.push_back(0);
    size_t progress_step = std::max<size_t>(1, vertex_count_ / 100);
    std::vector<uint32_t> affected;
    size_t live_triangles = nt;
    while (trace.collapse_count() < options_.max_collapses && live_triangles > options_.min_triangles) {
        if (heap.empty()) {
            // No queued collapse: re-test the stuck vertices once, their neighbourhoods may
            // have changed in ways their own fans did not show (the link condition looks at w).
            std::vector<uint32_t> retry;
            retry.swap(stuck);
            std::sort(retry.begin(), retry.end());
            retry.erase(std::unique(retry.begin(), retry.end()), retry.end());
            for (uint32_t v : retry)
                if (vertex_alive_[v]) refresh(v);
            if (heap.empty()) break;
        }
        uint32_t v = heap.top();
        uint32_t w = target_[v];
        double cost = heap.key(v);
        // Lazy validation: the neighbourhood of w may have changed since v was evaluated.
        // A vertex measure's cost of v -> w depends on v's fan only, which has not changed
        // (v would have been re-evaluated), so legality is all there is to check; QEM's
        // placement is recomputed.
        CandidateCost check;
        gather_ring(v, ring_v_);
        bool still_legal = w != kNone && vertex_alive_[w];
        if (still_legal) {
            ring_tmp_ = ring_v_;
            if (pure_qem_) {
                still_legal = evaluate_candidate(v, w, 1.0, &check);
            } else {
                check.placement = pos_[w];
                still_legal = candidate_legal(v, w, pos_[w]);
            }
        }
        if (still_legal && original_ && !faces_original(v, w, check.placement)) {
            // Tested here, once per collapse, rather than for every candidate of every
            // evaluation: v is evaluated again without w until its neighbourhood changes. A
            // second refusal before then takes v out of the queue until a neighbour's collapse
            // re-evaluates it (not into `stuck`: the retry when the queue runs dry would pick the
            // same targets again, forever).
            if (banned_[v] != kNone) {
                heap.erase(v);
                continue;
            }
            banned_[v] = w;
            still_legal = false;
        }
        if (!still_legal) {
            refresh(v);
            continue;
        }
        heap.erase(v);
        // Neighbours to re-evaluate (step 5): the target and v's former neighbours; for QEM,
        // whose target moves, the whole new ring of w.
        affected.clear();
        for (const RingEntry& r : ring_tmp_)
            affected.push_back(r.vertex);
        collapse(v, w, pure_qem_ ? check.placement : pos_[w], trace);
        trace.cost.push_back(float(cost));
        live_triangles -= trace.dead_offsets[trace.collapse_count()] - trace.dead_offsets[trace.collapse_count() - 1];
        if (options_.check_invariants) {
            validate(trace.collapse_count() - 1);
            for (size_t i = trace.corner_offsets[trace.collapse_count() - 1]; i < trace.corners.size(); ++i) {
                uint32_t t = trace.corners[i] / 3;
                tri_normal_[t] = normalized(
                    cross(pos_[tri_[3 * t + 1]] - pos_[tri_[3 * t]], pos_[tri_[3 * t + 2]] - pos_[tri_[3 * t]]));
            }
            if (pure_qem_) {
                const uint32_t* tris = adj_.begin(w);
                for (uint32_t i = 0; i < adj_.count(w); ++i) {
                    uint32_t t = tris[i];
                    tri_normal_[t] = normalized(
                        cross(pos_[tri_[3 * t + 1]] - pos_[tri_[3 * t]], pos_[tri_[3 * t + 2]] - pos_[tri_[3 * t]]));
                }
            }
        }
        if (pure_qem_) {
            gather_ring(w, ring_w_);
            for (const RingEntry& r : ring_w_)
                affected.push_back(r.vertex);
        }
        if (!method.fastest) {
            std::sort(affected.begin(), affected.end());
            affected.erase(std::unique(affected.begin(), affected.end()), affected.end());
            for (uint32_t x : affected)
                if (vertex_alive_[x]) {
                    if (!banned_.empty()) banned_[x] = kNone; // its neighbourhood changed
                    refresh(x);
                }
        }
        if (options_.progress && trace.collapse_count() % progress_step == 0) {
            if (!options_.progress(double(trace.collapse_count()) / double(vertex_count_))) {
                trace.cancelled = true;
                break;
            }
        }
    }
    trace.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return trace;
}

} // namespace

CollapseTrace simplify(const Mesh& mesh, const SimplifyOptions& options) {
    Engine engine(mesh, options);
    return engine.run();
}

CandidateReport evaluate_collapse(const Mesh& mesh, uint32_t removed_vertex, uint32_t target_vertex,
                                  const SimplifyOptions& options) {
    Engine engine(mesh, options);
    return engine.probe(removed_vertex, target_vertex);
}

} // namespace lod
