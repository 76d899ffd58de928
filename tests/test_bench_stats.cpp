// The bench's statistics (app/bench/bench_stats.h): the median and the paired bootstrap interval of a
// ratio of medians that the folded-area table reads its verdicts from.
#include "bench/bench_stats.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <thread>
#include <vector>

using lodapp::median_of;
using lodapp::median_ratio_interval;
using lodapp::RatioInterval;

namespace {

// Box–Muller on a 64-bit LCG: the same draws on every platform (std::normal_distribution is not).
struct Normal {
    uint64_t state;
    double uniform() {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return (double(state >> 11) + 0.5) * (1.0 / 9007199254740992.0); // (0, 1)
    }
    double next() { return std::sqrt(-2.0 * std::log(uniform())) * std::cos(2.0 * M_PI * uniform()); }
};

} // namespace

TEST(BenchStats, MedianOfOddAndEvenCounts) {
    EXPECT_EQ(median_of({3, 1, 2}), 2);
    EXPECT_EQ(median_of({4, 1, 3, 2}), 2.5);
    EXPECT_EQ(median_of({5}), 5);
    EXPECT_EQ(median_of({}), 0);
}

TEST(BenchStats, AConstantScaleGivesThatRatioAndNoWidth) {
    std::vector<double> a = {1.0, 2.0, 0.5, 3.0, 1.5, 0.7, 2.2};
    std::vector<double> b;
    for (double x : a)
        b.push_back(1.1 * x);
    // paired: every round draws the same inputs for both, so every round's ratio is 1.1
    RatioInterval r = median_ratio_interval(a, b);
    EXPECT_NEAR(r.ratio, 1.1, 1e-12);
    EXPECT_NEAR(r.low, 1.1, 1e-12);
    EXPECT_NEAR(r.high, 1.1, 1e-12);
}

TEST(BenchStats, TheIntervalHoldsTheRatioAndStaysInItsBounds) {
    std::vector<double> a = {1.00, 1.02, 0.98, 1.01, 0.99, 1.03, 0.97, 1.00, 1.01};
    std::vector<double> b = {1.10, 0.95, 1.30, 1.05, 1.20, 0.99, 1.15, 1.40, 1.02};
    RatioInterval r = median_ratio_interval(a, b, 0.9, 2000, 7);
    EXPECT_DOUBLE_EQ(r.ratio, median_of(b) / median_of(a));
    EXPECT_LE(r.low, r.ratio);
    EXPECT_GE(r.high, r.ratio);
    EXPECT_LT(r.low, r.high);
    // a resample's medians lie within the samples' ranges
    EXPECT_GE(r.low, 0.95 / 1.03);
    EXPECT_LE(r.high, 1.40 / 0.97);
    // a given seed gives the same interval; a wider level a wider one
    RatioInterval again = median_ratio_interval(a, b, 0.9, 2000, 7);
    EXPECT_EQ(again.low, r.low);
    EXPECT_EQ(again.high, r.high);
    RatioInterval wide = median_ratio_interval(a, b, 0.99, 2000, 7);
    EXPECT_LE(wide.low, r.low);
    EXPECT_GE(wide.high, r.high);
}

// The interval's point: over many experiments with a known answer, a 90 % interval holds the
// true ratio of the medians about 90 % of the time. a: the default (log-normal, 5 % spread); b: a
// setting 5 % dearer with twice the spread, like the fold budget's outputs.
TEST(BenchStats, ANinetyPercentIntervalCoversTheTrueRatioAboutNinetyPercentOfTheTime) {
    Normal normal{12345};
    const int experiments = 400, n = 25;
    int covered = 0, below = 0;
    for (int e = 0; e < experiments; ++e) {
        std::vector<double> a(n), b(n);
        for (int i = 0; i < n; ++i) {
            a[i] = std::exp(0.05 * normal.next());
            b[i] = 1.05 * std::exp(0.10 * normal.next());
        }
        RatioInterval r = median_ratio_interval(a, b, 0.9, 1000, uint64_t(e) + 1);
        covered += r.low <= 1.05 && 1.05 <= r.high;
        below += r.high < 1.05;
    }
    double coverage = double(covered) / experiments;
    EXPECT_GT(coverage, 0.82) << covered << " of " << experiments;
    EXPECT_LT(coverage, 0.97) << covered << " of " << experiments;
    // and the misses fall on both sides
    EXPECT_GT(below, 0);
    EXPECT_LT(below, experiments - covered);
}

TEST(BenchStats, RefusesUnpairedOrEmptySamples) {
    EXPECT_THROW(median_ratio_interval({}, {}), std::invalid_argument);
    EXPECT_THROW(median_ratio_interval({1, 2}, {1}), std::invalid_argument);
    EXPECT_THROW(median_ratio_interval({1, 2}, {1, 2}, 1.0), std::invalid_argument);
}

// The free-core check (bench_stats.h): one thread alone runs at its own rate; with more threads
// than the machine has cores, the threads share them and at least one runs well below it.
TEST(BenchStats, CoreCheckSeesOversubscription) {
    lodapp::CoreCheck one = lodapp::check_free_cores(1, 0.05);
    EXPECT_GT(one.single_rate, 0.0);
    ASSERT_EQ(one.shares.size(), 1u);
    EXPECT_GT(one.shares[0], 0.3); // the same loop again, alone (a loaded CI machine may slow it)
    unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    lodapp::CoreCheck crowded = lodapp::check_free_cores(4 * cores, 0.05);
    ASSERT_EQ(crowded.shares.size(), size_t(4 * cores));
    EXPECT_LT(crowded.min_share(), 0.6); // four threads a core: about a quarter each
    EXPECT_FALSE(crowded.free());
}
