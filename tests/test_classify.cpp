// Vertex classification (paper §3, step 2; docs/engine.md).
#include "lodlab/io.h"
#include "lodlab/simplify.h"
#include "test_util.h"

#include <gtest/gtest.h>

using namespace lod;

TEST(Classify, ClosedMeshesAreAllCentre) {
    Classification c = classify_vertices(lodtest::tetrahedron());
    EXPECT_EQ(c.centre_count, 4u);
    EXPECT_EQ(c.boundary_count + c.locked_count, 0u);
    Classification b = classify_vertices(lodtest::bipyramid(6, 1));
    EXPECT_EQ(b.centre_count, 8u);
}

TEST(Classify, OpenFanHasBoundary) {
    Classification c = classify_vertices(lodtest::open_fan(4, 0.5f));
    // the centre vertex of an incomplete fan is a Boundary vertex, as are its rim vertices
    EXPECT_EQ(c.classes[0], VertexClass::Boundary);
    EXPECT_EQ(c.boundary_count, 6u);
    EXPECT_EQ(c.boundary_edge_count, 6u);
    Classification g = classify_vertices(lodtest::grid(4));
    EXPECT_EQ(g.centre_count, 9u);
    EXPECT_EQ(g.boundary_count, 16u);
}

TEST(Classify, PinchedVertexIsLocked) {
    // Two triangles that share only vertex 0 (a bow-tie).
    Mesh m = lodtest::make_mesh({0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0}, {0, 1, 2, 0, 3, 4});
    Classification c = classify_vertices(m);
    EXPECT_EQ(c.classes[0], VertexClass::Locked);
    EXPECT_EQ(c.locked_count, 1u);
    EXPECT_EQ(c.boundary_count, 4u);
}

TEST(Classify, NonManifoldEdgeLocksItsEnds) {
    // Three triangles on the edge (0, 1).
    Mesh m = lodtest::make_mesh({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1}, {0, 1, 2, 1, 0, 3, 0, 1, 4});
    Classification c = classify_vertices(m);
    EXPECT_EQ(c.classes[0], VertexClass::Locked);
    EXPECT_EQ(c.classes[1], VertexClass::Locked);
}

TEST(Classify, InconsistentOrientationIsLocked) {
    // Two triangles on edge (0,1) that both run 0 -> 1.
    Mesh m = lodtest::make_mesh({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0}, {0, 1, 2, 0, 1, 3});
    Classification c = classify_vertices(m);
    EXPECT_EQ(c.classes[0], VertexClass::Locked);
    EXPECT_EQ(c.classes[1], VertexClass::Locked);
}

TEST(Classify, CowHasOnePinchedVertex) {
    // Welding the cow's vertices 44 and 2903 leaves one pinched vertex.
    Classification c = classify_vertices(read_mesh(lodtest::asset("cow.off")));
    EXPECT_EQ(c.locked_count, 1u);
    EXPECT_EQ(c.classes[44], VertexClass::Locked);
}

// reach_bound (what a mesh allows before any criterion costs reach)
namespace {

// b's triangles appended to a's, b's vertices after a's
Mesh joined(Mesh a, const Mesh& b) {
    uint32_t offset = uint32_t(a.vertex_count());
    a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
    for (uint32_t i : b.indices)
        a.indices.push_back(i + offset);
    return a;
}

ReachBound bound_of(const Mesh& m) { return reach_bound(m, classify_vertices(m)); }

} // namespace

TEST(ReachBound, ATetrahedronKeepsEveryVertexAndAnOpenPieceThree) {
    ReachBound t = bound_of(lodtest::tetrahedron());
    EXPECT_EQ(t.pieces, 1u);
    EXPECT_EQ(t.floor_vertices, 4u);
    EXPECT_EQ(t.max_percent, 0.0);
    ReachBound g = bound_of(lodtest::grid(4)); // 25 vertices, one open piece
    EXPECT_EQ(g.floor_vertices, 3u);
    EXPECT_DOUBLE_EQ(g.max_percent, 100.0 * 22 / 25);
}

TEST(ReachBound, CountsEveryPieceALoneVertexAndTheLockedOnes) {
    // a tetrahedron, an 8-vertex bipyramid, a 25-vertex sheet and one vertex in no triangle
    Mesh m = joined(joined(lodtest::tetrahedron(), lodtest::bipyramid(6, 1)), lodtest::grid(4));
    m.positions.insert(m.positions.end(), {5, 5, 5});
    ReachBound b = bound_of(m);
    EXPECT_EQ(b.pieces, 3u);
    EXPECT_EQ(b.floor_vertices, 4u + 4u + 3u + 1u);
    EXPECT_DOUBLE_EQ(b.max_percent, 100.0 * (38 - 12) / 38);
    // a bow-tie: one piece through its pinched (Locked) vertex, and no more than its 5 vertices
    Mesh bow = lodtest::make_mesh({0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0}, {0, 1, 2, 0, 3, 4});
    EXPECT_EQ(bound_of(bow).pieces, 1u);
    EXPECT_EQ(bound_of(bow).floor_vertices, 3u);
}

TEST(ReachBound, LockedVerticesSetTheFloorOfTheirPiece) {
    // bunny_holes with its 69 stray back faces dropped (the paper's filter): one piece with 166
    // vertices locked (non-manifold), so at most 1721 of 1887 go
    FilterOptions paper;
    paper.keep_double_sided = false;
    Mesh holes = read_mesh(lodtest::asset("bunny_holes.ply"), nullptr, paper);
    Classification c = classify_vertices(holes);
    ReachBound b = reach_bound(holes, c);
    EXPECT_EQ(b.pieces, 1u);
    EXPECT_EQ(b.floor_vertices, c.locked_count);
    EXPECT_EQ(c.locked_count, 166u);
    EXPECT_LT(b.max_percent, 95.0);
    // kept (the default), they are shells of their own, each with a floor of its own
    Mesh kept = read_mesh(lodtest::asset("bunny_holes.ply"));
    Classification ck = classify_vertices(kept);
    ReachBound bk = reach_bound(kept, ck);
    EXPECT_GT(bk.pieces, 1u);
    EXPECT_GT(bk.floor_vertices, b.floor_vertices);
}

// The bound holds for every method on meshes that stop early, and a closed mesh reaches it.
TEST(ReachBound, NoMethodGoesPastIt) {
    for (const char* name : {"spider.obj", "bunny_holes.ply"}) {
        Mesh mesh = read_mesh(lodtest::asset(name));
        ReachBound b = bound_of(mesh);
        for (Measure m : {Measure::DCLOD, Measure::TCLOD, Measure::VolLOD, Measure::PVLOD, Measure::FMLOD,
                          Measure::MELOD, Measure::FMSLOD, Measure::QEM}) {
            SimplifyOptions o;
            o.method = MethodDescriptor::single(m);
            CollapseTrace trace = simplify(mesh, o);
            EXPECT_GE(mesh.vertex_count() - trace.removed_vertex.size(), b.floor_vertices)
                << name << " " << measure_info(m).name;
        }
        SimplifyOptions budget; // a legality option only stops a run sooner
        budget.fold_budget_percent = 0.8;
        EXPECT_GE(mesh.vertex_count() - simplify(mesh, budget).removed_vertex.size(), b.floor_vertices) << name;
    }
    Mesh cone = lodtest::bipyramid(6, 1);
    EXPECT_EQ(cone.vertex_count() - simplify(cone, SimplifyOptions()).removed_vertex.size(),
              bound_of(cone).floor_vertices);
}
