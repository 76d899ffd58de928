// Metro-style distance: known answers (identical meshes, a plane against a shifted plane, a
// sphere against a scaled sphere), the closest-point tree against brute force, determinism,
// and sample counts.
#include "lodlab/io.h"
#include "lodlab/metro.h"
#include "lodlab/sequence.h"
#include "lodlab/simplify.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <sstream>

using namespace lod;
using namespace lodtest;

namespace {

Mesh translated(Mesh m, float dx, float dy, float dz) {
    for (size_t i = 0; i < m.vertex_count(); ++i) {
        m.positions[3 * i] += dx;
        m.positions[3 * i + 1] += dy;
        m.positions[3 * i + 2] += dz;
    }
    return m;
}

Mesh scaled(Mesh m, float s) {
    for (float& x : m.positions)
        x *= s;
    return m;
}

// Icosahedron subdivided `levels` times, vertices pushed onto the unit sphere.
Mesh icosphere(int levels) {
    const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
    std::vector<float> p = {-1, t,  0,  1, t, 0,  -1, -t, 0,  1, -t, 0, 0,  -1, t,  0,  1, t,
                            0,  -1, -t, 0, 1, -t, t,  0,  -1, t, 0,  1, -t, 0,  -1, -t, 0, 1};
    std::vector<uint32_t> f = {0, 11, 5,  0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
                               4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3,  9,  4, 3,  4,  2, 3, 2, 6, 3,
                               6, 8,  3,  8, 9,  4, 9, 5, 2, 4, 11, 6,  2, 10, 8,  6, 7, 9, 8, 1};
    auto normalise = [&](uint32_t v) {
        float* q = &p[3 * v];
        float l = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        for (int k = 0; k < 3; ++k)
            q[k] /= l;
    };
    for (uint32_t v = 0; v < 12; ++v)
        normalise(v);
    for (int level = 0; level < levels; ++level) {
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
        auto midpoint = [&](uint32_t a, uint32_t b) {
            auto key = std::make_pair(std::min(a, b), std::max(a, b));
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            uint32_t v = uint32_t(p.size() / 3);
            for (int k = 0; k < 3; ++k)
                p.push_back(0.5f * (p[3 * a + k] + p[3 * b + k]));
            normalise(v);
            mid[key] = v;
            return v;
        };
        std::vector<uint32_t> g;
        for (size_t i = 0; i < f.size(); i += 3) {
            uint32_t a = f[i], b = f[i + 1], c = f[i + 2];
            uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
            g.insert(g.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
        }
        f.swap(g);
    }
    return make_mesh(p, f);
}

// Independent closest-point distance: projection onto the plane when it falls inside, else the
// nearest of the three edges.
double brute_sq(const Mesh& m, const double q[3]) {
    auto P = [&](uint32_t i, int k) { return double(m.positions[3 * size_t(i) + k]); };
    auto seg = [&](uint32_t a, uint32_t b) {
        double d[3], w[3], dd = 0, dw = 0;
        for (int k = 0; k < 3; ++k) {
            d[k] = P(b, k) - P(a, k);
            w[k] = q[k] - P(a, k);
            dd += d[k] * d[k];
            dw += d[k] * w[k];
        }
        double t = dd > 0 ? std::clamp(dw / dd, 0.0, 1.0) : 0.0, s = 0;
        for (int k = 0; k < 3; ++k)
            s += (w[k] - t * d[k]) * (w[k] - t * d[k]);
        return s;
    };
    double best = INFINITY;
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        uint32_t a = m.indices[3 * t], b = m.indices[3 * t + 1], c = m.indices[3 * t + 2];
        double e1[3], e2[3], w[3], n[3];
        for (int k = 0; k < 3; ++k) {
            e1[k] = P(b, k) - P(a, k);
            e2[k] = P(c, k) - P(a, k);
            w[k] = q[k] - P(a, k);
        }
        n[0] = e1[1] * e2[2] - e1[2] * e2[1];
        n[1] = e1[2] * e2[0] - e1[0] * e2[2];
        n[2] = e1[0] * e2[1] - e1[1] * e2[0];
        double nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        double d = std::min(seg(a, b), std::min(seg(b, c), seg(c, a)));
        if (nn > 0) {
            double h = (w[0] * n[0] + w[1] * n[1] + w[2] * n[2]) / nn;
            double f[3] = {w[0] - h * n[0], w[1] - h * n[1], w[2] - h * n[2]}; // in-plane offset
            // barycentric coordinates of the foot
            double d00 = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2];
            double d01 = e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2];
            double d11 = e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2];
            double d20 = f[0] * e1[0] + f[1] * e1[1] + f[2] * e1[2];
            double d21 = f[0] * e2[0] + f[1] * e2[1] + f[2] * e2[2];
            double den = d00 * d11 - d01 * d01;
            double v = (d11 * d20 - d01 * d21) / den, u = (d00 * d21 - d01 * d20) / den;
            if (v >= 0 && u >= 0 && u + v <= 1) d = std::min(d, h * h * nn);
        }
        best = std::min(best, d);
    }
    return best;
}

} // namespace

