// lodlab core: closest-point queries against a fixed triangle mesh (a median-split AABB tree
// over its triangles), the spatial index under Metro (lodlab/metro.h) and the engine's fold tests.
#pragma once

#include "lodlab/mesh.h"

#include <cstdint>
#include <vector>

namespace lod {

/// Closest-point queries against a fixed triangle mesh (a median-split AABB tree over the
/// triangles, built in O(F log F)). Exposed for tests and tools.
class ClosestPointTree {
public:
    explicit ClosestPointTree(const Mesh& mesh);
    /// Squared distance from p to the mesh; `hint` (a triangle id, or UINT32_MAX) seeds the
    /// search bound, and on return holds the triangle that was closest.
    double squared_distance(const double p[3], uint32_t* hint = nullptr) const;
    /// Unit normal of the triangle a query left in `hint` (zero for a degenerate one).
    void unit_normal(uint32_t hint, double n[3]) const;
    /// The mesh's triangle index of a hint a query returned (hints are the tree's own order).
    uint32_t triangle_of(uint32_t hint) const { return order_[hint]; }

private:
    struct Node {
        float lo[3], hi[3];
        uint32_t first; ///< leaf: first triangle in order_; inner: right child (left is this+1)
        uint32_t count; ///< leaf: triangle count; inner: 0
    };
    std::vector<Node> nodes_;
    std::vector<uint32_t> order_;
    /// 9 per triangle, in order_ order: the mesh's own float positions, so keeping them as floats
    /// loses nothing (queries widen them to double), at half the memory of doubles.
    std::vector<float> corners_;
    uint32_t build(uint32_t first, uint32_t count, std::vector<float>& centroids);
};

} // namespace lod
