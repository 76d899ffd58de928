// The pieces of the collapse engine, each on its own: the heap, the live mesh and
// its adjacency, the quadric, normal cones, legality, the measure table and the connectivity
// checker. These are core tests: they use the library only, no executable.
#include "lodlab/io.h"
#include "lodlab/sequence.h"
#include "lodlab/simplify.h"
#include "simplify/adjacency.h"
#include "simplify/attribute_quadric.h"
#include "simplify/checker.h"
#include "simplify/legality.h"
#include "simplify/live_mesh.h"
#include "simplify/measure_terms.h"
#include "simplify/qem.h"
#include "simplify/quadric.h"
#include "simplify/vertex_heap.h"
#include "test_util.h"
#include "util/flat_map.h"
#include "util/normal_cone.h"
#include "util/worker_pool.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <map>
#include <random>

using namespace lod;
using namespace lod::detail;

TEST(VertexHeap, PopsByCostThenIdAndFollowsUpdates) {
    VertexHeap heap(6);
    heap.update(4, 2.0);
    heap.update(1, 2.0);
    heap.update(3, 0.5);
    heap.update(5, 9.0);
    EXPECT_EQ(heap.top(), 3u);
    heap.update(3, 7.0);       // moves down
    EXPECT_EQ(heap.top(), 1u); // a tie goes to the smaller id
    heap.erase(1);
    EXPECT_FALSE(heap.contains(1));
    EXPECT_EQ(heap.top(), 4u);
    heap.update(5, -1.0); // moves up
    std::vector<uint32_t> order;
    while (!heap.empty()) {
        order.push_back(heap.top());
        heap.erase(heap.top());
    }
    EXPECT_EQ(order, (std::vector<uint32_t>{5, 4, 3}));
}

TEST(VertexHeap, AgreesWithASortOnRandomKeys) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> key(0, 20); // many ties
    const uint32_t n = 500;
    VertexHeap heap(n);
    std::vector<double> k(n);
    for (uint32_t v = 0; v < n; ++v)
        heap.update(v, k[v] = key(rng));
    for (uint32_t v = 0; v < n; v += 3)
        heap.update(v, k[v] = key(rng));
    for (uint32_t v = 1; v < n; v += 7)
        heap.erase(v);
    std::vector<std::pair<double, uint32_t>> expect;
    for (uint32_t v = 0; v < n; ++v)
        if (v % 7 != 1) expect.push_back({k[v], v});
    std::sort(expect.begin(), expect.end());
    for (const auto& e : expect) {
        ASSERT_EQ(heap.top(), e.second);
        heap.erase(heap.top());
    }
    EXPECT_TRUE(heap.empty());
}

TEST(LiveMesh, RingsAndAdjacencyFollowEdits) {
    Mesh g = lodtest::grid(3); // 4 x 4 vertices, vertex 5 is interior
    LiveMesh m;
    m.init(g, classify_vertices(g).classes);
    EXPECT_NEAR(length(m.pos[15] - m.pos[0]), 1.0, 1e-12); // unit diagonal
    std::vector<RingEntry> ring;
    m.gather_ring(5, ring);
    ASSERT_EQ(ring.size(), 6u); // the grid's diagonals give interior valence 6
    for (const RingEntry& r : ring)
        EXPECT_EQ(r.edge_triangles, 2u) << r.vertex;
    m.gather_ring(0, ring); // a corner: edges to 1 and 4 lie on the boundary
    size_t boundary_edges = 0;
    for (const RingEntry& r : ring)
        boundary_edges += r.edge_triangles == 1;
    EXPECT_EQ(boundary_edges, 2u);
    // the adjacency follows removal and appends, however many there are
    uint32_t first = m.adj.begin(5)[0];
    uint32_t before = m.adj.count(5);
    m.adj.remove(5, first);
    EXPECT_EQ(m.adj.count(5), before - 1);
    for (int i = 0; i < 40; ++i)
        m.adj.append(5, first);
    EXPECT_EQ(m.adj.count(5), before + 39);
    uint32_t out[2];
    m.gather_ring(5, ring);
    EXPECT_EQ(m.vanishing_triangles(5, ring[0].vertex, out), 2u);
}

