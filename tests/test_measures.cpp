// The measures (docs/measures.md, paper Eqs. 1-8) and the blend (docs/measures.md, paper §6) against values
// computed by hand and by an independent, straightforward re-implementation of the formulas.
#include "lodlab/io.h"
#include "lodlab/simplify.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

using namespace lod;

namespace {

using V = std::array<double, 3>;
V sub(V a, V b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V add(V a, V b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V mul(double s, V a) { return {s * a[0], s * a[1], s * a[2]}; }
double dotp(V a, V b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V crossp(V a, V b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
double len(V a) { return std::sqrt(dotp(a, a)); }
V unit(V a) { return mul(1.0 / len(a), a); }

// The vertex measures: every measure but QEM, canonical and named readings.
std::vector<Measure> vertex_measures() {
    std::vector<Measure> all;
    for (int k = 0; k < kMeasureCount; ++k)
        if (Measure(k) != Measure::QEM) all.push_back(Measure(k));
    return all;
}

double C(double x) { return 1 - x * x / 2 + x * x * x * x / 24; } // the paper's order-4 cos

// Reference: the vertex measures' Centre sums for v -> w, on unit-diagonal coordinates,
// indexed by Measure (the QEM slot is unused).
std::array<double, kMeasureCount> reference_sums(const Mesh& m, uint32_t v, uint32_t w, double* phi_factor) {
    double lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
    for (size_t i = 0; i < m.vertex_count(); ++i)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], double(m.positions[3 * i + k]));
            hi[k] = std::max(hi[k], double(m.positions[3 * i + k]));
        }
    double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                            (hi[2] - lo[2]) * (hi[2] - lo[2]));
    auto P = [&](uint32_t i) {
        V p;
        for (int k = 0; k < 3; ++k)
            p[k] = (m.positions[3 * i + k] - 0.5 * (lo[k] + hi[k])) / diag;
        return p;
    };
    std::array<double, kMeasureCount> s{};
    V pv = P(v), pw = P(w);
    std::vector<uint32_t> ring;
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        const uint32_t* c = &m.indices[3 * t];
        int k = c[0] == v ? 0 : c[1] == v ? 1 : c[2] == v ? 2 : -1;
        if (k < 0) continue;
        ring.push_back(c[(k + 1) % 3]);
        ring.push_back(c[(k + 2) % 3]);
        if (c[0] == w || c[1] == w || c[2] == w) continue;
        V a = P(c[(k + 1) % 3]), b = P(c[(k + 2) % 3]);
        V n = unit(crossp(sub(a, pv), sub(b, pv))), n2 = unit(crossp(sub(a, pw), sub(b, pw)));
        double theta = 1 - dotp(n, n2);
        double d = std::fabs(dotp(sub(pv, a), n2));
        s[int(Measure::DCLOD)] += theta * (0.5 * (len(sub(pv, a)) + len(sub(pv, b))) + len(sub(pw, pv)));
        s[int(Measure::DCLODPrinted)] += theta * len(add(mul(0.5, add(sub(pv, a), sub(pv, b))), sub(pw, pv)));
        s[int(Measure::TCLOD)] += theta * len(sub(pv, mul(1.0 / 3, add(pw, add(a, b)))));
        s[int(Measure::TCLODPrinted)] += theta * len(sub(pv, mul(1.0 / 3, add(pv, add(a, b)))));
        s[int(Measure::VolLOD)] += theta * std::fabs(dotp(crossp(sub(pw, a), sub(b, a)), sub(pv, a)));
        s[int(Measure::PVLOD)] += d;
        s[int(Measure::PVLODTheta)] += d * C(theta / 2);
        s[int(Measure::PVLODCorner)] += d * C(std::acos(dotp(unit(sub(a, pv)), unit(sub(b, pv)))) / 2);
        double l1 = (len(sub(a, pv)) + len(sub(b, pv)) + len(sub(b, a))) / 3;
        double l2 = (len(sub(a, pw)) + len(sub(b, pw)) + len(sub(b, a))) / 3;
        s[int(Measure::FMLOD)] += theta * 0.5 * (l1 + l2);
        double a1 = 0.5 * len(crossp(sub(a, pv), sub(b, pv))), a2 = 0.5 * len(crossp(sub(a, pw), sub(b, pw)));
        s[int(Measure::MELOD)] += theta * 0.5 * (a1 + a2);
        s[int(Measure::FMSLOD)] += theta * a2;
    }
    double min_cos = 1;
    for (size_t i = 0; i < ring.size(); ++i)
        for (size_t j = 0; j < ring.size(); ++j)
            if (ring[i] != ring[j])
                min_cos = std::min(min_cos, dotp(unit(sub(P(ring[i]), pv)), unit(sub(P(ring[j]), pv))));
    *phi_factor = C(std::acos(min_cos) / 2);
    s[int(Measure::PVLOD)] *= *phi_factor;
    return s;
}

