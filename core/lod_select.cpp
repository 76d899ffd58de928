#include "lod_select.h"

#include <cmath>
#include <limits>

#include <algorithm>

namespace lod {

size_t coarsest_level_within(const ProgressiveSequence& seq, double pixels_per_diagonal, double tau_pixels) {
    if (!(pixels_per_diagonal > 0)) return seq.collapse_count();
    double limit = tau_pixels / pixels_per_diagonal; // relative error allowed
    // error[] is non-decreasing: the levels within the limit are a prefix 0..k
    auto it = std::upper_bound(seq.deviation.begin(), seq.deviation.end(), float(limit));
    return size_t(it - seq.deviation.begin());
}

size_t select_level(const ProgressiveSequence& seq, double pixels_per_diagonal, double tau_pixels, size_t current,
                    double hysteresis) {
    current = std::min(current, seq.collapse_count());
    double projected = double(seq.level_deviation(current)) * pixels_per_diagonal;
    if (projected > tau_pixels) return coarsest_level_within(seq, pixels_per_diagonal, tau_pixels);
    size_t coarser = coarsest_level_within(seq, pixels_per_diagonal, tau_pixels / hysteresis);
    return std::max(current, coarser);
}

double levels_for_budget(const ProgressiveSequence& seq, const std::vector<double>& pixels_per_diagonal, size_t budget,
                         std::vector<size_t>* levels) {
    size_t n = pixels_per_diagonal.size();
    levels->assign(n, 0);
    auto drawn = [&](double tau, std::vector<size_t>* out) {
        size_t total = 0;
        for (size_t i = 0; i < n; ++i) {
            size_t level = coarsest_level_within(seq, pixels_per_diagonal[i], tau);
            if (out) (*out)[i] = level;
            total += seq.level_triangle_count(level);
        }
        return total;
    };
    if (drawn(0.0, nullptr) <= budget) return drawn(0.0, levels), 0.0; // full detail fits
    double lo = 1e-4, hi = 1e5;                                        // pixels
    if (drawn(hi, nullptr) > budget) {
        for (size_t i = 0; i < n; ++i)
            (*levels)[i] = seq.collapse_count();
        return std::numeric_limits<double>::infinity();
    }
    for (int it = 0; it < 48; ++it) { // geometric bisection: hi always fits, lo never does
        double mid = std::sqrt(lo * hi);
        (drawn(mid, nullptr) <= budget ? hi : lo) = mid;
    }
    drawn(hi, levels);
    return hi;
}

} // namespace lod