TEST(Quadric, ErrorIsSquaredPlaneDistanceAndOptimumIsTheCorner) {
    Quadric q;
    q += Quadric::plane({1, 0, 0}, -1, 1); // x = 1
    q += Quadric::plane({0, 1, 0}, -2, 1); // y = 2
    EXPECT_NEAR(q.error({3, 2, 5}), 4.0, 1e-12);
    Vec3 p;
    EXPECT_FALSE(q.optimum(&p));          // two planes: a line of minima, ill-conditioned
    q += Quadric::plane({0, 0, 1}, 3, 2); // z = -3, weight 2
    ASSERT_TRUE(q.optimum(&p));
    EXPECT_NEAR(p.x, 1, 1e-12);
    EXPECT_NEAR(p.y, 2, 1e-12);
    EXPECT_NEAR(p.z, -3, 1e-12);
    EXPECT_NEAR(q.error({1, 2, -2}), 2.0, 1e-12);
    // on a segment the minimiser is the closest point of the segment to the corner
    ASSERT_TRUE(q.segment_optimum({1, 2, 0}, {1, 2, -10}, &p));
    EXPECT_NEAR(p.z, -3, 1e-12);
    ASSERT_TRUE(q.segment_optimum({1, 2, 0}, {1, 2, 10}, &p));
    EXPECT_NEAR(p.z, 0, 1e-12); // clamped at the end nearer the corner
}

TEST(NormalCone, MergeHoldsBothCones) {
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0, 1);
    for (int i = 0; i < 200; ++i) {
        Vec3 a = normalized({n(rng), n(rng), n(rng)}), b = normalized({n(rng), n(rng), n(rng)});
        NormalCone ca{float(a.x), float(a.y), float(a.z), float(std::fabs(n(rng)) * 0.3)};
        NormalCone cb{float(b.x), float(b.y), float(b.z), float(std::fabs(n(rng)) * 0.3)};
        NormalCone m = merge_cones(ca, cb);
        // the angle through atan2 (acos loses digits near 0, where a cone meets itself)
        auto angle = [](Vec3 x, Vec3 y) { return std::atan2(length(cross(x, y)), dot(x, y)); };
        // each input cone lies inside the merged one (float storage: a little slack)
        EXPECT_LE(angle(m.axis(), ca.axis()) + ca.angle, m.angle + 1e-5) << i;
        EXPECT_LE(angle(m.axis(), cb.axis()) + cb.angle, m.angle + 1e-5) << i;
        // and is no wider than the larger one, or the two side by side
        double side_by_side = 0.5 * (angle(ca.axis(), cb.axis()) + ca.angle + cb.angle);
        EXPECT_LE(m.angle, std::max({double(ca.angle), double(cb.angle), side_by_side}) + 1e-5) << i;
    }
}

TEST(Legality, LinkConditionBoundaryRuleAndFlips) {
    SimplifyOptions o;
    {
        // Every edge of a tetrahedron fails the link condition: the result would be two
        // triangles glued back to back.
        Mesh tet = lodtest::tetrahedron();
        LiveMesh m;
        m.init(tet, classify_vertices(tet).classes);
        Legality legality;
        legality.init(m, o, false);
        std::vector<RingEntry> ring;
        m.gather_ring(0, ring);
        for (const RingEntry& r : ring)
            EXPECT_FALSE(legality.topology_legal(m, 0, r.vertex, ring)) << r.vertex;
    }
    Mesh g = lodtest::grid(3);
    LiveMesh m;
    m.init(g, classify_vertices(g).classes);
    Legality legality;
    legality.init(m, o, false);
    std::vector<RingEntry> ring;
    // vertex 1 lies on the boundary: along it (to 0 or 2) yes, inwards (to 5) no
    m.gather_ring(1, ring);
    EXPECT_TRUE(legality.legal(m, 1, 0, m.pos[0], ring));
    EXPECT_TRUE(legality.legal(m, 1, 2, m.pos[2], ring));
    EXPECT_FALSE(legality.topology_legal(m, 1, 5, ring));
    // interior vertex 5 onto a neighbour: legal; with the target dragged across the fan, the
    // surviving triangles flip and the geometry test refuses it
    m.gather_ring(5, ring);
    EXPECT_TRUE(legality.legal(m, 5, 6, m.pos[6], ring));
    Vec3 far = m.pos[5] + 3.0 * (m.pos[5] - m.pos[6]);
    EXPECT_FALSE(legality.geometry_legal(m, 5, 6, far));
}