CandidateReport probe(const Mesh& m, uint32_t v, uint32_t w, Measure measure) {
    SimplifyOptions o;
    o.method = MethodDescriptor::single(measure);
    return evaluate_collapse(m, v, w, o);
}

} // namespace

TEST(Measures, SquareBipyramidByHand) {
    // Apex (0,0,1) over the square (1,0,0), (0,1,0), (-1,0,0), (0,-1,0), bottom (0,0,-1).
    // Collapse apex -> (1,0,0): the two surviving triangles flatten into z = 0.
    Mesh m = lodtest::bipyramid(4, 1.0f);
    const double diag = 2 * std::sqrt(3.0);      // bounding box [-1,1]^3
    const double theta = 1 - 1 / std::sqrt(3.0); // 1 - n.n', n = (-1,1,1)/sqrt(3), n' = (0,0,1)
    const double c = C(M_PI / 4);                // C(phi/2), phi = 90 deg between opposite... adjacent ring edges
    struct Expect {
        Measure m;
        double value;
    } expect[] = {
        // prose: 0.5 (|v-a| + |v-b|) + |w-v| = 0.5 (sqrt 2 + sqrt 2) + sqrt 2, in both triangles
        {Measure::DCLOD, 2 * theta * 2 * std::sqrt(2.0) / diag},
        {Measure::DCLODPrinted, 2 * theta * std::sqrt(2.5) / diag},     // |(1.5, -0.5, 0)|
        {Measure::TCLOD, 2 * theta * std::sqrt(10.0) / 3 / diag},       // |v - (0, 1/3, 0)|
        {Measure::TCLODPrinted, 2 * theta * std::sqrt(6.0) / 3 / diag}, // |(2v - a - b) / 3| = |(1, -1, 2)| / 3
        {Measure::VolLOD, 2 * theta * 2 / std::pow(diag, 3)},           // |(0,0,-2) . (0,-1,1)|
        {Measure::PVLOD, c * 2 / diag},                                 // distance 1 to z = 0, twice
        {Measure::PVLODTheta, C(theta / 2) * 2 / diag},                 // the same distances, weighted by C(theta/2)
        {Measure::PVLODCorner, C(M_PI / 6) * 2 / diag},                 // corner angle at the apex: 60 degrees
        {Measure::FMLOD, 2 * theta * 0.5 * (std::sqrt(2.0) + (2 * std::sqrt(2.0) + 2) / 3) / diag},
        {Measure::MELOD, 2 * theta * 0.5 * (std::sqrt(3.0) / 2 + 1) / (diag * diag)},
        {Measure::FMSLOD, 2 * theta * 1.0 / (diag * diag)},
        // QEM (Garland & Heckbert): two apex planes at squared distance 4/3, area sqrt(3)/2 each
        {Measure::QEM, 4 / std::sqrt(3.0) / std::pow(diag, 4)},
    };
    for (const Expect& e : expect) {
        SimplifyOptions o;
        // QEM inside a blend is the half-edge quadric error at the target (pure QEM would
        // move the target to the optimum instead).
        std::string error;
        if (e.m == Measure::QEM)
            ASSERT_TRUE(MethodDescriptor::parse_blend("qem=1,dclod=1", &o.method, &error));
        else
            o.method = MethodDescriptor::single(e.m);
        CandidateReport r = evaluate_collapse(m, 0, 1, o);
        ASSERT_TRUE(r.legal) << measure_info(e.m).name;
        EXPECT_NEAR(r.per_measure[int(e.m)], e.value, 1e-5 * e.value) << measure_info(e.m).name;
    }
}

TEST(Measures, MatchReferenceOnIrregularFan) {
    // A closed, irregular bipyramid with a bumpy ring: every candidate of the apex.
    Mesh m = lodtest::bipyramid(7, 0.8f, -0.6f);
    for (size_t i = 1; i <= 7; ++i)
        m.positions[3 * i + 2] = 0.15f * float(std::sin(3.0 * double(i)));
    m.positions[3 * 2 + 0] *= 1.3f;
    for (uint32_t w = 1; w <= 7; ++w) {
        double phi;
        auto ref = reference_sums(m, 0, w, &phi);
        for (Measure k : vertex_measures()) {
            CandidateReport r = probe(m, 0, w, k);
            if (!r.legal) continue;
            EXPECT_NEAR(r.per_measure[int(k)], ref[int(k)], 1e-9 + 1e-6 * ref[int(k)])
                << measure_info(k).name << " w=" << w;
        }
    }
}