TEST(Metro, IdenticalMeshesGiveZero) {
    Mesh cow = read_mesh(asset("cow.off"));
    MetroResult r = metro(cow, cow);
    double diag = r.diagonal;
    EXPECT_GT(diag, 0);
    EXPECT_LT(r.max, 1e-9 * diag);
    EXPECT_LT(r.mean, 1e-9 * diag);
    EXPECT_LT(r.rms, 1e-9 * diag);
}

TEST(Metro, PlaneAgainstShiftedPlane) {
    // Two sheets over the same unit square, tessellated differently, 0.05 apart: every sample
    // on either sheet has its closest point straight across, at exactly 0.05.
    Mesh a = grid(20);
    Mesh b = translated(grid(7), 0, 0, 0.05f);
    MetroResult r = metro(a, b);
    for (const MetroDirection& d : {r.forward, r.backward}) {
        EXPECT_NEAR(d.mean, 0.05, 1e-6);
        EXPECT_NEAR(d.max, 0.05, 1e-6);
        EXPECT_NEAR(d.rms, 0.05, 1e-6);
        EXPECT_NEAR(d.area, 1.0, 1e-6);
    }
    EXPECT_NEAR(r.max, 0.05, 1e-6);
    EXPECT_NEAR(r.diagonal, std::sqrt(2.0), 1e-6);
}

TEST(Metro, PlaneAgainstSmallerPlaneIsAsymmetric) {
    // B covers only x <= 0.5 of A: from A the far edge x = 1 is 0.5 away; from B everything is
    // on A. Forward mean over the uniform face samples: the mean of max(0, x - 0.5) = 1/8.
    Mesh a = grid(16);
    Mesh b = grid(8);
    for (size_t i = 0; i < b.vertex_count(); ++i)
        b.positions[3 * i] *= 0.5f;
    MetroResult r = metro(a, b);
    EXPECT_NEAR(r.forward.max, 0.5, 1e-6);
    EXPECT_NEAR(r.forward.mean, 0.125, 0.005);
    EXPECT_NEAR(r.forward.rms, std::sqrt(1.0 / 24.0), 0.005); // sqrt of the mean of (x-0.5)^2 on [0.5,1]
    EXPECT_LT(r.backward.max, 1e-9);
    EXPECT_DOUBLE_EQ(r.max, r.forward.max);
    EXPECT_DOUBLE_EQ(r.mean, r.forward.mean);
}

TEST(Metro, SphereAgainstScaledSphere) {
    // A tessellated unit sphere against the same tessellation scaled by 1.1: each point p of A
    // has 1.1 p on B, so no distance exceeds 0.1 |p| <= 0.1, and chords keep it close to 0.1.
    Mesh a = icosphere(4);
    Mesh b = scaled(a, 1.1f);
    MetroResult r = metro(a, b);
    EXPECT_LE(r.forward.max, 0.1 + 1e-6);
    EXPECT_GT(r.forward.mean, 0.095);
    EXPECT_LE(r.forward.mean, 0.1 + 1e-6);
    EXPECT_NEAR(r.backward.mean, 0.1, 0.005);
    EXPECT_NEAR(r.mean, 0.1, 0.005);
    EXPECT_NEAR(r.forward.area, 4 * M_PI, 0.05 * 4 * M_PI);
}

