// The collapse engine: legality (docs/engine.md, legality), every measure on every asset with the invariant
// checker after every collapse, and the paper's cow reference run (Fig. 17).
#include "lodlab/io.h"
#include "lodlab/metro.h"
#include "lodlab/sequence.h"
#include "lodlab/simplify.h"
#include "test_util.h"

#include <gtest/gtest.h>

using namespace lod;

namespace {

SimplifyOptions options_for(const MethodDescriptor& m, bool check = true) {
    SimplifyOptions o;
    o.method = m;
    o.check_invariants = check;
    return o;
}

std::vector<MethodDescriptor> all_methods() {
    std::vector<MethodDescriptor> v;
    for (int k = 0; k < kMeasureCount; ++k)
        v.push_back(MethodDescriptor::single(Measure(k)));
    v.push_back(MethodDescriptor::fastest_pvlod());
    MethodDescriptor blend;
    std::string error;
    MethodDescriptor::parse_blend("pvlod=95,vollod=60,tclod=20,dclod=45", &blend, &error);
    v.push_back(blend);
    blend.ratio_mode = RatioMode::Auto;
    v.push_back(blend);
    MethodDescriptor all;
    MethodDescriptor::parse_blend("dclod=1,tclod=1,vollod=1,pvlod=1,fmlod=1,melod=1,fmslod=1,qem=1", &all, &error);
    all.ratio_mode = RatioMode::Auto;
    v.push_back(all);
    return v;
}

} // namespace

TEST(Simplify, TetrahedronCannotBeSimplified) {
    for (const MethodDescriptor& m : all_methods()) {
        CollapseTrace t = simplify(lodtest::tetrahedron(), options_for(m));
        EXPECT_EQ(t.collapse_count(), 0u) << m.name();
    }
}

TEST(Simplify, SingleTriangleAndBowTieStay) {
    Mesh tri = lodtest::make_mesh({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2});
    EXPECT_EQ(simplify(tri, options_for(MethodDescriptor::single(Measure::DCLOD))).collapse_count(), 0u);
    Mesh bow = lodtest::make_mesh({0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0}, {0, 1, 2, 0, 3, 4});
    EXPECT_EQ(simplify(bow, options_for(MethodDescriptor::single(Measure::DCLOD))).collapse_count(), 0u);
}

TEST(Simplify, BipyramidStopsAtTheSmallestClosedMesh) {
    // A closed genus-0 mesh can be reduced until it is a tetrahedron (4 vertices) at best.
    for (const MethodDescriptor& m : all_methods()) {
        CollapseTrace t = simplify(lodtest::bipyramid(8, 1.0f), options_for(m));
        EXPECT_GE(t.collapse_count(), 1u) << m.name();
        EXPECT_LE(t.collapse_count(), 6u) << m.name();
    }
}

TEST(Simplify, BoundaryFanKeepsItsOutline) {
    Mesh fan = lodtest::open_fan(6, 0.3f);
    CollapseTrace t = simplify(fan, options_for(MethodDescriptor::single(Measure::DCLOD)));
    // an open disc can be reduced to one triangle, never to nothing
    EXPECT_EQ(t.collapse_count(), fan.vertex_count() - 3);
    ProgressiveSequence s = build_sequence(fan, t, MethodDescriptor::single(Measure::DCLOD));
    EXPECT_EQ(s.level_triangle_count(s.collapse_count()), 1u);
}

TEST(Simplify, PinchedVertexIsNeverRemoved) {
    // Two open fans glued at vertex 0 only: 0 is locked, everything else may go.
    Mesh a = lodtest::open_fan(4, 0.2f);
    Mesh m = a;
    uint32_t offset = uint32_t(a.vertex_count());
    for (size_t i = 3; i < a.positions.size(); ++i)
        m.positions.push_back(i % 3 == 2 ? a.positions[i] : -a.positions[i] + 3.0f);
    for (size_t i = 1; i < a.vertex_count(); ++i)
        (void)i;
    // second fan: same centre vertex 0, rim vertices offset..offset+4 (mirrored)
    for (size_t t = 0; t < a.triangle_count(); ++t) {
        uint32_t b = a.indices[3 * t + 1], c = a.indices[3 * t + 2];
        m.indices.insert(m.indices.end(), {0u, offset + b - 1, offset + c - 1});
    }
    Classification c = classify_vertices(m);
    ASSERT_EQ(c.classes[0], VertexClass::Locked);
    CollapseTrace t = simplify(m, options_for(MethodDescriptor::single(Measure::TCLOD)));
    EXPECT_GT(t.collapse_count(), 0u);
    for (uint32_t v : t.removed_vertex)
        EXPECT_NE(v, 0u);
}