TEST(Measures, BoundaryFormAddsOutlineTerm) {
    // Paper Eqs. 2, 4, 6, 8: 50 Phi |v - w| + 2 * (Centre sum), candidates the two boundary
    // neighbours only; Phi the angle at w between (w, v) and (w, v_other).
    Mesh m = lodtest::open_fan(5, 0.4f);
    uint32_t v = 0, w = 1, other = 6;
    double phi_factor;
    auto ref = reference_sums(m, v, w, &phi_factor);
    double ymax = 0;
    for (size_t i = 0; i < m.vertex_count(); ++i)
        ymax = std::max(ymax, double(m.positions[3 * i + 1]));
    double diag = std::sqrt(4 + ymax * ymax + 0.16); // x in [-1, 1], y in [0, ymax], z in [0, 0.4]
    auto P = [&](uint32_t i) { return V{m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]}; };
    double Phi = std::acos(dotp(unit(sub(P(v), P(w))), unit(sub(P(other), P(w)))));
    double outline = 50 * Phi * len(sub(P(v), P(w))) / diag;
    for (Measure k : vertex_measures()) {
        CandidateReport r = probe(m, v, w, k);
        ASSERT_TRUE(r.legal) << measure_info(k).name;
        EXPECT_NEAR(r.per_measure[int(k)], outline + 2 * ref[int(k)], 1e-6 * (outline + 2 * ref[int(k)]))
            << measure_info(k).name;
        EXPECT_NEAR(r.outline_turn, Phi, 1e-9);
    }
    // a Boundary vertex may not collapse onto an interior neighbour
    EXPECT_FALSE(probe(m, 0, 3, Measure::DCLOD).legal);
}

TEST(Measures, BoundaryTargetIsTheSmallerTurn) {
    // Paper §4.1: "Vertex v1 can either be collapsed onto v2 or v9. We will choose the smaller
    // Phi value." A half fan whose rim is squashed on one side: towards w = 1 the outline turns
    // less (smaller Phi) but the Centre sum is larger, so the two rules disagree.
    Mesh m = lodtest::open_fan(4, 0.6f);
    m.positions[3 * 1 + 0] = 1.3f; // rim vertex 1 further out along +x: a straighter outline there
    m.positions[3 * 2 + 2] = 0.2f; // and a bump next to it
    for (Measure k : {Measure::DCLOD, Measure::TCLOD, Measure::VolLOD, Measure::PVLOD}) {
        SCOPED_TRACE(measure_info(k).name);
        CandidateReport to1 = probe(m, 0, 1, k), to5 = probe(m, 0, 5, k);
        ASSERT_TRUE(to1.legal && to5.legal);
        ASSERT_LT(to1.outline_turn, to5.outline_turn - 0.05);
        uint32_t cheaper = to1.total < to5.total ? 1 : 5;
        EXPECT_EQ(to1.chosen_target, 1u); // the smaller turn, whatever the costs
        SimplifyOptions o;
        o.method = MethodDescriptor::single(k);
        o.boundary_target = BoundaryTarget::Cheaper;
        EXPECT_EQ(evaluate_collapse(m, 0, 1, o).chosen_target, cheaper);
        if (k == Measure::DCLOD) {
            EXPECT_EQ(cheaper, 5u) << "the fixture no longer separates the two rules";
        }
    }
}

TEST(Measures, FlatFanCostsNothingForThetaMeasures) {
    Mesh m = lodtest::grid(4); // flat: theta = 0 everywhere
    uint32_t centre = 2 * 5 + 2, neighbour = centre + 1;
    for (Measure k : vertex_measures()) {
        CandidateReport r = probe(m, centre, neighbour, k);
        ASSERT_TRUE(r.legal);
        EXPECT_NEAR(r.per_measure[int(k)], 0.0, 1e-12) << measure_info(k).name;
    }
}

