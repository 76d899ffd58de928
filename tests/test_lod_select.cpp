// Automatic LOD by projected error (docs/viewer.md): coarser when farther, no flicker.
#include "lodlab/io.h"
#include "lodlab/lod_select.h"
#include "test_util.h"

#include <gtest/gtest.h>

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