TEST(Metro, TreeMatchesBruteForce) {
    Mesh cow = read_mesh(asset("cow.off"));
    ClosestPointTree tree(cow);
    std::mt19937 gen(7);
    std::uniform_real_distribution<double> u(-0.8, 0.8);
    uint32_t hint = UINT32_MAX;
    for (int i = 0; i < 300; ++i) {
        double q[3] = {u(gen), u(gen), u(gen)};
        double fast = tree.squared_distance(q, i % 2 ? &hint : nullptr);
        double slow = brute_sq(cow, q);
        ASSERT_NEAR(fast, slow, 1e-9 * (1 + slow)) << "query " << i;
    }
}

// The tree at other scales and far from the origin: its boxes are tested in float with a
// rounding margin, which must never judge a box farther than it is.
TEST(Metro, TreeMatchesBruteForceFarFromTheOriginAndAtSmallScales) {
    Mesh cow = read_mesh(asset("cow.off"));
    for (double scale : {1e-5, 3e3}) {
        for (double offset : {0.0, 2e3}) {
            SCOPED_TRACE("scale " + std::to_string(scale) + " offset " + std::to_string(offset));
            Mesh m = cow;
            for (size_t i = 0; i < m.positions.size(); ++i)
                m.positions[i] = float(m.positions[i] * scale + offset);
            ClosestPointTree tree(m);
            std::mt19937 gen(11);
            std::uniform_int_distribution<size_t> vertex(0, m.vertex_count() - 1);
            std::uniform_real_distribution<double> lift(-0.01, 0.01);
            uint32_t hint = UINT32_MAX;
            for (int i = 0; i < 200; ++i) {
                // near the surface, where boxes are close calls
                size_t v = vertex(gen);
                double q[3];
                for (int k = 0; k < 3; ++k)
                    q[k] = m.positions[3 * v + k] + lift(gen) * scale;
                double fast = tree.squared_distance(q, &hint);
                double slow = brute_sq(m, q);
                ASSERT_NEAR(fast, slow, 1e-9 * (1e-6 * scale * scale + slow)) << "query " << i;
            }
        }
    }
}

// Of equally near triangles (a point nearest a shared vertex or edge) the query returns the same
// one whatever triangle seeds it, so that what depends on the nearest triangle (the fold test,
// Metro's folded area) does not depend on the order of the queries.
TEST(Metro, EquallyNearTrianglesResolveAlikeWhateverTheHint) {
    Mesh cow = read_mesh(asset("cow.off"));
    ClosestPointTree tree(cow);
    std::mt19937 gen(3);
    std::uniform_int_distribution<size_t> vertex(0, cow.vertex_count() - 1);
    std::uniform_int_distribution<uint32_t> slot(0, uint32_t(cow.triangle_count() - 1));
    std::normal_distribution<double> dir(0, 1);
    // per vertex, the slots of the triangles around it: the equally near seeds for a query on it
    std::vector<std::vector<uint32_t>> around(cow.vertex_count());
    for (uint32_t s = 0; s < cow.triangle_count(); ++s)
        for (int c = 0; c < 3; ++c)
            around[cow.indices[3 * size_t(tree.triangle_of(s)) + c]].push_back(s);
    int at_vertex = 0;
    for (int i = 0; i < 200; ++i) {
        size_t v = vertex(gen);
        double q[3];
        for (int k = 0; k < 3; ++k)
            q[k] = cow.positions[3 * v + k] + (i % 2 ? 0.05 * dir(gen) : 0.0); // on the vertex, or off it
        uint32_t first = UINT32_MAX;
        double d = tree.squared_distance(q, &first);
        if (i % 2 == 0) {
            // on the vertex: distance 0, and the triangle is one of the vertex's own
            ASSERT_EQ(d, 0.0);
            const uint32_t* f = &cow.indices[3 * size_t(tree.triangle_of(first))];
            EXPECT_TRUE(f[0] == v || f[1] == v || f[2] == v) << "query " << i;
            ++at_vertex;
        }
        std::vector<uint32_t> seeds = around[v];
        for (int trial = 0; trial < 8; ++trial)
            seeds.push_back(slot(gen));
        for (uint32_t seed : seeds) {
            uint32_t hint = seed;
            double again = tree.squared_distance(q, &hint);
            ASSERT_EQ(again, d) << "query " << i;
            ASSERT_EQ(hint, first) << "query " << i << ", seeded with another triangle";
        }
    }
    EXPECT_EQ(at_vertex, 100);
}