TEST(Blend, PaperWeightsAndRatios) {
    // Paper Fig. 17: weights 95, 60, 20, 45 -> 0.431818, 0.272727, 0.0909091, 0.204545.
    MethodDescriptor d;
    std::string error;
    ASSERT_TRUE(MethodDescriptor::parse_blend("pvlod=95,vollod=60,tclod=20,dclod=45", &d, &error)) << error;
    auto p = d.normalized_weights();
    EXPECT_NEAR(p[int(Measure::PVLOD)], 0.431818, 1e-6);
    EXPECT_NEAR(p[int(Measure::VolLOD)], 0.272727, 1e-6);
    EXPECT_NEAR(p[int(Measure::TCLOD)], 0.0909091, 1e-6);
    EXPECT_NEAR(p[int(Measure::DCLOD)], 0.204545, 1e-6);
    EXPECT_FALSE(MethodDescriptor::parse_blend("pvlod=abc", &d, &error));
    EXPECT_FALSE(MethodDescriptor::parse_blend("nosuch=1", &d, &error));
    EXPECT_FALSE(MethodDescriptor::parse_blend("dclod=0", &d, &error));

    // cost = sum_m p_m r_m cost_m with Table 1 ratios 1, 15, 16000, 2
    Mesh m = lodtest::bipyramid(4, 1.0f);
    SimplifyOptions o;
    ASSERT_TRUE(MethodDescriptor::parse_blend("pvlod=95,vollod=60,tclod=20,dclod=45", &o.method, &error));
    CandidateReport r = evaluate_collapse(m, 0, 1, o);
    ASSERT_TRUE(r.legal);
    double expected = 0.431818181818 * 2 * r.per_measure[int(Measure::PVLOD)] +
                      0.272727272727 * 16000 * r.per_measure[int(Measure::VolLOD)] +
                      0.090909090909 * 15 * r.per_measure[int(Measure::TCLOD)] +
                      0.204545454545 * 1 * r.per_measure[int(Measure::DCLOD)];
    EXPECT_NEAR(r.total, expected, 1e-9 * expected);
    EXPECT_EQ(r.ratios[int(Measure::VolLOD)], 16000.0);
    // each blended term against the single-measure value
    for (Measure k : {Measure::PVLOD, Measure::VolLOD, Measure::TCLOD, Measure::DCLOD})
        EXPECT_NEAR(r.per_measure[int(k)], probe(m, 0, 1, k).per_measure[int(k)], 1e-12);
}

TEST(Blend, AutoRatiosUseInitialMedians) {
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    SimplifyOptions o;
    std::string error;
    ASSERT_TRUE(MethodDescriptor::parse_blend("dclod=1,vollod=1", &o.method, &error));
    o.method.ratio_mode = RatioMode::Auto;
    o.max_collapses = 1;
    CollapseTrace t = simplify(cow, o);
    // median initial VolLOD cost is far smaller than DCLOD's: its ratio must be far larger
    EXPECT_GT(t.ratios[int(Measure::VolLOD)], 100 * t.ratios[int(Measure::DCLOD)]);
    EXPECT_GT(t.ratios[int(Measure::DCLOD)], 1.0);
}

TEST(Blend, NamesRoundTrip) {
    Measure m;
    for (int k = 0; k < kMeasureCount; ++k) {
        ASSERT_TRUE(parse_measure(measure_info(Measure(k)).name, &m));
        EXPECT_EQ(int(m), k);
    }
    EXPECT_TRUE(parse_measure("PVLOD", &m));
    EXPECT_FALSE(parse_measure("pvl", &m));
    EXPECT_EQ(MethodDescriptor::fastest_pvlod().name(), "fastest");
    EXPECT_TRUE(measure_info(Measure::FMLOD).reconstruction);
    EXPECT_FALSE(measure_info(Measure::DCLOD).reconstruction);
}

// docs/measures.md, the default measure: QEM where the mesh has normals, texture coordinates or
// colours and may move its vertices, VolLOD for bare geometry, a material table alone, or a mesh
// whose levels must keep the file's vertices.
TEST(Measures, DefaultMeasureFollowsWhatTheMeshHolds) {
    Mesh m;
    m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    m.indices = {0, 1, 2};
    EXPECT_EQ(default_measure(m), Measure::VolLOD);
    m.wedges.vertex = {0, 1, 2};
    m.wedges.corner = {0, 1, 2};
    m.wedges.material = {0, 0, 0};
    EXPECT_EQ(default_measure(m), Measure::VolLOD);
    m.wedges.uv = {0, 0, 1, 0, 0, 1};
    EXPECT_EQ(default_measure(m), Measure::QEM);
    EXPECT_EQ(default_measure(m, true), Measure::VolLOD);
    m.wedges.uv.clear();
    m.wedges.normal = {0, 0, 1, 0, 0, 1, 0, 0, 1};
    EXPECT_EQ(default_measure(m), Measure::QEM);
}