TEST(MeasureTerms, EveryMeasureHasItsRowAndTheTermsMatchTheEquations) {
    for (int k = 0; k < kMeasureCount; ++k) {
        EXPECT_EQ(int(measure_term(Measure(k)).measure), k);
        EXPECT_EQ(measure_term(Measure(k)).term == nullptr, Measure(k) == Measure::QEM);
    }
    // one survivor: v = (0,0,1) over the triangle a = (1,0,0), b = (0,1,0); target w = origin
    FanEntry f{};
    f.pa = {1, 0, 0};
    f.pb = {0, 1, 0};
    Vec3 pv{0, 0, 1}, pw{0, 0, 0};
    Vec3 c_old = cross(f.pa - pv, f.pb - pv);
    f.n_old = normalized(c_old);
    f.area_old = 0.5 * length(c_old);
    f.l_va = length(pv - f.pa);
    f.l_vb = length(pv - f.pb);
    f.l_ab = length(f.pb - f.pa);
    f.corner = 0.75;
    Survivor s{&f, pv, pw, length(pw - pv), {0, 0, 1}, 0.5, 1.0 - dot(f.n_old, Vec3{0, 0, 1})};
    double theta = 1.0 - 1.0 / std::sqrt(3.0);
    ASSERT_NEAR(s.theta, theta, 1e-15);
    auto term = [&](Measure m) { return measure_term(m).term(s); };
    EXPECT_NEAR(term(Measure::DCLOD), theta * (std::sqrt(2.0) + 1.0), 1e-12); // Eq. 1, prose
    EXPECT_NEAR(term(Measure::DCLODPrinted), theta * std::sqrt(0.5), 1e-12);  // |w - (a+b)/2|
    EXPECT_NEAR(term(Measure::TCLOD), theta * std::sqrt(2.0 / 9.0 + 1.0), 1e-12);
    EXPECT_NEAR(term(Measure::TCLODPrinted), theta * std::sqrt(2.0 / 9.0 + 4.0 / 9.0), 1e-12);
    EXPECT_NEAR(term(Measure::VolLOD), theta * 1.0, 1e-12); // 6 x the unit corner tetrahedron
    EXPECT_NEAR(term(Measure::PVLOD), 1.0, 1e-12);          // v is 1 above the new plane
    EXPECT_NEAR(term(Measure::PVLODTheta), cos_taylor4(0.5 * theta), 1e-12);
    EXPECT_NEAR(term(Measure::PVLODCorner), 0.75, 1e-12);
    double l_new = (1.0 + 1.0 + std::sqrt(2.0)) / 3.0;
    double l_old = (std::sqrt(2.0) * 3.0) / 3.0;
    EXPECT_NEAR(term(Measure::FMLOD), theta * 0.5 * (l_old + l_new), 1e-12);
    EXPECT_NEAR(term(Measure::MELOD), theta * 0.5 * (f.area_old + 0.5), 1e-12);
    EXPECT_NEAR(term(Measure::FMSLOD), theta * 0.5, 1e-12);
    EXPECT_TRUE(measure_term(Measure::PVLOD).silhouette_weight);
    EXPECT_FALSE(measure_term(Measure::PVLODTheta).silhouette_weight);
}