// Leaves are tested two triangles at a time without branches; a degenerate triangle (a repeated
// corner, collinear corners) is left to the scalar code. Soup of both kinds against brute force,
// queries in every Voronoi region.
TEST(Metro, TreeMatchesBruteForceOnDegenerateTriangles) {
    std::mt19937 gen(17);
    std::uniform_real_distribution<float> u(-1, 1);
    std::vector<float> pos;
    std::vector<uint32_t> idx;
    for (uint32_t t = 0; t < 300; ++t) {
        float a[3], b[3], c[3];
        for (int k = 0; k < 3; ++k)
            a[k] = u(gen), b[k] = u(gen), c[k] = u(gen);
        if (t % 3 == 1) // collinear: c on the line through a and b
            for (int k = 0; k < 3; ++k)
                c[k] = a[k] + 2.0f * (b[k] - a[k]);
        if (t % 3 == 2) // a repeated corner
            for (int k = 0; k < 3; ++k)
                c[k] = a[k];
        for (const float* x : {a, b, c}) {
            idx.push_back(uint32_t(pos.size() / 3));
            pos.insert(pos.end(), x, x + 3);
        }
    }
    Mesh soup = make_mesh(pos, idx);
    ClosestPointTree tree(soup);
    std::uniform_real_distribution<double> q(-2, 2);
    uint32_t hint = UINT32_MAX;
    for (int i = 0; i < 500; ++i) {
        double p[3] = {q(gen), q(gen), q(gen)};
        double fast = tree.squared_distance(p, &hint);
        ASSERT_NEAR(fast, brute_sq(soup, p), 1e-9) << "query " << i;
    }
}

// The tree is cut by the surface area heuristic where that pays and by medians where it cannot
// (every centre on one point): long slivers of a tessellated cylinder (the shape the heuristic
// is for), a stack of one triangle repeated, and small triangles beside large ones, against brute
// force; and equally near triangles (the repeated ones) resolve to one whatever the seed.
TEST(Metro, TreeMatchesBruteForceOnSliversStacksAndMixedSizes) {
    std::vector<float> pos;
    std::vector<uint32_t> idx;
    auto corner = [&](float x, float y, float z) {
        idx.push_back(uint32_t(pos.size() / 3));
        pos.insert(pos.end(), {x, y, z});
    };
    const int around = 96;
    for (int i = 0; i < around; ++i) { // a cylinder of radius 0.05 and length 4 along x
        float a0 = float(2 * M_PI * i / around), a1 = float(2 * M_PI * (i + 1) / around);
        float y0 = 0.05f * std::cos(a0), z0 = 0.05f * std::sin(a0), y1 = 0.05f * std::cos(a1),
              z1 = 0.05f * std::sin(a1);
        corner(-2, y0, z0), corner(2, y0, z0), corner(2, y1, z1);
        corner(-2, y0, z0), corner(2, y1, z1), corner(-2, y1, z1);
    }
    for (int i = 0; i < 40; ++i) // one triangle 40 times
        corner(0, 0.5f, 0), corner(0.1f, 0.5f, 0), corner(0, 0.6f, 0);
    std::mt19937 gen(23);
    std::uniform_real_distribution<float> u(-1, 1);
    for (int i = 0; i < 200; ++i) { // small triangles and a few large ones
        float size = i % 20 == 0 ? 1.0f : 0.01f, x = u(gen), y = u(gen), z = u(gen);
        corner(x, y, z), corner(x + size * u(gen), y + size * u(gen), z),
            corner(x, y + size * u(gen), z + size * u(gen));
    }
    Mesh soup = make_mesh(pos, idx);
    ClosestPointTree tree(soup);
    std::uniform_real_distribution<double> q(-2.5, 2.5), near(-0.06, 0.06);
    uint32_t hint = UINT32_MAX;
    for (int i = 0; i < 600; ++i) {
        double p[3] = {q(gen), q(gen), q(gen)};
        if (i % 3 == 1) p[1] = near(gen), p[2] = near(gen);              // inside or just outside the cylinder
        if (i % 3 == 2) p[0] = 0.03, p[1] = 0.52, p[2] = 0.02 * (i % 2); // on or above the stack
        double fast = tree.squared_distance(p, &hint);
        ASSERT_NEAR(fast, brute_sq(soup, p), 1e-9) << "query " << i;
        if (i % 3 == 2) {
            uint32_t seeded = (i * 7919u) % uint32_t(soup.triangle_count());
            ASSERT_EQ(tree.squared_distance(p, &seeded), fast);
            ASSERT_EQ(seeded, hint) << "query " << i << ": another of the equally near triangles";
        }
    }
}

