// lodview's background builds: results equal a direct build, whatever runs
// beside them, and a cancel stops every build early and leaves nothing half made.
#include "build_queue.h"
#include "lodlab/io.h"
#include "lodlab/level_error.h"
#include "lodlab/simplify.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

using namespace lod;
using lodapp::BuildQueue;

namespace {

std::vector<std::unique_ptr<ProgressiveSequence>> wait_for(BuildQueue& q) {
    std::vector<std::unique_ptr<ProgressiveSequence>> all;
    for (int i = 0; i < 6000 && (q.busy() || all.empty()); ++i) {
        for (auto& s : q.take_finished())
            all.push_back(std::move(s));
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    for (auto& s : q.take_finished())
        all.push_back(std::move(s));
    return all;
}

} // namespace

TEST(BuildQueue, ResultsEqualADirectBuild) {
    auto cow = std::make_shared<const Mesh>(read_mesh(lodtest::asset("cow.off")));
    BuildQueue q;
    EXPECT_EQ(q.fold_budget_percent, kDefaultFoldBudgetPercent); // on, as in every command
    q.fold_budget_percent = 0; // the plain reading here (quicker); the budget is checked below
    q.reset(cow);
    std::vector<MethodDescriptor> methods = {MethodDescriptor::single(Measure::PVLOD),
                                             MethodDescriptor::single(Measure::QEM),
                                             MethodDescriptor::single(Measure::DCLOD)};
    q.enqueue(methods);
    q.enqueue({methods[0], MethodDescriptor::single(Measure::TCLOD)}); // pvlod is queued already
    EXPECT_EQ(q.jobs().size(), 4u);
    EXPECT_TRUE(q.pending(methods[1]));
    auto built = wait_for(q);
    ASSERT_EQ(built.size(), 4u);
    EXPECT_FALSE(q.busy());
    for (auto& s : built) {
        SimplifyOptions o;
        o.method = s->method;
        ProgressiveSequence direct = build_sequence(*cow, o);
        EXPECT_EQ(s->vertex_order, direct.vertex_order) << s->method.name();
        EXPECT_EQ(s->corners, direct.corners) << s->method.name();
        EXPECT_EQ(s->collapse_count(), direct.collapse_count());
    }
    EXPECT_TRUE(q.take_finished().empty()); // each result is handed out once
    // the default budget reaches the builds: a queue's PVLOD equals a direct build with it
    BuildQueue with_budget;
    with_budget.reset(cow);
    with_budget.enqueue({methods[0]});
    auto budgeted = wait_for(with_budget);
    ASSERT_EQ(budgeted.size(), 1u);
    SimplifyOptions o;
    o.method = methods[0];
    o.fold_budget_percent = kDefaultFoldBudgetPercent;
    EXPECT_EQ(budgeted[0]->corners, build_sequence(*cow, o).corners);
    o.fold_budget_percent = 0;
    EXPECT_NE(budgeted[0]->corners, build_sequence(*cow, o).corners); // ... and it changes them
}

TEST(BuildQueue, CancelStopsEarlyAndANewMeshStartsClean) {
    auto bunny = std::make_shared<const Mesh>(read_mesh(lodtest::asset("stanford_bunny.obj")));
    BuildQueue q;
    q.reset(bunny);
    std::vector<MethodDescriptor> all;
    for (int k = 0; k < kCanonicalMeasureCount; ++k)
        all.push_back(MethodDescriptor::single(Measure(k)));
    q.enqueue(all);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    auto t0 = std::chrono::steady_clock::now();
    q.cancel();
    double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_FALSE(q.busy());
    EXPECT_TRUE(q.take_finished().empty()); // nothing half made comes out
    for (auto& j : q.jobs())
        EXPECT_EQ(j->state.load(), BuildQueue::State::Cancelled) << j->method.name();
    // eight full builds take seconds; a cancel waits for about 1 % of one of them
    EXPECT_LT(waited, 2.0);
    // a second open: the queue starts over on the new mesh
    auto cow = std::make_shared<const Mesh>(read_mesh(lodtest::asset("cow.off")));
    q.reset(cow);
    EXPECT_TRUE(q.jobs().empty());
    q.enqueue({MethodDescriptor::single(Measure::VolLOD)});
    auto built = wait_for(q);
    ASSERT_EQ(built.size(), 1u);
    EXPECT_EQ(built[0]->vertex_count, cow->vertex_count());
}

TEST(BuildQueue, ASequenceComesBeforeItsMeasuredErrorWhichEqualsADirectMeasure) {
    // the levels go out as soon as the collapses are done; the measured error follows, and is
    // what measuring the direct build gives
    auto cow = std::make_shared<const Mesh>(read_mesh(lodtest::asset("cow.off")));
    BuildQueue q;
    q.reset(cow);
    const MethodDescriptor method = MethodDescriptor::single(Measure::DCLOD);
    q.enqueue({method});
    std::unique_ptr<ProgressiveSequence> shown;
    std::vector<std::unique_ptr<ProgressiveSequence>> readings;
    for (int i = 0; i < 6000 && (!shown || readings.empty()); ++i) {
        for (auto& s : q.take_finished()) {
            EXPECT_FALSE(shown) << "handed out twice";
            EXPECT_FALSE(s->measured()) << "the sequence comes unmeasured";
            EXPECT_TRUE(readings.empty());
            shown = std::move(s);
        }
        for (auto& r : q.take_readings())
            readings.push_back(std::move(r));
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_TRUE(shown);
    ASSERT_EQ(readings.size(), 1u);
    EXPECT_TRUE(q.take_readings().empty()); // handed out once
    EXPECT_FALSE(q.busy());
    BuildQueue::copy_readings(*readings[0], shown.get());
    SimplifyOptions o; // the queue's options: the commands'
    o.method = method;
    o.fold_budget_percent = kDefaultFoldBudgetPercent;
    o.normal_weight = kDefaultNormalWeight;
    o.uv_weight = kDefaultUvWeight;
    ProgressiveSequence direct = build_sequence(*cow, o);
    ASSERT_TRUE(measure_levels(LevelErrorMeter(*cow), *cow, &direct));
    EXPECT_EQ(shown->corners, direct.corners);
    EXPECT_EQ(shown->measured_levels, direct.measured_levels);
    EXPECT_EQ(shown->measured_max, direct.measured_max);
    EXPECT_EQ(shown->measured_normal_mean, direct.measured_normal_mean);
    EXPECT_EQ(shown->lod_max, direct.lod_max);
    EXPECT_GT(shown->level_error(shown->collapse_count()), 0.0f);
}

TEST(BuildQueue, CancellingOneJobLeavesTheOthersToFinish) {
    // a live blend cancels the build its sliders asked for a moment ago, and nothing else
    auto bunny = std::make_shared<const Mesh>(read_mesh(lodtest::asset("stanford_bunny.obj")));
    BuildQueue q;
    q.fold_budget_percent = 0;
    q.reset(bunny);
    const MethodDescriptor stopped = MethodDescriptor::single(Measure::PVLOD);
    const MethodDescriptor kept = MethodDescriptor::single(Measure::DCLOD);
    q.enqueue({stopped});
    q.enqueue({kept});
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    q.cancel_job(stopped); // 20 ms into a build of a quarter of a second or more
    auto built = wait_for(q);
    EXPECT_FALSE(q.pending(stopped));
    ASSERT_EQ(built.size(), 1u);
    EXPECT_EQ(built[0]->method.name(), kept.name());
    EXPECT_EQ(built[0]->collapse_count(), build_sequence(*bunny,
                                                         [&] {
                                                             SimplifyOptions o;
                                                             o.method = kept;
                                                             return o;
                                                         }())
                                              .collapse_count());
    // the cancelled job is forgotten once the queue is idle, and can be asked for again
    for (auto& j : q.jobs())
        EXPECT_NE(j->method.name(), stopped.name());
    q.enqueue({stopped});
    EXPECT_TRUE(q.pending(stopped));
    q.cancel();
}
