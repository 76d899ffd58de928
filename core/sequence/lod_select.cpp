#include "lodlab/lod_select.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lod {

const char* lod_error_name(LodError source) {
    switch (source) {
    case LodError::Measured:
        return "measured";
    case LodError::MeasuredMean:
        return "mean";
    case LodError::Estimate:
        return "estimate";
    }
    return "measured";
}

bool parse_lod_error(const std::string& text, LodError* out) {
    for (LodError e : {LodError::Measured, LodError::MeasuredMean, LodError::Estimate})
        if (text == lod_error_name(e)) {
            *out = e;
            return true;
        }
    return false;
}

const std::vector<float>& lod_errors(const ProgressiveSequence& seq, LodError source) {
    bool have =
        seq.lod_max.size() == seq.collapse_count() && seq.lod_mean.size() == seq.collapse_count() && seq.measured();
    if (have && source == LodError::Measured) return seq.lod_max;
    if (have && source == LodError::MeasuredMean) return seq.lod_mean;
    return seq.deviation;
}

float lod_error_at(const ProgressiveSequence& seq, size_t k, LodError source) {
    const std::vector<float>& e = lod_errors(seq, source);
    return k == 0 || e.empty() ? 0.0f : e[std::min(k, e.size()) - 1];
}

size_t coarsest_level_within(const ProgressiveSequence& seq, double pixels_per_diagonal, double tau_pixels,
                             LodError source) {
    if (!(pixels_per_diagonal > 0)) return seq.collapse_count();
    double limit = tau_pixels / pixels_per_diagonal; // relative error allowed
    // the errors are non-decreasing: the levels within the limit are a prefix 0..k
    const std::vector<float>& e = lod_errors(seq, source);
    auto it = std::upper_bound(e.begin(), e.end(), float(limit));
    return size_t(it - e.begin());
}

size_t select_level(const ProgressiveSequence& seq, double pixels_per_diagonal, double tau_pixels, size_t current,
                    LodError source, double hysteresis) {
    current = std::min(current, seq.collapse_count());
    double projected = double(lod_error_at(seq, current, source)) * pixels_per_diagonal;
    if (projected > tau_pixels) return coarsest_level_within(seq, pixels_per_diagonal, tau_pixels, source);
    size_t coarser = coarsest_level_within(seq, pixels_per_diagonal, tau_pixels / hysteresis, source);
    return std::max(current, coarser);
}

double levels_for_budget(const ProgressiveSequence& seq, const std::vector<double>& pixels_per_diagonal, size_t budget,
                         std::vector<size_t>* levels, LodError source) {
    size_t n = pixels_per_diagonal.size();
    levels->assign(n, 0);
    auto drawn = [&](double tau, std::vector<size_t>* out) {
        size_t total = 0;
        for (size_t i = 0; i < n; ++i) {
            size_t level = coarsest_level_within(seq, pixels_per_diagonal[i], tau, source);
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