TEST(Qem, BoundaryQuadricsHoldTheOutline) {
    // On a flat open grid every face quadric is zero at any point of the plane; only the boundary
    // planes make sliding a boundary vertex off its outline cost anything.
    Mesh g = lodtest::grid(4);
    LiveMesh m;
    m.init(g, classify_vertices(g).classes);
    std::vector<Quadric> q = vertex_quadrics(m);
    Vec3 along = m.pos[2], inwards = m.pos[2] + 0.1 * (m.pos[7] - m.pos[2]);
    EXPECT_NEAR(q[2].error(along), 0.0, 1e-15);
    EXPECT_GT(q[2].error(inwards), 0.0);
    EXPECT_NEAR(q[12].error(m.pos[12] + Vec3{0.05, 0.05, 0}), 0.0, 1e-15); // interior, in plane
    CandidateCost c;
    qem_collapse_cost(m, q, 12, 13, nullptr, &c); // interior onto interior: anywhere on the plane is free
    EXPECT_NEAR(c.total, 0.0, 1e-15);
    qem_collapse_cost(m, q, 1, 2, nullptr, &c); // along the boundary: stays on the outline segment
    EXPECT_NEAR(c.placement.y, m.pos[1].y, 1e-12);
}

namespace {

// The quad q[0..3] as the two faces (0, 1, 2) and (0, 2, 3), each of weight w, with the values
// field(p) at its corners, added to *sum; false when a face was degenerate.
template <typename Field> bool add_quad(AttributeQuadric* sum, const Vec3 (&q)[4], Field field, double w) {
    const int faces[2][3] = {{0, 1, 2}, {0, 2, 3}};
    for (const auto& f : faces) {
        Vec3 p[3] = {q[f[0]], q[f[1]], q[f[2]]};
        auto v0 = field(p[0]), v1 = field(p[1]), v2 = field(p[2]);
        const float* s[3] = {v0.data(), v1.data(), v2.data()};
        if (!sum->add_face(p, s, int(v0.size()), w)) return false;
    }
    return true;
}

} // namespace

// Hoppe 1999's attribute quadric (attribute_quadric.h): over faces that interpolate one linear
// field, the best value at any point of their plane is the field's value there and costs
// nothing; off the plane it is the value at the point's projection, and the cost is the
// geometric part's alone. Around a curved fan the best value at the vertex is its own.
TEST(AttributeQuadric, FitsTheFieldTheFacesInterpolate) {
    auto field = [](Vec3 p) { return std::array<float, 2>{float(0.5 * p.x - 0.25 * p.y + 0.1), float(2.0 * p.y)}; };
    Vec3 q[4] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    AttributeQuadric sum;
    ASSERT_TRUE(add_quad(&sum, q, field, 0.5));
    for (Vec3 p : {Vec3{0.3, 0.6, 0}, Vec3{2, -1, 0}, Vec3{0.5, 0.5, 0}}) {
        double s[2];
        ASSERT_TRUE(sum.values_at(p, 2, s));
        EXPECT_NEAR(s[0], field(p)[0], 1e-6);
        EXPECT_NEAR(s[1], field(p)[1], 1e-6);
        EXPECT_NEAR(sum.reduced(2).error(p), 0.0, 1e-9);
    }
    double s[2];
    sum.values_at(Vec3{0.3, 0.6, 0.8}, 2, s); // off the plane: the projection's value
    EXPECT_NEAR(s[0], field(Vec3{0.3, 0.6, 0})[0], 1e-6);
    EXPECT_NEAR(sum.reduced(2).error(Vec3{0.3, 0.6, 0.8}), 0.0, 1e-9);
    // a degenerate face adds nothing
    Vec3 line[3] = {q[0], q[1], 2.0 * q[1]};
    std::array<float, 2> v{1, 2};
    const float* same[3] = {v.data(), v.data(), v.data()};
    AttributeQuadric none;
    EXPECT_FALSE(none.add_face(line, same, 2, 1.0));
    EXPECT_FALSE(none.values_at(q[0], 2, s));

    // a curved fan of six faces around the apex, the values random: the apex keeps its own
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1, 1);
    Vec3 apex{0, 0, 0.4};
    float apex_value[3] = {u(rng), u(rng), u(rng)};
    AttributeQuadric fan;
    for (int k = 0; k < 6; ++k) {
        double a0 = k * 1.0471975511965976, a1 = (k + 1) * 1.0471975511965976;
        Vec3 p[3] = {
            apex, {std::cos(a0), std::sin(a0), 0.1 * k}, {std::cos(a1), std::sin(a1), std::fmod(0.1 * (k + 1), 0.6)}};
        float r1[3] = {u(rng), u(rng), u(rng)}, r2[3] = {u(rng), u(rng), u(rng)};
        const float* vals[3] = {apex_value, r1, r2};
        ASSERT_TRUE(fan.add_face(p, vals, 3, 0.5 * length(cross(p[1] - p[0], p[2] - p[0]))));
    }
    double at_apex[3];
    fan.values_at(apex, 3, at_apex);
    for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(at_apex[j], apex_value[j], 1e-5);
    // away from the apex the faces disagree: the reduced quadric charges for it
    EXPECT_GT(fan.reduced(3).error(apex + Vec3{0.3, 0.2, 0}), 1e-4);
}

