#include "lodlab/lod_select.h"

#include "lodlab/level_error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lod {

double shading_difference(double degrees) {
    const double half = 0.5 * std::min(std::fabs(degrees), 180.0) * 3.14159265358979323846 / 180.0;
    const double gamma = 1.0 / 2.2, ambient = 0.18, slope = 2.0 * (0.62 + 0.25);
    return std::pow(ambient + slope * std::sin(half), gamma) - std::pow(ambient, gamma);
}

double appearance_error_pixels(const ProgressiveSequence& seq, size_t k, double pixels_per_diagonal) {
    if (k == 0) return 0.0;
    k = std::min(k, seq.collapse_count());
    double geometry = double(lod_error_at(seq, k, LodError::Measured)) * pixels_per_diagonal;
    double texture = level_texture_deviation(seq, k, false) * pixels_per_diagonal;
    double shading = 0;
    if (!seq.measured_normal_mean.empty()) {
        double facet = pixels_per_diagonal / std::sqrt(double(std::max<uint32_t>(1, seq.level_triangle_count(k))));
        shading =
            shading_difference(level_normal_deviation(seq, k, false)) / kVisibleShadingStep * std::min(1.0, facet);
    }
    return std::max(geometry, std::max(texture, shading));
}

const char* lod_error_name(LodError source) {
    switch (source) {
    case LodError::Measured:
        return "measured";
    case LodError::MeasuredMean:
        return "mean";
    case LodError::Estimate:
        return "estimate";
    case LodError::Appearance:
        return "appearance";
    }
    return "measured";
}

bool parse_lod_error(const std::string& text, LodError* out) {
    for (LodError e : {LodError::Measured, LodError::MeasuredMean, LodError::Estimate, LodError::Appearance})
        if (text == lod_error_name(e)) {
            *out = e;
            return true;
        }
    return false;
}

const std::vector<float>& lod_errors(const ProgressiveSequence& seq, LodError source) {
    bool have =
        seq.lod_max.size() == seq.collapse_count() && seq.lod_mean.size() == seq.collapse_count() && seq.measured();
    if (have && (source == LodError::Measured || source == LodError::Appearance)) return seq.lod_max;
    if (have && source == LodError::MeasuredMean) return seq.lod_mean;
    return seq.deviation;
}

float lod_error_at(const ProgressiveSequence& seq, size_t k, LodError source) {
    const std::vector<float>& e = lod_errors(seq, source);
    return k == 0 || e.empty() ? 0.0f : e[std::min(k, e.size()) - 1];
}

namespace {

// Level k's error on screen, in pixels: appearance_error_pixels where the appearance is asked
// for and measured, else the per-level error projected.
double projected_pixels(const ProgressiveSequence& seq, size_t k, double pixels_per_diagonal, LodError source) {
    if (source == LodError::Appearance && seq.measured()) return appearance_error_pixels(seq, k, pixels_per_diagonal);
    return double(lod_error_at(seq, k, source)) * pixels_per_diagonal;
}

} // namespace

size_t coarsest_level_within(const ProgressiveSequence& seq, double pixels_per_diagonal, double tau_pixels,
                             LodError source) {
    if (!(pixels_per_diagonal > 0)) return seq.collapse_count();
    if (source == LodError::Appearance && seq.measured()) {
        // the error is non-decreasing in the level: the last level within tau, by bisection
        size_t lo = 0, hi = seq.collapse_count(); // lo is within (level 0: no error)
        while (lo < hi) {
            size_t mid = lo + (hi - lo + 1) / 2;
            if (projected_pixels(seq, mid, pixels_per_diagonal, source) <= tau_pixels)
                lo = mid;
            else
                hi = mid - 1;
        }
        return lo;
    }
    double limit = tau_pixels / pixels_per_diagonal; // relative error allowed
    // the errors are non-decreasing: the levels within the limit are a prefix 0..k
    const std::vector<float>& e = lod_errors(seq, source);
    auto it = std::upper_bound(e.begin(), e.end(), float(limit));
    return size_t(it - e.begin());
}

size_t select_level(const ProgressiveSequence& seq, double pixels_per_diagonal, double tau_pixels, size_t current,
                    LodError source, double hysteresis) {
    current = std::min(current, seq.collapse_count());
    double projected = projected_pixels(seq, current, pixels_per_diagonal, source);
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
