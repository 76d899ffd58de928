#include "lod_select.h"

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

} // namespace lod