TEST(AttributeQuadric, StoredInFloatsItFitsAsInDoubles) {
    // the engine keeps the quadrics as floats (WedgeAttributes): stored and added back, a
    // quadric gives the same values and the same near-zero error on the field it fits
    auto field = [](Vec3 p) { return std::array<float, 3>{float(0.3 * p.x + 0.2), float(-p.y), 0.5f}; };
    Vec3 q[4] = {{-0.4, -0.3, 0.1}, {0.4, -0.3, 0.1}, {0.4, 0.3, 0.1}, {-0.4, 0.3, 0.1}};
    AttributeQuadric exact;
    ASSERT_TRUE(add_quad(&exact, q, field, 0.24));
    std::vector<float> stored(size_t(AttributeQuadric::stored_size(3)));
    EXPECT_EQ(stored.size(), 23u);
    exact.store(3, stored.data());
    AttributeQuadric back;
    back.add_stored(3, stored.data());
    back.add_stored(3, stored.data()); // twice the faces: the same field, the same values
    for (Vec3 p : {Vec3{0.1, 0.2, 0.1}, Vec3{-0.3, 0.25, 0.1}}) {
        double a[3], b[3];
        ASSERT_TRUE(exact.values_at(p, 3, a));
        ASSERT_TRUE(back.values_at(p, 3, b));
        for (int j = 0; j < 3; ++j) {
            EXPECT_NEAR(a[j], field(p)[size_t(j)], 1e-6);
            EXPECT_NEAR(b[j], a[j], 1e-6);
        }
        // the reduction cancels: what is left is rounding, far below a real attribute error
        EXPECT_LT(back.reduced(3).error(p), 1e-6 * back.alpha);
    }
}

