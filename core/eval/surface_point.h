// lodlab core, internal: a point of a triangle as barycentric weights, shared by the
// attribute deviation (eval/deviation.cpp) and the per-level measured error
// (sequence/level_error.cpp).
#pragma once

#include "lodlab/mesh.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace lod {
namespace detail {

// The closest point of triangle (a, b, c) to p as barycentric weights (the plane's projection
// when it falls inside, else the closest point of the nearest edge).
inline std::array<double, 3> closest_weights(const double p[3], const float* a, const float* b, const float* c) {
    double e0[3], e1[3], d[3];
    for (int k = 0; k < 3; ++k) {
        e0[k] = double(b[k]) - a[k];
        e1[k] = double(c[k]) - a[k];
        d[k] = p[k] - a[k];
    }
    auto dot = [](const double* x, const double* y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
    double d00 = dot(e0, e0), d01 = dot(e0, e1), d11 = dot(e1, e1), d20 = dot(d, e0), d21 = dot(d, e1);
    double den = d00 * d11 - d01 * d01;
    if (den > 1e-30) {
        double v = (d11 * d20 - d01 * d21) / den, w = (d00 * d21 - d01 * d20) / den;
        if (v >= 0 && w >= 0 && v + w <= 1) return {1 - v - w, v, w};
    }
    // on an edge: the best of the three segments
    const float* q[3] = {a, b, c};
    std::array<double, 3> best{1, 0, 0};
    double best_d = INFINITY;
    for (int i = 0; i < 3; ++i) {
        const float *s = q[i], *e = q[(i + 1) % 3];
        double se[3] = {double(e[0]) - s[0], double(e[1]) - s[1], double(e[2]) - s[2]};
        double sp[3] = {p[0] - s[0], p[1] - s[1], p[2] - s[2]};
        double len = dot(se, se);
        double t = len > 0 ? std::clamp(dot(sp, se) / len, 0.0, 1.0) : 0.0;
        double r[3] = {sp[0] - t * se[0], sp[1] - t * se[1], sp[2] - t * se[2]};
        double dd = dot(r, r);
        if (dd < best_d) {
            best_d = dd;
            best = {0, 0, 0};
            best[size_t(i)] = 1 - t;
            best[size_t((i + 1) % 3)] = t;
        }
    }
    return best;
}

// The same for triangle t of `m`.
inline std::array<double, 3> closest_weights(const Mesh& m, size_t t, const double p[3]) {
    const uint32_t* c = &m.indices[3 * t];
    return closest_weights(p, &m.positions[3 * size_t(c[0])], &m.positions[3 * size_t(c[1])],
                           &m.positions[3 * size_t(c[2])]);
}

// Twice the area vector of triangle t of `m`.
inline std::array<double, 3> triangle_cross(const Mesh& m, size_t t) {
    const float* a = &m.positions[3 * size_t(m.indices[3 * t])];
    const float* b = &m.positions[3 * size_t(m.indices[3 * t + 1])];
    const float* c = &m.positions[3 * size_t(m.indices[3 * t + 2])];
    double e0[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
    double e1[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
    return {e0[1] * e1[2] - e0[2] * e1[1], e0[2] * e1[0] - e0[0] * e1[2], e0[0] * e1[1] - e0[1] * e1[0]};
}

/// The unit shading normal of triangle t of `m` at barycentric weights `b` (zero where it is
/// degenerate): its wedges' normals interpolated (`wedge_normals`), else, with
/// `vertex_normals` (3 per vertex), those of its corners' vertices (through `vertex_map`, when
/// given, from m's vertex ids to the array's), else the triangle's own normal.
inline std::array<double, 3> shading_normal_at(const Mesh& m, size_t t, const std::array<double, 3>& b,
                                               bool wedge_normals, const float* vertex_normals = nullptr,
                                               const uint32_t* vertex_map = nullptr) {
    std::array<double, 3> n{0, 0, 0};
    if (wedge_normals || vertex_normals) {
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = m.indices[3 * t + size_t(k)];
            const float* x = wedge_normals ? &m.wedges.normal[3 * size_t(m.wedges.corner[3 * t + size_t(k)])]
                                           : &vertex_normals[3 * size_t(vertex_map ? vertex_map[v] : v)];
            for (int q = 0; q < 3; ++q)
                n[size_t(q)] += b[size_t(k)] * x[q];
        }
    } else {
        n = triangle_cross(m, t);
    }
    double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (l > 0)
        for (double& x : n)
            x /= l;
    return n;
}

} // namespace detail
} // namespace lod
