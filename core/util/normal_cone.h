// lodlab core, internal: cones of unit normals (include only from core/*.cpp).
#pragma once

#include "util/vec3.h"

#include <algorithm>
#include <cmath>

namespace lod {
namespace detail {

/// A cone of unit normals: every normal within `angle` (radians) of `axis`. pmp-library's
/// normal-deviation idea (after Sander et al. 2000's normal cones): each triangle keeps the cone
/// of the original normals of the surface it has come to stand for, so that a collapse can be
/// refused when a triangle would face too far from any of them. Floats: 16 bytes a triangle.
struct NormalCone {
    float x = 0, y = 0, z = 1, angle = 0;
    Vec3 axis() const { return {x, y, z}; }
};

inline double angle_between(Vec3 a, Vec3 b) { return std::acos(std::max(-1.0, std::min(1.0, dot(a, b)))); }

/// The smallest cone holding both (exact for two cones on the sphere).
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

} // namespace detail
} // namespace lod