TEST(Adjacency, ListsThatGrowKeepTheirOrderAndTheArenaStaysBounded) {
    // a fan of n triangles around vertex 0 with rim vertices 1..n; then, over and over, a rim
    // vertex takes over its neighbour's triangles (as a collapse moves a fan), so lists grow,
    // move to the arena's end and leave holes, and the arena has to be compacted
    const uint32_t n = 64;
    std::vector<uint32_t> tri;
    for (uint32_t k = 0; k < n; ++k)
        tri.insert(tri.end(), {0, 1 + k, 1 + (k + 1) % n});
    Adjacency adj;
    adj.build(tri, n + 1);
    const size_t initial = adj.arena_size();
    // reference lists, in the order the adjacency must keep
    std::vector<std::vector<uint32_t>> ref(n + 1);
    for (uint32_t t = 0; t < n; ++t)
        for (int c = 0; c < 3; ++c)
            ref[tri[3 * t + c]].push_back(t);
    std::mt19937 rng(3);
    for (int round = 0; round < 4000; ++round) {
        uint32_t from = 1 + uint32_t(rng() % n), to = 1 + uint32_t(rng() % n);
        if (from == to || ref[from].empty()) continue;
        // move every triangle of `from` that does not hold `to` over to `to`
        std::vector<uint32_t> moving = ref[from];
        for (uint32_t t : moving) {
            uint32_t* c = &tri[3 * t];
            if (c[0] == to || c[1] == to || c[2] == to) continue;
            adj.remove(from, t);
            auto& r = ref[from];
            size_t i = size_t(std::find(r.begin(), r.end(), t) - r.begin());
            r[i] = r.back(); // the adjacency fills the hole with its last entry
            r.pop_back();
            for (int k = 0; k < 3; ++k)
                if (c[k] == from) c[k] = to;
            adj.append(to, t);
            ref[to].push_back(t);
        }
    }
    size_t held = 0;
    for (uint32_t v = 0; v <= n; ++v) {
        ASSERT_EQ(adj.count(v), ref[v].size()) << "vertex " << v;
        for (size_t i = 0; i < ref[v].size(); ++i)
            EXPECT_EQ(adj.begin(v)[i], ref[v][i]) << "vertex " << v << " entry " << i;
        held += ref[v].size();
    }
    // without reclaiming the holes the arena grows with every move; with it, it stays within a
    // small multiple of what the lists hold
    EXPECT_LT(adj.arena_size(), 8 * (held + initial));
}

TEST(Checker, SummariesOfKnownShapes) {
    TopologySummary tet = summarize_topology(lodtest::tetrahedron());
    EXPECT_EQ(tet.euler, 2);
    EXPECT_EQ(tet.boundary_loops, 0u);
    EXPECT_EQ(tet.nonmanifold_vertices, 0u);
    TopologySummary grid = summarize_topology(lodtest::grid(5));
    EXPECT_EQ(grid.euler, 1);
    EXPECT_EQ(grid.boundary_loops, 1u);
    EXPECT_EQ(grid.vertices, 36u);
    // a bow-tie: one pinched vertex
    Mesh bow = lodtest::make_mesh({0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0}, {0, 1, 2, 0, 3, 4});
    EXPECT_EQ(summarize_topology(bow).nonmanifold_vertices, 1u);
    EXPECT_EQ(summarize_topology(bow).boundary_loops, 1u); // the two outlines meet at the pinch
}

TEST(Checker, EveryReplayedLevelOfEveryMethodIsSound) {
    for (const char* name : {"cow.off", "bunny_holes.ply"}) {
        Mesh mesh = read_mesh(lodtest::asset(name));
        ASSERT_EQ(check_level(mesh, mesh), "");
        for (int k = 0; k < kCanonicalMeasureCount; ++k) {
            SimplifyOptions o;
            o.method = MethodDescriptor::single(Measure(k));
            ProgressiveSequence seq = build_sequence(mesh, o);
            for (double percent : {50.0, 90.0, 95.0, 100.0}) {
                size_t level = std::min(collapses_for_percent(percent, mesh.vertex_count()), seq.collapse_count());
                EXPECT_EQ(check_level(mesh, extract_level(mesh, seq, level)), "")
                    << name << " " << measure_info(Measure(k)).name << " at " << percent << " %";
            }
        }
    }
}

TEST(Checker, CatchesABrokenLevel) {
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    Mesh holed = cow;
    holed.indices.resize(holed.indices.size() - 3); // one triangle less: a new hole
    EXPECT_NE(check_level(cow, holed).find("Euler characteristic changed"), std::string::npos)
        << check_level(cow, holed);
    Mesh repeated = cow;
    repeated.indices[1] = repeated.indices[0];
    EXPECT_NE(check_level(cow, repeated).find("repeated vertex"), std::string::npos);
}

