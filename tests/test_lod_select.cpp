// Automatic LOD by projected error (SPEC §6): coarser when farther, no flicker.
#include "lod_select.h"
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
