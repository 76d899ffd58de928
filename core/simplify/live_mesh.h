// lodlab core, internal: the mesh the collapse engine works on and its adjacency (include only
// from core/*.cpp).
//
// Flat arrays in the style of meshoptimizer: positions normalised to a unit bounding-box diagonal
// (docs/measures.md, the blend), the triangle corners, alive flags, the class of every vertex, and per vertex the list
// of its incident triangles. A half-edge collapse v -> w kills the (one or two) triangles on the
// edge (v, w) and moves every other triangle of v's fan to w.
#pragma once

#include "lodlab/classify.h"
#include "lodlab/mesh.h"
#include "simplify/adjacency.h"
#include "util/vec3.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace lod {
namespace detail {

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
