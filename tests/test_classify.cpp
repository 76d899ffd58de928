// Vertex classification (paper §3, SPEC §1 step 2).
#include "simplify.h"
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
    // SPEC §1: welding the cow's vertices 44 and 2903 leaves one pinched vertex.
    Classification c = classify_vertices(read_mesh(lodtest::asset("cow.off")));
    EXPECT_EQ(c.locked_count, 1u);
    EXPECT_EQ(c.classes[44], VertexClass::Locked);
}
