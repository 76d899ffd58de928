// lodview's background builds: results equal a direct build, whatever runs
// beside them, and a cancel stops every build early and leaves nothing half made.
#include "build_queue.h"
#include "lodlab/io.h"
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
