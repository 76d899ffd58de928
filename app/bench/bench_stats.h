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

/// Whether `threads` cores are free for a parallel figure: a spin loop of pure arithmetic runs
/// for `seconds` on one thread alone, then on `threads` threads at once; each thread's rate is
/// compared with the one alone. On a shared machine a busy core shows as a share well below 1,
/// and a parallel speed-up measured then is noise in the serial reference, not the code's.
struct CoreCheck {
    unsigned threads = 1;
    double single_rate = 0;     ///< spin iterations per second, one thread alone
    std::vector<double> shares; ///< per thread, its rate over single_rate, all running at once
    double min_share() const;   ///< the smallest share (1 with one thread)
    bool free(double at_least = 0.85) const { return min_share() >= at_least; }
};
CoreCheck check_free_cores(unsigned threads, double seconds = 0.15);

} // namespace lodapp
