// lodlab core, internal: the mesh the collapse engine works on and its adjacency (include only
// from core/*.cpp).
//
// Flat arrays in the style of meshoptimizer: positions normalised to a unit bounding-box diagonal
// (SPEC §4), the triangle corners, alive flags, the class of every vertex, and per vertex the list
// of its incident triangles. A half-edge collapse v -> w kills the (one or two) triangles on the
// edge (v, w) and moves every other triangle of v's fan to w.
#pragma once

#include "classify.h"
#include "mesh.h"
#include "vec3.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace lod {
namespace detail {

constexpr uint32_t kNone = UINT32_MAX;

/// Per-vertex list of incident triangles in one arena; a list that outgrows its slot moves to
/// the end of the arena with twice the room (amortised O(1) append, no per-vertex allocation).
/// Each corner remembers where it sits in its vertex's list, so removal is O(1) too, even
/// around a vertex of very high valence.
class Adjacency {
public:
    void build(const std::vector<uint32_t>& tri, size_t vertex_count);
    const uint32_t* begin(uint32_t v) const { return &arena_[begin_[v]]; }
    uint32_t count(uint32_t v) const { return count_[v]; }
    /// Adds triangle t, which must already hold v in one corner.
    void append(uint32_t v, uint32_t t);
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

/// A neighbour of a vertex and the number of live triangles on the edge to it.
struct RingEntry {
    uint32_t vertex;
    uint32_t edge_triangles;
};

/// Per-vertex scratch stamped with an epoch: "seen in this walk" without clearing an array.
struct VertexMarks {
    std::vector<uint32_t> mark, slot;
    uint32_t epoch = 0;

    void resize(size_t n) {
        mark.assign(n, 0);
        slot.assign(n, 0);
        epoch = 0;
    }
    uint32_t next() {
        if (++epoch == 0) {
            std::fill(mark.begin(), mark.end(), 0);
            epoch = 1;
        }
        return epoch;
    }
};

/// Disjoint sets of vertex ids (union-find with path halving): the checker's boundary loops and
/// reach_bound's pieces.
struct DisjointSets {
    std::vector<uint32_t> parent;

    explicit DisjointSets(size_t n) : parent(n) {
        for (size_t i = 0; i < n; ++i)
            parent[i] = uint32_t(i);
    }
    uint32_t find(uint32_t x) {
        while (parent[x] != x)
            x = parent[x] = parent[parent[x]];
        return x;
    }
    void unite(uint32_t a, uint32_t b) {
        a = find(a), b = find(b);
        if (a != b) parent[a] = b;
    }
};

/// The distinct neighbours of v, each with the number of live triangles on the edge to it.
/// O(valence).
void collect_ring(const Adjacency& adj, const std::vector<uint32_t>& tri, uint32_t v, VertexMarks& marks,
                  std::vector<RingEntry>& ring);

inline bool holds(const uint32_t* t, uint32_t x) { return t[0] == x || t[1] == x || t[2] == x; }
/// The corner of t that holds v (t must hold it).
inline int corner_of(const uint32_t* t, uint32_t v) { return t[0] == v ? 0 : t[1] == v ? 1 : 2; }

struct LiveMesh {
    size_t vertex_count = 0;
    std::vector<Vec3> pos; ///< normalised to a unit bounding-box diagonal
    Vec3 centre;           ///< file position = scale * pos + centre
    double scale = 1;
    std::vector<uint32_t> tri;
    std::vector<uint8_t> tri_alive;
    std::vector<uint8_t> vertex_alive;
    std::vector<VertexClass> cls;
    Adjacency adj;
    VertexMarks marks;
    /// Memoised per triangle: its unit normal (zero when degenerate) and |cross| (twice its area),
    /// in the corner order of `tri`. Whoever changes a triangle calls update_triangle (32 B a
    /// triangle; saves the fan gather a cross product, a square root and a division per
    /// triangle of every evaluation).
    struct TriangleGeometry {
        Vec3 normal;
        double cross_length;
    };
    std::vector<TriangleGeometry> tri_geometry; // one 32-byte record: normal and length together

    void update_triangle(uint32_t t) {
        const uint32_t* c = corners(t);
        Vec3 cr = cross(pos[c[1]] - pos[c[0]], pos[c[2]] - pos[c[0]]);
        double l = length(cr);
        tri_geometry[t] = {l > 0 ? (1.0 / l) * cr : Vec3{}, l};
    }

    /// Copies and normalises `mesh`, builds the adjacency; `classes` from classify_vertices.
    void init(const Mesh& mesh, std::vector<VertexClass> classes);
    size_t triangle_count() const { return tri.size() / 3; }
    const uint32_t* corners(uint32_t t) const { return &tri[3 * size_t(t)]; }
    Vec3 file_position(Vec3 p) const { return scale * p + centre; }
    /// Unit normal of live triangle t (zero when degenerate), computed afresh.
    Vec3 unit_normal(uint32_t t) const {
        const uint32_t* c = corners(t);
        return normalized(cross(pos[c[1]] - pos[c[0]], pos[c[2]] - pos[c[0]]));
    }
    void gather_ring(uint32_t v, std::vector<RingEntry>& ring) { collect_ring(adj, tri, v, marks, ring); }
    /// The (at most two) triangles of `moving`'s fan that hold the edge (moving, other): the ones
    /// a collapse along that edge removes.
    uint32_t vanishing_triangles(uint32_t moving, uint32_t other, uint32_t out[2]) const {
        uint32_t n = 0;
        const uint32_t* tris = adj.begin(moving);
        for (uint32_t i = 0; i < adj.count(moving) && n < 2; ++i)
            if (holds(corners(tris[i]), other)) out[n++] = tris[i];
        return n;
    }
};

} // namespace detail
} // namespace lod
