// lodlab core, internal: a mesh's triangles found by texture coordinate (the seam check in
// eval/deviation.cpp, the texture deviation in sequence/level_error.cpp).
#pragma once

#include "lodlab/mesh.h"
#include "util/planar.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

namespace lod {
namespace detail {

/// A mesh's triangles laid out in texture space, on a uniform grid: which triangles hold a
/// texture coordinate, and where. `m` (with texture coordinates) must outlive it.
class UvLocator {
public:
    explicit UvLocator(const Mesh& m) : m_(m) {
        const size_t nt = m.triangle_count();
        lo_[0] = lo_[1] = INFINITY;
        hi_[0] = hi_[1] = -INFINITY;
        for (size_t i = 0; i < m.wedges.count(); ++i)
            for (int k = 0; k < 2; ++k) {
                lo_[k] = std::min(lo_[k], double(m.wedges.uv[2 * i + size_t(k)]));
                hi_[k] = std::max(hi_[k], double(m.wedges.uv[2 * i + size_t(k)]));
            }
        if (!(hi_[0] >= lo_[0]) || !(hi_[1] >= lo_[1])) return;
        n_ = std::max<size_t>(1, std::min<size_t>(1024, size_t(std::sqrt(double(nt)))));
        cells_.assign(n_ * n_ + 1, 0);
        std::vector<std::pair<size_t, uint32_t>> entries;
        for (size_t t = 0; t < nt; ++t) {
            double a[2] = {INFINITY, INFINITY}, b[2] = {-INFINITY, -INFINITY};
            for (int c = 0; c < 3; ++c) {
                const float* uv = &m.wedges.uv[2 * size_t(m.wedges.corner[3 * t + size_t(c)])];
                for (int k = 0; k < 2; ++k) {
                    a[k] = std::min(a[k], double(uv[k]));
                    b[k] = std::max(b[k], double(uv[k]));
                }
            }
            size_t x0 = cell(a[0], 0), x1 = cell(b[0], 0), y0 = cell(a[1], 1), y1 = cell(b[1], 1);
            for (size_t y = y0; y <= y1; ++y)
                for (size_t x = x0; x <= x1; ++x)
                    entries.emplace_back(y * n_ + x, uint32_t(t));
        }
        std::sort(entries.begin(), entries.end());
        for (const auto& e : entries) {
            ++cells_[e.first + 1];
            triangles_.push_back(e.second);
        }
        for (size_t i = 0; i < n_ * n_; ++i)
            cells_[i + 1] += cells_[i];
    }

    /// Calls visit(t, b) for each triangle t whose texture-space triangle holds `uv` within
    /// `tolerance` (in barycentric terms), b its barycentric weights there.
    template <class Visit> void triangles_at(const double uv[2], double tolerance, const Visit& visit) const {
        if (n_ == 0) return;
        size_t c = cell(uv[1], 1) * n_ + cell(uv[0], 0);
        for (uint32_t i = cells_[c]; i < cells_[c + 1]; ++i) {
            uint32_t t = triangles_[i];
            const float* q[3];
            for (int k = 0; k < 3; ++k)
                q[k] = &m_.wedges.uv[2 * size_t(m_.wedges.corner[3 * size_t(t) + size_t(k)])];
            double b1, b2;
            if (!barycentric_2d(q, uv, &b1, &b2)) continue; // no area in texture space
            if (b1 < -tolerance || b2 < -tolerance || 1 - b1 - b2 < -tolerance) continue;
            visit(t, std::array<double, 3>{1 - b1 - b2, b1, b2});
        }
    }

private:
    size_t cell(double x, int k) const {
        double f = hi_[k] > lo_[k] ? (x - lo_[k]) / (hi_[k] - lo_[k]) : 0.0;
        if (!(f > 0)) return 0; // below the range, or NaN
        return std::min(n_ - 1, size_t(f * double(n_)));
    }
    const Mesh& m_;
    double lo_[2], hi_[2];
    size_t n_ = 0;
    std::vector<uint32_t> cells_, triangles_;
};

} // namespace detail
} // namespace lod
