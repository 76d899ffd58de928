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

    /// Builds the cones of triangle normals that all_face() prunes with (16 bytes a node, about
    /// 4 bytes a triangle); without them all_face() tests every triangle near enough.
    void build_normal_cones();
    /// True when no triangle within distance `radius` of `center` faces away from the unit
    /// direction n: every such triangle's unit normal u (zero for a degenerate one) has
    /// u . n >= 0. Conservative: it may answer false for triangles that only come close to
    /// facing away (a margin of 1e-9 in the dot product), never true wrongly. Whatever point
    /// lies within `radius` of `center`, the triangle nearest it is among those tested.
    bool all_face(const double center[3], double radius, const double n[3]) const;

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
    /// Per node, after build_normal_cones(): a unit axis and the sine of the cone's half angle
    /// (2 where the cone is wider than a hemisphere, so it cannot prune; -1 where the node holds
    /// degenerate triangles only).
    struct Cone {
        float x, y, z, sin_angle;
    };
    std::vector<Cone> cones_;
    uint32_t build(uint32_t first, uint32_t count, std::vector<float>& centroids);
};

} // namespace lod
