// lodlab bench helpers: medians and a paired bootstrap of a ratio of medians.
#include "bench/bench_stats.h"

#include "util/random.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace lodapp {

double median_of(std::vector<double> values) {
    if (values.empty()) return 0.0;
    size_t half = values.size() / 2;
    std::nth_element(values.begin(), values.begin() + half, values.end());
    double upper = values[half];
    if (values.size() % 2) return upper;
    return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + half));
}

RatioInterval median_ratio_interval(const std::vector<double>& a, const std::vector<double>& b, double level,
                                    int resamples, uint64_t seed) {
    if (a.empty() || a.size() != b.size() || resamples < 1 || !(level > 0 && level < 1))
        throw std::invalid_argument("median_ratio_interval: needs two paired, non-empty samples");
    size_t n = a.size();
    RatioInterval out;
    out.ratio = median_of(b) / median_of(a);
    lod::detail::Random random{seed};
    std::vector<double> ratios(static_cast<size_t>(resamples)), ra(n), rb(n);
    for (double& r : ratios) {
        for (size_t i = 0; i < n; ++i) {
            size_t k = std::min(n - 1, size_t(random.next() * double(n)));
            ra[i] = a[k];
            rb[i] = b[k];
        }
        r = median_of(rb) / median_of(ra);
    }
    std::sort(ratios.begin(), ratios.end());
    // the empirical quantile q: the value at rank ceil(q * R), 1-based
    auto quantile = [&](double q) {
        size_t rank = size_t(std::ceil(q * double(resamples)));
        return ratios[std::min(ratios.size() - 1, rank == 0 ? 0 : rank - 1)];
    };
    out.low = quantile(0.5 * (1 - level));
    out.high = quantile(0.5 * (1 + level));
    return out;
}

namespace {

// Iterations per second of a loop of dependent multiply-adds (no memory traffic) for `seconds`.
double spin_rate(double seconds) {
    using clock = std::chrono::steady_clock;
    auto start = clock::now();
    uint64_t x = 1, n = 0;
    for (;;) {
        for (int i = 0; i < 20000; ++i)
            x = x * 6364136223846793005ull + 1442695040888963407ull;
        n += 20000;
        double t = std::chrono::duration<double>(clock::now() - start).count();
        if (t >= seconds) {
            volatile uint64_t sink = x; // keeps the loop
            (void)sink;
            return double(n) / t;
        }
    }
}

} // namespace

double CoreCheck::min_share() const {
    double m = 1.0;
    for (double s : shares)
        m = std::min(m, s);
    return m;
}

CoreCheck check_free_cores(unsigned threads, double seconds) {
    CoreCheck c;
    c.threads = std::max(1u, threads);
    c.single_rate = spin_rate(seconds);
    std::vector<double> rate(c.threads, 0.0);
    std::vector<std::thread> pool;
    for (unsigned i = 0; i < c.threads; ++i)
        pool.emplace_back([&rate, i, seconds] { rate[i] = spin_rate(seconds); });
    for (std::thread& t : pool)
        t.join();
    for (double r : rate)
        c.shares.push_back(c.single_rate > 0 ? r / c.single_rate : 0.0);
    return c;
}

} // namespace lodapp
