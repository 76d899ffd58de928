// lodlab bench helpers: the statistics of the bench's comparisons over jittered copies.
#pragma once

#include <cstdint>
#include <vector>

namespace lodapp {

/// The median; for an even count, the mean of the two middle values. 0 for no values.
double median_of(std::vector<double> values);

/// median(b) / median(a), and a percentile-bootstrap interval for it.
struct RatioInterval {
    double ratio = 1;
    double low = 1;  ///< the (1 - level) / 2 quantile of the bootstrap ratios
    double high = 1; ///< the (1 + level) / 2 quantile
};

/// a[i] and b[i] are paired (two settings run on the same input i): each of `resamples` bootstrap
/// rounds draws the inputs with replacement, the same draw for both, and takes the ratio of the
/// medians (Efron & Tibshirani, "An Introduction to the Bootstrap", 1993, ch. 13: percentile
/// interval). Deterministic for a given seed. Needs a.size() == b.size() > 0 and positive a.
RatioInterval median_ratio_interval(const std::vector<double>& a, const std::vector<double>& b, double level = 0.9,
                                    int resamples = 4000, uint64_t seed = 1);

} // namespace lodapp
