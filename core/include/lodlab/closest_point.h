// lodlab core: closest-point queries against a fixed triangle mesh (a 4-wide AABB tree over its
// triangles), the spatial index under Metro (lodlab/metro.h) and the engine's fold tests.
#pragma once

#include "lodlab/mesh.h"

#include <cstdint>
#include <vector>

namespace lod {

/// Closest-point queries against a fixed triangle mesh: median splits, gathered four children to
/// a node, built in O(F log F). Exposed for tests and tools.
class ClosestPointTree {
public:
    explicit ClosestPointTree(const Mesh& mesh);
    /// Squared distance from p to the mesh; `hint` (a triangle id, or UINT32_MAX) seeds the
    /// search bound, and on return holds the triangle that was closest. Of equally near
    /// triangles it is always the same one (the least index in the mesh), whatever the hint.
    double squared_distance(const double p[3], uint32_t* hint = nullptr) const;
    /// Unit normal of the triangle a query left in `hint` (zero for a degenerate one).
    void unit_normal(uint32_t hint, double n[3]) const;
    /// The mesh's triangle index of a hint a query returned (hints are the tree's own order).
    uint32_t triangle_of(uint32_t hint) const { return order_[hint]; }

    /// Builds the cones of triangle normals that all_face() prunes with (64 bytes a node, about
    /// 5 bytes a triangle); without them all_face() tests every triangle near enough.
    void build_normal_cones();
    /// True when no triangle within distance `radius` of `center` faces away from the unit
    /// direction n: every such triangle's unit normal u (zero for a degenerate one) has
    /// u . n >= 0. Conservative: it may answer false for triangles that only come close to
    /// facing away (a margin of 1e-9 in the dot product), never true wrongly. Whatever point
    /// lies within `radius` of `center`, the triangle nearest it is among those tested.
    bool all_face(const double center[3], double radius, const double n[3]) const;

private:
    /// Four children's boxes, axis by axis, and what each child is: a leaf (`count` triangles
    /// from slot `child`), a node (`count` 0, `child` its index) or nothing (kEmptyChild).
    struct WideNode {
        float lo[3][4], hi[3][4];
        uint32_t child[4];
        uint32_t count[4];
    };
    static constexpr uint32_t kEmptyChild = UINT32_MAX;
    std::vector<WideNode> nodes_;
    std::vector<uint32_t> order_;
    /// 9 per triangle, in order_ order: the mesh's own float positions, so keeping them as floats
    /// loses nothing (queries widen them to double), at half the memory of doubles.
    std::vector<float> corners_;
    float scale_ = 0; ///< the largest coordinate magnitude: the box bounds' rounding margin
    /// Per node and child, after build_normal_cones(): a unit axis and the sine of the cone's
    /// half angle (2 where the cone is wider than a hemisphere, so it cannot prune; -1 where the
    /// child holds degenerate triangles only, or nothing).
    struct ChildCones {
        float x[4] = {}, y[4] = {}, z[4] = {}, sin_angle[4] = {-1, -1, -1, -1};
    };
    std::vector<ChildCones> cones_;
    static void box_bounds(const WideNode& node, const float qf[3], float delta, double out[4]);
    float query_delta(const double q[3]) const;
};

} // namespace lod
