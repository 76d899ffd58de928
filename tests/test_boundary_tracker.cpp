// the viewer's boundary edges, kept up to date from the slots a replay
// changed, always equal a full extraction, and a small step looks at few slots.
#include "boundary_tracker.h"
#include "lodlab/io.h"
#include "lodlab/sequence.h"
#include "lodlab/simplify.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

using namespace lod;

namespace {

std::set<uint64_t> full_extraction(const std::vector<uint32_t>& idx, size_t live) {
    std::map<uint64_t, int> count;
    for (size_t t = 0; t < live; ++t)
        for (int k = 0; k < 3; ++k) {
            uint32_t a = idx[3 * t + k], b = idx[3 * t + (k + 1) % 3];
            ++count[uint64_t(std::min(a, b)) << 32 | std::max(a, b)];
        }
    std::set<uint64_t> out;
    for (auto& [e, n] : count)
        if (n == 1) out.insert(e);
    return out;
}

} // namespace

TEST(BoundaryTracker, EqualsAFullExtractionAlongAnyReplayPath) {
    for (const char* name : {"bunny_holes.ply", "cow.off"}) {
        Mesh mesh = read_mesh(lodtest::asset(name));
        for (Measure m : {Measure::PVLOD, Measure::QEM}) {
            SimplifyOptions o;
            o.method = MethodDescriptor::single(m);
            ProgressiveSequence seq = build_sequence(mesh, o);
            Replayer r(mesh, seq);
            lodapp::BoundaryTracker tracker;
            tracker.update(r.indices(), r.triangle_count(), 0, 0); // the first update takes every slot
            EXPECT_EQ(std::set<uint64_t>(tracker.edges().begin(), tracker.edges().end()),
                      full_extraction(r.indices(), r.triangle_count()));
            std::mt19937 rng(5);
            std::uniform_int_distribution<size_t> level(0, seq.collapse_count());
            for (int step = 0; step < 40; ++step) {
                // as GpuMesh does: the dirty ranges of one to three level changes (the boundary
                // is drawn only now and then), nothing about the live counts
                size_t lo = SIZE_MAX, hi = 0;
                for (int change = 0; change <= step % 3; ++change) {
                    r.clear_dirty();
                    r.set_level(step % 10 == 9 ? std::min(r.level() + 1, seq.collapse_count())
                                               : level(rng)); // jumps, single steps
                    if (r.dirty_index_begin() < r.dirty_index_end()) {
                        lo = std::min(lo, r.dirty_index_begin() / 3);
                        hi = std::max(hi, (r.dirty_index_end() + 2) / 3);
                    }
                }
                tracker.update(r.indices(), r.triangle_count(), lo, hi);
                ASSERT_EQ(std::set<uint64_t>(tracker.edges().begin(), tracker.edges().end()),
                          full_extraction(r.indices(), r.triangle_count()))
                    << name << " " << measure_info(m).name << " step " << step << " level " << r.level();
            }
        }
    }
}

TEST(BoundaryTracker, ASmallStepVisitsFewSlots) {
    Mesh mesh = read_mesh(lodtest::asset("stanford_bunny.obj"));
    SimplifyOptions o;
    ProgressiveSequence seq = build_sequence(mesh, o);
    Replayer r(mesh, seq);
    r.set_level(seq.level_for_percent(50));
    lodapp::BoundaryTracker tracker;
    tracker.update(r.indices(), r.triangle_count(), 0, 0);
    r.clear_dirty();
    r.set_level(seq.level_for_percent(51));
    tracker.update(r.indices(), r.triangle_count(), r.dirty_index_begin() / 3, (r.dirty_index_end() + 2) / 3);
    // a 1 % step re-counts a few percent of the live slots, not all of them
    EXPECT_LT(tracker.last_slots_changed(), r.triangle_count() / 10) << tracker.last_slots_changed();
    EXPECT_GT(tracker.last_slots_changed(), 0u);
    EXPECT_EQ(std::set<uint64_t>(tracker.edges().begin(), tracker.edges().end()),
              full_extraction(r.indices(), r.triangle_count()));
}
