// Automatic LOD by projected error (docs/viewer.md): coarser when farther, no flicker.
#include "lodlab/io.h"
#include "lodlab/level_error.h"
#include "lodlab/lod_select.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace lod;

namespace {
ProgressiveSequence cow_sequence() {
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    SimplifyOptions o;
    o.method = MethodDescriptor::single(Measure::PVLOD);
    return build_sequence(cow, o);
}
} // namespace

TEST(LodSelect, FartherIsCoarserAndWithinTau) {
    ProgressiveSequence s = cow_sequence();
    size_t previous = 0;
    for (double pixels : {2000.0, 800.0, 300.0, 100.0, 30.0, 10.0, 3.0}) {
        size_t k = coarsest_level_within(s, pixels, 1.0);
        EXPECT_GE(k, previous) << pixels;
        EXPECT_LE(s.level_deviation(k) * pixels, 1.0 + 1e-6);
        if (k < s.collapse_count()) { // the coarsest such
            EXPECT_GT(s.level_deviation(k + 1) * pixels, 1.0);
        }
        previous = k;
    }
    EXPECT_GT(previous, s.collapse_count() / 2);
}

TEST(LodSelect, HysteresisNeverOscillates) {
    ProgressiveSequence s = cow_sequence();
    // a still camera: after the first choice the level is a fixed point
    for (double pixels : {500.0, 120.0, 40.0}) {
        size_t k = select_level(s, pixels, 1.0, 0);
        for (int frame = 0; frame < 20; ++frame)
            ASSERT_EQ(select_level(s, pixels, 1.0, k), k);
    }
    // a camera jittering around one distance does not flip back and forth every frame
    size_t k = select_level(s, 100.0, 1.0, 0);
    int switches = 0;
    for (int frame = 0; frame < 200; ++frame) {
        double pixels = 100.0 * (1.0 + 0.05 * ((frame % 2) ? 1 : -1));
        size_t next = select_level(s, pixels, 1.0, k);
        switches += next != k;
        k = next;
        ASSERT_LE(s.level_deviation(k) * pixels, 1.0 + 1e-6); // never above tau
    }
    EXPECT_LE(switches, 2);
}

TEST(LodSelect, TriangleBudgetIsMetWithTheSmallestTau) {
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    SimplifyOptions o;
    ProgressiveSequence seq = build_sequence(cow, o);
    std::vector<double> pixels;
    for (int i = 0; i < 50; ++i)
        pixels.push_back(40.0 + 20.0 * i); // near and far instances
    auto total = [&](const std::vector<size_t>& levels) {
        size_t t = 0;
        for (size_t l : levels)
            t += seq.level_triangle_count(l);
        return t;
    };
    std::vector<size_t> levels;
    for (size_t budget : {size_t(20000), size_t(60000), size_t(150000)}) {
        double tau = levels_for_budget(seq, pixels, budget, &levels);
        ASSERT_EQ(levels.size(), pixels.size());
        EXPECT_LE(total(levels), budget) << budget;
        EXPECT_TRUE(std::isfinite(tau));
        // each level is the coarsest within tau, and a slightly smaller tau would not fit
        for (size_t i = 0; i < pixels.size(); ++i)
            EXPECT_EQ(levels[i], coarsest_level_within(seq, pixels[i], tau));
        std::vector<size_t> finer(pixels.size());
        for (size_t i = 0; i < pixels.size(); ++i)
            finer[i] = coarsest_level_within(seq, pixels[i], 0.98 * tau);
        EXPECT_GT(total(finer), budget) << budget;
    }
    // everything at full detail fits a large budget; nothing fits a budget of one triangle
    EXPECT_EQ(levels_for_budget(seq, pixels, 50 * 5804, &levels), 0.0);
    EXPECT_EQ(total(levels), 50u * 5804u);
    EXPECT_TRUE(std::isinf(levels_for_budget(seq, pixels, 1, &levels)));
    EXPECT_EQ(levels[0], seq.collapse_count());
}