// The reader's hash table (util/flat_map.h): every key once, the first value kept, the same after
// it grows from its smallest size, and with keys whose hashes all collide.
TEST(FlatMap, KeepsTheFirstValueOfEveryKeyThroughGrowthAndCollisions) {
    struct Identity {
        size_t operator()(uint64_t k) const { return size_t(k); }
    };
    struct Constant {
        size_t operator()(uint64_t) const { return 7; }
    };
    detail::FlatMap<uint64_t, uint32_t, Identity> map; // grows from 16 slots
    std::mt19937_64 rng(3);
    std::vector<uint64_t> keys(50000);
    for (uint64_t& k : keys)
        k = rng() % 40000; // repeats
    std::map<uint64_t, uint32_t> first;
    for (uint32_t i = 0; i < keys.size(); ++i) {
        auto [value, fresh] = map.emplace(keys[i], i);
        auto [it, expected_fresh] = first.emplace(keys[i], i);
        ASSERT_EQ(fresh, expected_fresh) << i;
        ASSERT_EQ(*value, it->second) << i;
    }
    EXPECT_EQ(map.size(), first.size());
    for (auto [k, v] : first) // looked up again after all the growth
        EXPECT_EQ(*map.emplace(k, UINT32_MAX).first, v);
    detail::FlatMap<uint64_t, uint32_t, Constant> same(4);
    for (uint32_t i = 0; i < 300; ++i)
        ASSERT_TRUE(same.emplace(i, i).second);
    for (uint32_t i = 0; i < 300; ++i)
        ASSERT_EQ(*same.emplace(i, 0).first, i);
}

// The pool runs every index of every batch exactly once, on batches of any size one after
// another (helpers that wake late, batches shorter than the helpers), with more threads than
// cores; one thread runs them in order on the caller.
TEST(WorkerPool, RunsEveryIndexOfEveryBatchOnce) {
    for (unsigned threads : {1u, 2u, 5u}) {
        WorkerPool pool(threads);
        EXPECT_EQ(pool.threads(), std::max(1u, threads));
        std::vector<std::atomic<int>> hits(257);
        for (int batch = 0; batch < 3000; ++batch) {
            const size_t n = size_t(batch * 7919 % 258);
            for (auto& h : hits)
                h = 0;
            pool.run(n, [&](size_t i) { hits[i].fetch_add(1); });
            for (size_t i = 0; i < hits.size(); ++i)
                ASSERT_EQ(hits[i].load(), i < n ? 1 : 0) << threads << " threads, batch " << batch << ", index " << i;
        }
        std::vector<size_t> order;
        WorkerPool one(1);
        one.run(5, [&](size_t i) { order.push_back(i); });
        EXPECT_EQ(order, (std::vector<size_t>{0, 1, 2, 3, 4}));
    }
}

// The fold budget's estimates shared among threads (SimplifyOptions::threads) give the sequence
// one thread gives, collapse for collapse: each estimate draws its random numbers where it would
// one after another. The cow folds (so the budget is near and every check estimates), the spider
// has attributes, and QEM moves its targets; with the penalty and the hard budget alone.
TEST(Legality, FoldEstimatesSharedAmongThreadsGiveTheSameSequence) {
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    Mesh spider = read_mesh(lodtest::asset("spider.obj"));
    for (const Mesh* mesh : {&cow, &spider}) {
        for (Measure k : {Measure::DCLOD, Measure::QEM}) {
            for (double penalty : {16.0, 0.0}) {
                SimplifyOptions o;
                o.method = MethodDescriptor::single(k);
                o.fold_budget_percent = 0.8;
                o.fold_penalty = penalty;
                CollapseTrace one = simplify(*mesh, o);
                o.threads = 3;
                CollapseTrace three = simplify(*mesh, o);
                SCOPED_TRACE(std::string(mesh == &cow ? "cow " : "spider ") + measure_info(k).name + " penalty " +
                             std::to_string(penalty));
                ASSERT_GT(one.removed_vertex.size(), mesh->vertex_count() / 4);
                EXPECT_EQ(one.removed_vertex, three.removed_vertex);
                EXPECT_EQ(one.target_vertex, three.target_vertex);
                EXPECT_EQ(one.new_position, three.new_position);
                EXPECT_EQ(one.new_values, three.new_values);
                EXPECT_EQ(one.cost, three.cost);
                EXPECT_EQ(one.fold_refusals_at_end, three.fold_refusals_at_end);
            }
        }
    }
}