TEST(Simplify, EveryMethodOnEveryAssetWithInvariantChecks) {
    // Every collapse is followed by the connectivity checker (manifold fans, no flipped or
    // degenerate triangle, Euler characteristic and boundary loops unchanged).
    for (const char* name : {"cow.off", "bunny_holes.ply", "spider.obj"}) {
        Mesh mesh = read_mesh(lodtest::asset(name));
        for (const MethodDescriptor& m : all_methods()) {
            SimplifyOptions o = options_for(m);
            o.max_collapses = size_t(0.95 * double(mesh.vertex_count()));
            CollapseTrace t;
            ASSERT_NO_THROW(t = simplify(mesh, o)) << name << " " << m.name();
            // the cow is nearly closed and clean: 95 % is reachable; the others have locked
            // vertices and many small pieces (bunny_holes' kept back faces among them), but most
            // of what their reach bound lets go must still go
            double reached = double(t.collapse_count()) / double(mesh.vertex_count());
            double bound = reach_bound(mesh, classify_vertices(mesh)).max_percent / 100.0;
            EXPECT_GT(reached, std::string(name) == "cow.off" ? 0.949 : 0.93 * bound) << name << " " << m.name();
            for (size_t i = 1; i < t.error.size(); ++i)
                ASSERT_GE(t.error[i], t.error[i - 1]);
        }
    }
}

TEST(Simplify, CowReferenceRun) {
    // Paper Fig. 17: "Simplified 90% which is 2612 vertices" ... "Faces left is : 581".
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    for (const MethodDescriptor& m : all_methods()) {
        SimplifyOptions o = options_for(m, false);
        o.max_collapses = 2612;
        CollapseTrace t = simplify(cow, o);
        ASSERT_EQ(t.collapse_count(), 2612u) << m.name();
        ProgressiveSequence s = build_sequence(cow, t, m);
        EXPECT_NEAR(double(s.level_triangle_count(2612)), 581.0, 4.0) << m.name();
        EXPECT_EQ(s.level_vertex_count(2612), 291u);
    }
}

TEST(Simplify, DeterministicAndStopsEarlyOnThePrefix) {
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    SimplifyOptions full = options_for(MethodDescriptor::single(Measure::VolLOD), false);
    CollapseTrace a = simplify(cow, full);
    CollapseTrace b = simplify(cow, full);
    EXPECT_EQ(a.removed_vertex, b.removed_vertex);
    EXPECT_EQ(a.target_vertex, b.target_vertex);
    SimplifyOptions part = full;
    part.max_collapses = 1000;
    CollapseTrace c = simplify(cow, part);
    ASSERT_EQ(c.collapse_count(), 1000u);
    EXPECT_TRUE(std::equal(c.removed_vertex.begin(), c.removed_vertex.end(), a.removed_vertex.begin()));
    // runs on until no legal collapse remains: a closed genus-0 cow keeps only a handful
    EXPECT_GT(a.collapse_count(), cow.vertex_count() - 20);
}

TEST(Simplify, ProgressCanCancel) {
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    SimplifyOptions o = options_for(MethodDescriptor::single(Measure::DCLOD), false);
    int calls = 0;
    o.progress = [&](double f) {
        EXPECT_GE(f, 0.0);
        EXPECT_LE(f, 1.0);
        return ++calls < 10;
    };
    CollapseTrace t = simplify(cow, o);
    EXPECT_TRUE(t.cancelled);
    EXPECT_LT(t.collapse_count(), cow.vertex_count() / 2);
}

TEST(Simplify, QemMovesVerticesAndIsBetterPlaced) {
    Mesh g = lodtest::grid(12, 0.3f);
    CollapseTrace t = simplify(g, options_for(MethodDescriptor::single(Measure::QEM)));
    ASSERT_GT(t.collapse_count(), 0u);
    EXPECT_EQ(t.new_position.size(), 3 * t.collapse_count());
    // the grid's outline (a square) survives: boundary vertices stay on the square
    ProgressiveSequence s = build_sequence(g, t, MethodDescriptor::single(Measure::QEM));
    Mesh coarse = extract_level(g, s, s.collapse_count());
    for (size_t i = 0; i < coarse.vertex_count(); ++i) {
        float x = coarse.positions[3 * i], y = coarse.positions[3 * i + 1];
        EXPECT_TRUE(x > -1e-3f && x < 1.001f && y > -1e-3f && y < 1.001f) << x << " " << y;
    }
}