TEST(Metro, PointTriangleRegions) {
    Mesh t = make_mesh({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2});
    ClosestPointTree tree(t);
    auto d = [&](double x, double y, double z) {
        double q[3] = {x, y, z};
        return std::sqrt(tree.squared_distance(q));
    };
    EXPECT_NEAR(d(0.2, 0.2, 0.5), 0.5, 1e-12);        // above the face
    EXPECT_NEAR(d(-1, -1, 0), std::sqrt(2.0), 1e-12); // beyond vertex 0
    EXPECT_NEAR(d(2, -1, 0), std::sqrt(2.0), 1e-12);  // beyond vertex 1
    EXPECT_NEAR(d(0.5, -2, 0), 2.0, 1e-12);           // beyond edge 01
    EXPECT_NEAR(d(1, 1, 0), std::sqrt(0.5), 1e-12);   // beyond edge 12
    EXPECT_NEAR(d(-3, 0.5, 4), 5.0, 1e-12);           // beyond edge 20, lifted
}

TEST(Metro, DeterministicForAFixedSeed) {
    Mesh cow = read_mesh(asset("cow.off"));
    Mesh bumpy = cow;
    for (size_t i = 0; i < bumpy.positions.size(); ++i)
        bumpy.positions[i] += 0.002f * float(std::sin(double(i)));
    MetroOptions o;
    o.seed = 42;
    MetroResult a = metro(cow, bumpy, o), b = metro(cow, bumpy, o);
    EXPECT_EQ(a.mean, b.mean);
    EXPECT_EQ(a.max, b.max);
    EXPECT_EQ(a.rms, b.rms);
    o.seed = 43;
    MetroResult c = metro(cow, bumpy, o);
    EXPECT_NE(a.mean, c.mean);
    EXPECT_NEAR(a.mean, c.mean, 0.05 * a.mean); // another seed, the same estimate
}

TEST(Metro, SampleCounts) {
    Mesh cow = read_mesh(asset("cow.off"));
    MetroDirection d = metro_direction(cow, cow);
    EXPECT_EQ(d.vertex_samples, cow.vertex_count());
    // the default: at least kDefaultMetroSamples (10 a face read the maximum too low; docs/evaluation.md)
    EXPECT_EQ(d.face_samples, kDefaultMetroSamples);
    EXPECT_EQ(d.edge_samples, kDefaultMetroSamples / 4);
    EXPECT_EQ(d.facing_away, 0.0);
    MetroOptions o;
    o.samples = 1000;
    d = metro_direction(cow, cow, o);
    EXPECT_EQ(d.face_samples, 1000u);
    EXPECT_EQ(d.edge_samples, 250u);
}

