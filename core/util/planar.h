// lodlab core, internal: plane geometry in texture space (include only from core/*.cpp).
#pragma once

#include <cmath>

namespace lod {
namespace detail {

/// The barycentric weights of p in the triangle q[0], q[1], q[2] of the plane: p = q0 + b1 (q1 -
/// q0) + b2 (q2 - q0). False, with nothing written, when the triangle has no area.
inline bool barycentric_2d(const float* const q[3], const double p[2], double* b1, double* b2) {
    double e1[2] = {double(q[1][0]) - q[0][0], double(q[1][1]) - q[0][1]};
    double e2[2] = {double(q[2][0]) - q[0][0], double(q[2][1]) - q[0][1]};
    double d[2] = {p[0] - q[0][0], p[1] - q[0][1]};
    double det = e1[0] * e2[1] - e1[1] * e2[0];
    if (!(std::fabs(det) > 0)) return false;
    *b1 = (d[0] * e2[1] - d[1] * e2[0]) / det;
    *b2 = (e1[0] * d[1] - e1[1] * d[0]) / det;
    return true;
}

} // namespace detail
} // namespace lod