TEST(Simplify, HighValenceHubIsLockedNotAStall) {
    // A 5000-gon, fan-triangulated from vertex 0: the hub is locked, the rim simplifies.
    const int n = 5000;
    std::vector<float> p;
    std::vector<uint32_t> t;
    for (int k = 0; k < n; ++k)
        p.insert(p.end(), {float(std::cos(2 * M_PI * k / n)), float(std::sin(2 * M_PI * k / n)),
                           0.01f * float(std::sin(7.0 * k))});
    for (int k = 1; k + 1 < n; ++k)
        t.insert(t.end(), {0u, uint32_t(k), uint32_t(k + 1)});
    Mesh m = lodtest::make_mesh(p, t);
    Classification c = classify_vertices(m);
    EXPECT_EQ(c.classes[0], VertexClass::Locked);
    SimplifyOptions o = options_for(MethodDescriptor::single(Measure::DCLOD), false);
    o.max_collapses = n / 2;
    CollapseTrace tr = simplify(m, o);
    EXPECT_EQ(tr.collapse_count(), size_t(n / 2));
    for (uint32_t v : tr.removed_vertex)
        ASSERT_NE(v, 0u);
}

TEST(Simplify, NormalConeBoundsTheDeviationFromTheOriginalNormals) {
    // A flat sheet: every original normal is the same, so even a 1 degree cone refuses nothing.
    Mesh sheet = lodtest::grid(12);
    SimplifyOptions o;
    o.method = MethodDescriptor::single(Measure::DCLOD);
    o.check_invariants = true;
    size_t free_run = simplify(sheet, o).collapse_count();
    o.max_normal_deviation_degrees = 1.0;
    EXPECT_EQ(simplify(sheet, o).collapse_count(), free_run);

    // The cow: the tighter the cone, the earlier the sequence stops; each run stays valid.
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    size_t previous = SIZE_MAX;
    for (double limit : {0.0, 120.0, 60.0, 20.0}) {
        o.max_normal_deviation_degrees = limit;
        o.check_invariants = limit == 60.0;
        size_t n = simplify(cow, o).collapse_count();
        EXPECT_LT(n, previous) << limit;
        previous = n;
    }
    // a height field with a 20 degree cone: every output triangle stays within 20 degrees of the
    // normals of the sheet below it, so none faces more than 20 + the field's own spread away
    Mesh bumpy = lodtest::grid(16, 0.05f);
    o.max_normal_deviation_degrees = 20.0;
    o.check_invariants = false;
    ProgressiveSequence seq = build_sequence(bumpy, o);
    Mesh out = extract_level(bumpy, seq, seq.collapse_count());
    double spread = 0; // largest angle of an original normal from +z
    auto normal_angle = [](const Mesh& m, size_t t) {
        const float* a = &m.positions[3 * m.indices[3 * t]];
        const float* b = &m.positions[3 * m.indices[3 * t + 1]];
        const float* c = &m.positions[3 * m.indices[3 * t + 2]];
        double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        return std::acos(n[2] / std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2])) * 180 / M_PI;
    };
    for (size_t t = 0; t < bumpy.triangle_count(); ++t)
        spread = std::max(spread, normal_angle(bumpy, t));
    for (size_t t = 0; t < out.triangle_count(); ++t)
        EXPECT_LE(normal_angle(out, t), 20.0 + spread + 1e-3) << t;
}

TEST(Simplify, RefuseFoldsKeepsTheOutputFacingTheInput) {
    // The cow at 95 %: the nearest-input test leaves less of the surface facing away from the
    // original than the per-collapse normal test alone, and every collapse keeps the invariants.
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    MetroOptions mo;
    mo.samples = 100000;
    double folded[2];
    for (int refuse = 0; refuse < 2; ++refuse) {
        SimplifyOptions o;
        o.method = MethodDescriptor::single(Measure::PVLOD);
        o.refuse_folds = refuse == 1;
        o.check_invariants = refuse == 1;
        ProgressiveSequence seq = build_sequence(cow, o);
        folded[refuse] = metro(cow, extract_level(cow, seq, seq.level_for_percent(95)), mo).folded_area;
    }
    EXPECT_GT(folded[0], 0.02);
    EXPECT_LT(folded[1], 0.5 * folded[0]);
}