// The shading model of appearance-aware selection (lod_select.h, shading_difference): lodview's
// light, written out as shaders/mesh.frag computes it, never changes a displayed channel by more
// than the bound when the normal turns by theta, whatever the base colour, light side or view;
// and the bound is met closely somewhere (it is not slack).
TEST(LodSelect, ShadingDifferenceBoundsTheViewersLight) {
    auto shade = [](const double n[3], const double v[3], double base) {
        const double key[3] = {0.4 / std::sqrt(1.16), 0.8 / std::sqrt(1.16), 0.6 / std::sqrt(1.16)};
        double d = std::max(0.0, n[0] * key[0] + n[1] * key[1] + n[2] * key[2]);
        double r = std::max(0.0, n[0] * v[0] + n[1] * v[1] + n[2] * v[2]);
        return std::pow(base * (0.18 + 0.62 * d + 0.25 * r), 1.0 / 2.2);
    };
    std::mt19937 rng(5);
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    auto unit = [&](double out[3]) {
        double len = 0;
        for (int k = 0; k < 3; ++k) {
            out[k] = g(rng);
            len += out[k] * out[k];
        }
        for (int k = 0; k < 3; ++k)
            out[k] /= std::sqrt(len);
    };
    for (double degrees : {0.5, 2.0, 5.0, 15.0, 40.0, 90.0}) {
        const double bound = shading_difference(degrees), theta = degrees * 3.14159265358979323846 / 180.0;
        double largest = 0;
        for (int i = 0; i < 20000; ++i) {
            double n[3], v[3], axis[3], m[3];
            unit(n);
            unit(v);
            unit(axis);
            // n turned by theta about the axis's component perpendicular to n
            double dot = axis[0] * n[0] + axis[1] * n[1] + axis[2] * n[2], len = 0;
            for (int k = 0; k < 3; ++k) {
                axis[k] -= dot * n[k];
                len += axis[k] * axis[k];
            }
            for (int k = 0; k < 3; ++k)
                m[k] = std::cos(theta) * n[k] + std::sin(theta) * axis[k] / std::sqrt(len);
            double base = u(rng);
            double diff = std::fabs(shade(n, v, base) - shade(m, v, base));
            ASSERT_LE(diff, bound + 1e-12) << degrees;
            largest = std::max(largest, diff);
        }
        EXPECT_GT(largest, 0.4 * bound) << degrees;
    }
    EXPECT_EQ(shading_difference(0.0), 0.0);
    EXPECT_GT(shading_difference(3.0), kVisibleShadingStep); // 3 degrees can show
    EXPECT_LT(shading_difference(1.0), kVisibleShadingStep);
}

// Appearance-aware selection: never coarser than the geometric choice, finer where the normals
// have turned visibly, within tau by its own error, non-decreasing in the level, farther never
// finer, and the same as the geometric choice for a sequence without normal readings.
TEST(LodSelect, AppearanceIsFinerWhereTheShadingWouldShow) {
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    ProgressiveSequence s = cow_sequence();
    ASSERT_TRUE(measure_levels(LevelErrorMeter(cow), cow, &s));
    ASSERT_FALSE(s.measured_normal_mean.empty());
    for (size_t k = 1; k <= s.collapse_count(); k += 7)
        ASSERT_LE(appearance_error_pixels(s, k - 1, 300.0), appearance_error_pixels(s, k, 300.0)) << k;
    size_t previous = 0, finer = 0;
    for (double pixels : {2000.0, 300.0, 100.0, 30.0, 10.0}) {
        size_t geometric = coarsest_level_within(s, pixels, 1.0, LodError::Measured);
        size_t k = coarsest_level_within(s, pixels, 1.0, LodError::Appearance);
        EXPECT_LE(k, geometric) << pixels;
        EXPECT_LE(appearance_error_pixels(s, k, pixels), 1.0) << pixels;
        if (k < s.collapse_count()) {
            EXPECT_GT(appearance_error_pixels(s, k + 1, pixels), 1.0) << pixels;
        }
        EXPECT_GE(k, previous) << pixels;
        finer += k < geometric;
        previous = k;
        // the hysteresis keeps it still
        EXPECT_EQ(select_level(s, pixels, 1.0, k, LodError::Appearance), k);
    }
    EXPECT_GE(finer, 3u); // the cow's facets turn their normals well before their distance shows
    ProgressiveSequence plain = s;
    plain.measured_normal_mean.clear();
    plain.measured_normal_max.clear();
    for (double pixels : {300.0, 30.0})
        EXPECT_EQ(coarsest_level_within(plain, pixels, 1.0, LodError::Appearance),
                  coarsest_level_within(plain, pixels, 1.0, LodError::Measured));
}