TEST(Metro, FoldedAreaIsTheShareFacingAway) {
    Mesh a = icosphere(3);
    MetroOptions o;
    o.samples = 20000;
    EXPECT_EQ(metro(a, a, o).folded_area, 0.0);
    // every triangle reversed: all of it faces away
    Mesh flipped = a;
    for (size_t t = 0; t < flipped.triangle_count(); ++t)
        std::swap(flipped.indices[3 * t + 1], flipped.indices[3 * t + 2]);
    EXPECT_EQ(metro(a, flipped, o).folded_area, 1.0);
    // the triangles of the upper half (by centroid) reversed: about half the area
    Mesh half = a;
    double flipped_area = 0, area = 0;
    for (size_t t = 0; t < half.triangle_count(); ++t) {
        const float* p[3];
        for (int c = 0; c < 3; ++c)
            p[c] = &half.positions[3 * half.indices[3 * t + c]];
        double e1[3], e2[3];
        for (int k = 0; k < 3; ++k)
            e1[k] = p[1][k] - p[0][k], e2[k] = p[2][k] - p[0][k];
        double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        double ta = 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        area += ta;
        if (p[0][2] + p[1][2] + p[2][2] > 0) {
            std::swap(half.indices[3 * t + 1], half.indices[3 * t + 2]);
            flipped_area += ta;
        }
    }
    EXPECT_NEAR(metro(a, half, o).folded_area, flipped_area / area, 0.01);
}

// The apex of a square pyramid, dropped from the level, is carried to the corners of the base
// triangle closest to it; the base vertices lie on the original (their own distance is 0).
TEST(VertexDeviation, RemovedApexGoesToTheClosestTrianglesCorners) {
    const float h = 0.75f;
    Mesh original = make_mesh({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5f, 0.5f, h},
                              {0, 2, 1, 0, 3, 2, 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4});
    Mesh level = make_mesh(original.positions, {0, 2, 1, 0, 3, 2}); // apex unused
    ClosestPointTree tree(original);
    std::vector<float> d = vertex_deviation(original, tree, level);
    ASSERT_EQ(d.size(), 5u);
    EXPECT_EQ(d[4], 0.0f);    // unused by the level
    EXPECT_FLOAT_EQ(d[0], h); // both base triangles hold the diagonal 0-2 under the apex
    EXPECT_FLOAT_EQ(d[2], h);
    EXPECT_FLOAT_EQ(*std::max_element(d.begin(), d.end()), h);
    // exactly one of 1, 3 (the triangle the query chose) also gets it; the other stays 0
    EXPECT_EQ((d[1] == 0.0f) + (d[3] == 0.0f), 1);
}

// A moved vertex (QEM's placement) has a distance of its own.
TEST(VertexDeviation, MovedVertexCountsItsOwnDistance) {
    Mesh original = grid(6);
    Mesh level = original;
    level.positions[3 * 10 + 2] += 0.25f; // lift one vertex off the plane
    ClosestPointTree tree(original);
    std::vector<float> d = vertex_deviation(original, tree, level);
    EXPECT_NEAR(d[10], 0.25f, 1e-6);
}

// On real levels of the cow: zero at full resolution; above it, positive and never above
// Metro's sampled maximum (which includes the original's vertices as forward samples).
TEST(VertexDeviation, BoundedByMetroOnTheCow) {
    Mesh cow = read_mesh(asset("cow.off"));
    ClosestPointTree tree(cow);
    for (Measure m : {Measure::PVLOD, Measure::QEM}) {
        SimplifyOptions o;
        o.method = MethodDescriptor::single(m);
        ProgressiveSequence seq = build_sequence(cow, o);
        Replayer r(cow, seq);
        for (double percent : {0.0, 50.0, 90.0}) {
            r.set_level(seq.level_for_percent(percent));
            Mesh level = make_mesh(r.positions(), std::vector<uint32_t>(r.indices().begin(),
                                                                        r.indices().begin() + 3 * r.triangle_count()));
            std::vector<float> d = vertex_deviation(cow, tree, level);
            float worst = *std::max_element(d.begin(), d.end());
            if (percent == 0.0) {
                EXPECT_EQ(worst, 0.0f) << measure_info(m).name;
                continue;
            }
            MetroOptions few; // every vertex is a sample whatever the count: the bound holds
            few.samples = 20000;
            MetroResult metro_result = metro(cow, r.mesh(), few);
            EXPECT_GT(worst, 0.0f) << measure_info(m).name << " " << percent;
            EXPECT_LE(worst, metro_result.max * (1 + 1e-5) + 1e-7) << measure_info(m).name << " " << percent;
            // ... and it reads a real part of it: the vertices are where the error is largest
            EXPECT_GE(worst, 0.3 * metro_result.max) << measure_info(m).name << " " << percent;
        }
    }
}