TEST(Simplify, FoldBudgetKeepsEveryLevelNearItsBudgetAndChangesNothingBefore) {
    // The cow, where the defaults leave 4.6 % (PVLOD) and 1.9 % (QEM, the full edge collapse)
    // folded at 95 %. With a 0.8 % budget on the engine's estimate, Metro's sampled share stays
    // under 1 % at 90 and 95 % with the reach kept, and the sequence is the default's until the
    // estimate first passes a quarter of the budget (where the penalty starts).
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    MetroOptions mo;
    mo.samples = 100000;
    for (Measure which : {Measure::PVLOD, Measure::QEM}) {
        SimplifyOptions o;
        o.method = MethodDescriptor::single(which);
        CollapseTrace plain = simplify(cow, o);
        o.fold_budget_percent = 0.8; // (Batched.QemAndTheFoldTestsToo runs the checker with it)
        CollapseTrace budget = simplify(cow, o);
        ProgressiveSequence seq = build_sequence(cow, budget, o.method);
        ProgressiveSequence plain_seq = build_sequence(cow, plain, o.method);
        double plain95 = metro(cow, extract_level(cow, plain_seq, plain_seq.level_for_percent(95)), mo).folded_area;
        EXPECT_GT(plain95, 0.015) << measure_info(which).name;
        for (double percent : {90.0, 95.0}) {
            size_t level = seq.level_for_percent(percent);
            ASSERT_GE(100.0 * double(level) / double(cow.vertex_count()), percent - 0.1) << "reach";
            double folded = metro(cow, extract_level(cow, seq, level), mo).folded_area;
            EXPECT_LT(folded, 0.01) << measure_info(which).name << " " << percent;
        }
        // the same collapses until the first refusal, which comes late
        size_t same = 0;
        while (same < plain.collapse_count() && same < budget.collapse_count() &&
               plain.removed_vertex[same] == budget.removed_vertex[same] &&
               plain.target_vertex[same] == budget.target_vertex[same])
            ++same;
        EXPECT_GT(double(same), 0.5 * double(cow.vertex_count())) << measure_info(which).name;
        EXPECT_LT(same, budget.collapse_count()) << measure_info(which).name;
        // deterministic: the estimate's jitter is seeded
        CollapseTrace again = simplify(cow, o);
        EXPECT_EQ(again.removed_vertex, budget.removed_vertex);
        EXPECT_EQ(again.target_vertex, budget.target_vertex);
    }
}

TEST(Simplify, FoldPenaltyOnlyReordersAndRecordsTheMeasuresOwnCost) {
    // The penalty sends a collapse that adds folded area back into the queue at a higher cost;
    // the cost recorded must still be the measure's. With a penalty so large that a penalised
    // key would stand out by orders of magnitude, no recorded cost passes twice the default
    // run's largest; the order changes, the budget still holds, on both schedules.
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    MetroOptions mo;
    mo.samples = 100000;
    for (Schedule schedule : {Schedule::Exact, Schedule::Batched}) {
        SimplifyOptions o;
        o.method = MethodDescriptor::single(Measure::PVLOD);
        o.schedule = schedule;
        CollapseTrace plain = simplify(cow, o);
        o.fold_budget_percent = 0.8;
        o.fold_penalty = 0;
        CollapseTrace hard = simplify(cow, o);
        o.fold_penalty = 1e6;
        CollapseTrace penalised = simplify(cow, o);
        float plain_max = *std::max_element(plain.cost.begin(), plain.cost.end());
        float penalised_max = *std::max_element(penalised.cost.begin(), penalised.cost.end());
        EXPECT_LE(penalised_max, 2 * plain_max) << int(schedule);
        EXPECT_NE(penalised.removed_vertex, hard.removed_vertex) << int(schedule);
        ProgressiveSequence seq = build_sequence(cow, penalised, o.method);
        ASSERT_GE(100.0 * double(seq.collapse_count()) / double(cow.vertex_count()), 90.0) << int(schedule);
        EXPECT_LT(metro(cow, extract_level(cow, seq, seq.level_for_percent(90)), mo).folded_area, 0.01)
            << int(schedule);
    }
}

// ===========================================================================================
// Schedule::Batched
// ===========================================================================================

