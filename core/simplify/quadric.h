// lodlab core, internal: the symmetric 4x4 error quadric of Garland & Heckbert 1997 and its
// minimisers (include only from core/*.cpp).
#pragma once

#include "util/vec3.h"

#include <algorithm>
#include <cmath>

namespace lod {
namespace detail {

/// Symmetric 4x4 quadric (Garland & Heckbert 1997, Eq. 2), upper triangle.
struct Quadric {
    double a00 = 0, a01 = 0, a02 = 0, a03 = 0, a11 = 0, a12 = 0, a13 = 0, a22 = 0, a23 = 0, a33 = 0;

    /// weight * (n.p + d)^2: for a unit n, the squared distance to the plane n.p + d = 0; for any
    /// n, the square of the linear field n.p + d (attribute_quadric.h uses it so).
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
    /// *this += k * o.
    Quadric& add(const Quadric& o, double k) {
        a00 += k * o.a00;
        a01 += k * o.a01;
        a02 += k * o.a02;
        a03 += k * o.a03;
        a11 += k * o.a11;
        a12 += k * o.a12;
        a13 += k * o.a13;
        a22 += k * o.a22;
        a23 += k * o.a23;
        a33 += k * o.a33;
        return *this;
    }
    /// p^T Q p, clamped at 0 against rounding.
    double error(Vec3 p) const {
        double e = a00 * p.x * p.x + 2 * a01 * p.x * p.y + 2 * a02 * p.x * p.z + 2 * a03 * p.x + a11 * p.y * p.y +
                   2 * a12 * p.y * p.z + 2 * a13 * p.y + a22 * p.z * p.z + 2 * a23 * p.z + a33;
        return std::max(e, 0.0);
    }
    /// Minimiser on the segment a + t (b - a), t in [0, 1] (a 1-D quadratic in t).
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
    /// Minimiser of the quadric (3x3 solve, Garland & Heckbert §4); false when ill-conditioned.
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

} // namespace detail
} // namespace lod