namespace {

// The reference for the fold queries: every triangle on its own, in a tree of one triangle, so
// the distances and normals come from the very arithmetic the full tree uses.
struct OneByOne {
    std::vector<ClosestPointTree> trees;
    explicit OneByOne(const Mesh& mesh) {
        for (size_t t = 0; t < mesh.triangle_count(); ++t) {
            Mesh one;
            one.positions = mesh.positions;
            one.indices = {mesh.indices[3 * t], mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]};
            trees.emplace_back(one);
        }
    }
    double distance(size_t t, const double p[3]) const { return trees[t].squared_distance(p); }
    bool all_face(const double c[3], double r, const double n[3]) const {
        for (size_t t = 0; t < trees.size(); ++t) {
            double u[3];
            trees[t].unit_normal(0, u);
            bool degenerate = u[0] == 0 && u[1] == 0 && u[2] == 0;
            if (distance(t, c) <= r * r && !degenerate && u[0] * n[0] + u[1] * n[1] + u[2] * n[2] < 1e-9) return false;
        }
        return true;
    }
};

void random_direction(std::mt19937& gen, double n[3]) {
    std::normal_distribution<double> g(0, 1);
    double l = 0;
    while (!(l > 1e-6)) {
        for (int k = 0; k < 3; ++k)
            n[k] = g(gen);
        l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    }
    for (int k = 0; k < 3; ++k)
        n[k] /= l;
}

} // namespace

// The fold estimate's shortcut: no triangle within the radius faces away from n. The cones
// only prune, so the answer is the same with and without them, and it is that of every triangle
// tested on its own.
TEST(Metro, AllFaceMatchesEveryTriangleOnItsOwn) {
    Mesh cow = read_mesh(asset("cow.off"));
    OneByOne reference(cow);
    ClosestPointTree plain(cow), coned(cow);
    coned.build_normal_cones();
    std::mt19937 gen(5);
    std::uniform_real_distribution<double> radius(0, 0.1), lift(-0.01, 0.01);
    std::uniform_int_distribution<size_t> vertex(0, cow.vertex_count() - 1);
    int yes = 0;
    for (int i = 0; i < 300; ++i) {
        size_t v = vertex(gen);
        double c[3], n[3];
        for (int k = 0; k < 3; ++k)
            c[k] = cow.positions[3 * v + k] + lift(gen);
        // mostly near the vertex's own facing, so that both answers come up
        random_direction(gen, n);
        if (i % 3) {
            double normal[3] = {0, 0, 0}; // area-weighted, from the triangles at v
            for (size_t t = 0; t < cow.triangle_count(); ++t) {
                const uint32_t* f = &cow.indices[3 * t];
                if (f[0] != v && f[1] != v && f[2] != v) continue;
                double e1[3], e2[3];
                for (int k = 0; k < 3; ++k) {
                    e1[k] = double(cow.positions[3 * f[1] + k]) - cow.positions[3 * f[0] + k];
                    e2[k] = double(cow.positions[3 * f[2] + k]) - cow.positions[3 * f[0] + k];
                }
                normal[0] += e1[1] * e2[2] - e1[2] * e2[1];
                normal[1] += e1[2] * e2[0] - e1[0] * e2[2];
                normal[2] += e1[0] * e2[1] - e1[1] * e2[0];
            }
            double ln = std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
            for (int k = 0; k < 3; ++k)
                n[k] = 0.3 * n[k] + normal[k] / ln;
            double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            for (int k = 0; k < 3; ++k)
                n[k] /= l;
        }
        double r = i % 5 ? radius(gen) * 0.2 : radius(gen);
        bool expected = reference.all_face(c, r, n);
        yes += expected;
        EXPECT_EQ(plain.all_face(c, r, n), expected) << "query " << i;
        EXPECT_EQ(coned.all_face(c, r, n), expected) << "query " << i;
    }
    EXPECT_GT(yes, 30);
    EXPECT_LT(yes, 270);
}