TEST(Batched, EveryMethodKeepsTheInvariantsAndReachesAsFarAsExact) {
    // every measure on the cow; on the holed bunny (the checker is O(V + F) per collapse) the
    // three kinds: a theta measure, the plane distance, the full edge collapse
    for (const char* name : {"cow.off", "bunny_holes.ply"}) {
        Mesh mesh = read_mesh(lodtest::asset(name));
        bool cow = std::string(name) == "cow.off";
        for (int k = 0; k < kCanonicalMeasureCount; ++k) {
            Measure which = Measure(k);
            if (!cow && which != Measure::DCLOD && which != Measure::PVLOD && which != Measure::QEM) continue;
            MethodDescriptor m = MethodDescriptor::single(which);
            SimplifyOptions o = options_for(m);
            o.schedule = Schedule::Batched;
            CollapseTrace batched;
            ASSERT_NO_THROW(batched = simplify(mesh, o)) << name << " " << m.name();
            CollapseTrace exact = simplify(mesh, options_for(m, false));
            // both run until no legal collapse remains; the order differs, where they end barely
            EXPECT_GE(double(batched.collapse_count()), 0.995 * double(exact.collapse_count()))
                << name << " " << m.name();
            for (size_t i = 1; i < batched.error.size(); ++i)
                ASSERT_GE(batched.error[i], batched.error[i - 1]);
        }
    }
}

TEST(Batched, DeterministicPrefixAndCancellable) {
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    SimplifyOptions o = options_for(MethodDescriptor::single(Measure::PVLOD), false);
    o.schedule = Schedule::Batched;
    CollapseTrace a = simplify(cow, o), b = simplify(cow, o);
    EXPECT_EQ(a.removed_vertex, b.removed_vertex);
    EXPECT_EQ(a.target_vertex, b.target_vertex);
    // its own order, not the exact schedule's
    CollapseTrace exact = simplify(cow, options_for(MethodDescriptor::single(Measure::PVLOD), false));
    EXPECT_NE(a.removed_vertex, exact.removed_vertex);
    SimplifyOptions part = o;
    part.max_collapses = 1234;
    CollapseTrace c = simplify(cow, part);
    ASSERT_EQ(c.collapse_count(), 1234u);
    EXPECT_TRUE(std::equal(c.removed_vertex.begin(), c.removed_vertex.end(), a.removed_vertex.begin()));
    SimplifyOptions faces = o;
    faces.min_triangles = 1000;
    CollapseTrace d = simplify(cow, faces);
    ProgressiveSequence s = build_sequence(cow, d, o.method);
    EXPECT_LE(s.level_triangle_count(d.collapse_count()), 1000u);
    EXPECT_GE(s.level_triangle_count(d.collapse_count()), 998u);
    int calls = 0;
    o.progress = [&](double) { return ++calls < 5; };
    CollapseTrace e = simplify(cow, o);
    EXPECT_TRUE(e.cancelled);
    EXPECT_LT(e.collapse_count(), cow.vertex_count() / 2);
}

TEST(Batched, QemAndTheFoldTestsToo) {
    // the scan as the paper's filter reads it (its stray back faces dropped): the reach below is
    // the surface's
    FilterOptions paper;
    paper.keep_double_sided = false;
    Mesh mesh = read_mesh(lodtest::asset("bunny_holes.ply"), nullptr, paper);
    for (bool qem : {false, true}) {
        SimplifyOptions o = options_for(MethodDescriptor::single(qem ? Measure::QEM : Measure::VolLOD));
        o.schedule = Schedule::Batched;
        o.max_normal_deviation_degrees = 60;
        o.refuse_folds = true;
        o.max_collapses = size_t(0.9 * double(mesh.vertex_count()));
        CollapseTrace t;
        ASSERT_NO_THROW(t = simplify(mesh, o)) << qem;
        EXPECT_GT(double(t.collapse_count()), 0.6 * double(mesh.vertex_count())) << qem;
        if (qem) {
            EXPECT_EQ(t.new_position.size(), 3 * t.collapse_count());
        }
        // the fold budget instead of the strict refusal
        o.max_normal_deviation_degrees = 0;
        o.refuse_folds = false;
        o.fold_budget_percent = 0.6;
        o.check_invariants = true;
        ASSERT_NO_THROW(t = simplify(mesh, o)) << qem;
        EXPECT_GT(double(t.collapse_count()), 0.8 * double(mesh.vertex_count())) << qem;
    }
}
