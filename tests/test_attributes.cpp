// Attributes through the pipeline (docs/attributes.md): wedges from OBJ and PLY, the seam rule
// of the collapse engine, levels over the file's own wedges, and the writers.
#include "lodlab/io.h"
#include "lodlab/lodseq.h"
#include "lodlab/metro.h"
#include "lodlab/sequence.h"
#include "lodlab/simplify.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <set>

using namespace lod;
using lodtest::asset;

namespace {

// Texture charts of a mesh: triangles joined across an edge whose two corners on each side share
// their wedges. Returns, per wedge, the charts its triangles belong to.
std::vector<std::set<uint32_t>> wedge_charts(const Mesh& m) {
    size_t nt = m.triangle_count();
    std::vector<uint32_t> parent(nt);
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](uint32_t x) {
        while (parent[x] != x)
            x = parent[x] = parent[parent[x]];
        return x;
    };
    // edge keyed by its two wedges (smaller first): triangles that hold it on both sides
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> first;
    for (uint32_t t = 0; t < nt; ++t)
        for (int c = 0; c < 3; ++c) {
            uint32_t a = m.wedges.corner[3 * t + c], b = m.wedges.corner[3 * t + (c + 1) % 3];
            auto key = std::minmax(a, b);
            auto [it, fresh] = first.emplace(key, t);
            if (!fresh) parent[find(t)] = find(it->second);
        }
    std::vector<std::set<uint32_t>> charts(m.wedges.count());
    for (uint32_t t = 0; t < nt; ++t)
        for (int c = 0; c < 3; ++c)
            charts[m.wedges.corner[3 * t + c]].insert(find(t));
    return charts;
}

// Output triangles of level `level` whose three wedges share no chart of the input (a torn or
// stretched texture), and those whose corners have different materials.
struct SeamCheck {
    size_t torn = 0, mixed_material = 0, triangles = 0;
};

SeamCheck check_level(const Mesh& base, const ProgressiveSequence& seq, size_t level) {
    auto charts = wedge_charts(base);
    Replayer r(base, seq);
    r.set_level(level);
    SeamCheck out;
    out.triangles = r.triangle_count();
    const std::vector<uint32_t>& w = r.wedge_indices();
    for (size_t t = 0; t < r.triangle_count(); ++t) {
        uint32_t b[3];
        for (int c = 0; c < 3; ++c)
            b[c] = seq.wedge_order[w[3 * t + c]];
        bool shared = false;
        for (uint32_t chart : charts[b[0]])
            shared = shared || (charts[b[1]].count(chart) && charts[b[2]].count(chart));
        if (!shared) ++out.torn;
        if (!base.wedges.material.empty() && (base.wedges.material[b[0]] != base.wedges.material[b[1]] ||
                                              base.wedges.material[b[0]] != base.wedges.material[b[2]]))
            ++out.mixed_material;
    }
    return out;
}

// Per corner: position, uv (rounded to `uv_digits` decimals when > 0: OBJ's v is flipped on the way
// out and in, which may move it by a rounding) and material, as a multiset.
std::multiset<std::array<float, 6>> corner_set(const Mesh& m, int uv_digits = 0) {
    std::multiset<std::array<float, 6>> out;
    const float scale = uv_digits > 0 ? std::pow(10.0f, float(uv_digits)) : 0.0f;
    auto uv = [&](float x) { return scale > 0 ? std::round(x * scale) / scale : x; };
    for (size_t i = 0; i < m.indices.size(); ++i) {
        const float* p = &m.positions[3 * size_t(m.indices[i])];
        uint32_t w = m.wedges.corner[i];
        out.insert({p[0], p[1], p[2], uv(m.wedges.uv[2 * w]), uv(m.wedges.uv[2 * w + 1]), float(m.wedges.material[w])});
    }
    return out;
}

// A strip of 4 x 2 quads in the plane z = 0, cut by a UV seam down the middle column of
// vertices (x = 2): the left half maps to u in [0, 0.5], the right half to its own chart.
std::string seam_strip_obj() {
    std::string s;
    for (int y = 0; y <= 2; ++y)
        for (int x = 0; x <= 4; ++x)
            s += "v " + std::to_string(x) + " " + std::to_string(y) + " 0\n";
    // vt: left chart for x <= 2, right chart (offset by 10) for x >= 2
    for (int y = 0; y <= 2; ++y)
        for (int x = 0; x <= 4; ++x)
            s += "vt " + std::to_string(x * 0.1) + " " + std::to_string(y * 0.1) + "\n";
    for (int y = 0; y <= 2; ++y)
        s += "vt " + std::to_string(0.9) + " " + std::to_string(y * 0.1) + "\n"; // the seam's right side
    auto v = [](int x, int y) { return y * 5 + x + 1; };
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) {
            // on the right of the seam, column x = 2 uses the seam's right-side UVs (16..18)
            auto uv = [&](int cx, int cy) { return cx == 2 && x >= 2 ? 16 + cy : v(cx, cy); };
            auto corner = [&](int cx, int cy) { return std::to_string(v(cx, cy)) + "/" + std::to_string(uv(cx, cy)); };
            s += "f " + corner(x, y) + " " + corner(x + 1, y) + " " + corner(x + 1, y + 1) + "\n";
            s += "f " + corner(x, y) + " " + corner(x + 1, y + 1) + " " + corner(x, y + 1) + "\n";
        }
    return s;
}

// A flat 21 x 21 grid with one normal per vertex: they vary (a bumpy normal map's worth) where
// x < 0.5 and all point up where x >= 0.5. The geometry alone gives every collapse the same cost.
std::string half_bumpy_grid_obj() {
    std::string s;
    const int n = 20;
    for (int y = 0; y <= n; ++y)
        for (int x = 0; x <= n; ++x)
            s += "v " + std::to_string(double(x) / n) + " " + std::to_string(double(y) / n) + " 0\n";
    for (int y = 0; y <= n; ++y)
        for (int x = 0; x <= n; ++x) {
            double fx = double(x) / n, fy = double(y) / n;
            double a = fx < 0.5 ? 0.6 * std::sin(9 * fx + 4 * fy) : 0, b = fx < 0.5 ? 0.6 * std::cos(7 * fy) : 0;
            s += "vn " + std::to_string(a) + " " + std::to_string(b) + " 1\n";
        }
    auto v = [&](int x, int y) {
        std::string i = std::to_string(y * (n + 1) + x + 1);
        return i + "//" + i;
    };
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            s += "f " + v(x, y) + " " + v(x + 1, y) + " " + v(x + 1, y + 1) + "\n";
            s += "f " + v(x, y) + " " + v(x + 1, y + 1) + " " + v(x, y + 1) + "\n";
        }
    return s;
}

} // namespace

// docs/attributes.md, costs: with the normals' term the collapses go first where the normals do
// not change, and the level's shading normals stay closer to the original's; without attributes
// the term changes nothing.
TEST(Attributes, NormalTermSpendsTheCollapsesWhereTheNormalsAgree) {
    Mesh grid = filter_mesh(parse_raw_mesh(half_bumpy_grid_obj(), "obj", "grid.obj"), "grid.obj");
    ASSERT_TRUE(grid.has_attributes());
    for (Measure m : {Measure::DCLOD, Measure::PVLOD, Measure::QEM}) {
        SimplifyOptions o;
        o.method = MethodDescriptor::single(m);
        o.max_collapses = grid.vertex_count() * 3 / 10;
        double deviation[2];
        size_t removed_bumpy[2];
        for (int with = 0; with < 2; ++with) {
            o.normal_weight = with ? 1.0 : 0.0;
            CollapseTrace trace = simplify(grid, o);
            ASSERT_EQ(trace.collapse_count(), o.max_collapses) << measure_info(m).name;
            removed_bumpy[with] = 0;
            for (uint32_t v : trace.removed_vertex)
                removed_bumpy[with] += grid.positions[3 * size_t(v)] < 0.5f;
            ProgressiveSequence seq = build_sequence(grid, trace, o.method);
            Mesh level = extract_level(grid, seq, seq.collapse_count());
            AttributeDeviation d = attribute_deviation(grid, level, 20000);
            EXPECT_TRUE(d.shading_normals);
            deviation[with] = d.normal_mean_degrees;
        }
        EXPECT_LT(removed_bumpy[1], o.max_collapses / 10)
            << measure_info(m).name << " " << removed_bumpy[0] << " " << removed_bumpy[1] << " " << deviation[0] << " "
            << deviation[1];
        EXPECT_GT(removed_bumpy[0], removed_bumpy[1]) << measure_info(m).name;
        EXPECT_LT(deviation[1], 0.7 * deviation[0]) << measure_info(m).name;
    }
    // bare geometry: the weights are inert, the trace is the same collapse for collapse
    Mesh bare = read_mesh(asset("cow.off"));
    SimplifyOptions a, b;
    b.normal_weight = b.uv_weight = 4.0;
    a.max_collapses = b.max_collapses = 1000;
    EXPECT_EQ(simplify(bare, a).removed_vertex, simplify(bare, b).removed_vertex);
}

// The appearance measure: zero against itself, 180 degrees against its own normals reversed,
// the shift of the texture coordinates when they are moved.
TEST(Attributes, AttributeDeviationMeasuresNormalsAndTextureCoordinates) {
    Mesh spider = read_mesh(asset("spider.obj"));
    AttributeDeviation same = attribute_deviation(spider, spider, 20000);
    EXPECT_TRUE(same.shading_normals);
    EXPECT_EQ(same.samples, 20000u);
    EXPECT_LT(same.normal_mean_degrees, 0.05);
    EXPECT_GT(same.uv_samples, 15000u);
    EXPECT_LT(same.uv_mean, 1e-6);
    Mesh turned = spider;
    for (float& x : turned.wedges.normal)
        x = -x;
    for (float& x : turned.wedges.uv)
        x += 0.125f;
    AttributeDeviation d = attribute_deviation(spider, turned, 20000);
    EXPECT_GT(d.normal_mean_degrees, 179.9);
    EXPECT_NEAR(d.uv_mean, 0.125 * std::sqrt(2.0), 1e-4);
    EXPECT_NEAR(d.uv_max, 0.125 * std::sqrt(2.0), 1e-4);
    // materials renumbered, as another tool may write them: texture coordinates are compared by
    // the image each material shows, not by its index
    Mesh renumbered = spider;
    std::reverse(renumbered.materials.begin(), renumbered.materials.end());
    const uint32_t last = uint32_t(spider.materials.size() - 1);
    for (uint32_t& m : renumbered.wedges.material)
        m = last - m;
    AttributeDeviation r = attribute_deviation(spider, renumbered, 20000);
    EXPECT_EQ(r.uv_samples, same.uv_samples);
    EXPECT_LT(r.uv_mean, 1e-6);
}

// The seam check finds the two charts of the seam strip, passes the strip itself and a level of
// it, and catches a triangle given a corner from across the seam; a new texture coordinate is
// located in the chart that holds it, and one in no chart is counted apart.
TEST(Attributes, SeamIntegrityFindsTrianglesAcrossCharts) {
    Mesh strip = filter_mesh(parse_raw_mesh(seam_strip_obj(), "obj", "strip.obj"), "strip.obj");
    SeamIntegrity same = seam_integrity(strip, strip);
    EXPECT_EQ(same.charts, 2u);
    EXPECT_EQ(same.checked, strip.triangle_count());
    EXPECT_EQ(same.broken, 0u);
    EXPECT_EQ(same.unmatched, 0u);
    SimplifyOptions o;
    o.method = MethodDescriptor::single(Measure::DCLOD);
    ProgressiveSequence seq = build_sequence(strip, o);
    ASSERT_GT(seq.collapse_count(), 0u);
    Mesh level = extract_level(strip, seq, seq.collapse_count());
    EXPECT_EQ(seam_integrity(strip, level).broken, 0u);
    // a triangle right of the seam takes the left side's wedge at one of its seam corners
    Mesh torn = strip;
    bool done = false;
    for (size_t c = 0; c < torn.wedges.corner.size() && !done; ++c) {
        uint32_t w = torn.wedges.corner[c];
        if (torn.wedges.uv[2 * size_t(w)] < 0.85f) continue; // not the seam's right side
        for (uint32_t other = 0; other < torn.wedges.count(); ++other)
            if (other != w && torn.wedges.vertex[other] == torn.wedges.vertex[w]) {
                torn.wedges.corner[c] = other;
                done = true;
                break;
            }
    }
    ASSERT_TRUE(done);
    EXPECT_EQ(seam_integrity(strip, torn).broken, 1u);
    // a moved position is matched by its texture coordinate; a texture coordinate the original
    // lacks is not matched at all
    Mesh moved = strip;
    moved.positions[2] += 0.25f;
    SeamIntegrity p = seam_integrity(strip, moved);
    EXPECT_GT(p.matched_by_uv, 0u);
    EXPECT_EQ(p.checked, strip.triangle_count());
    EXPECT_EQ(p.broken, 0u);
    Mesh shifted = strip;
    shifted.wedges.uv[0] += 5.0f; // in no chart
    SeamIntegrity m = seam_integrity(strip, shifted);
    EXPECT_GT(m.unmatched, 0u);
    EXPECT_EQ(m.checked + m.unmatched, strip.triangle_count());
    // a new texture coordinate (as QEM's attribute quadric fits) is located in the charts whose
    // triangles hold it: inside its own chart it passes, inside the other chart it is torn
    uint32_t w = strip.wedges.corner[0];
    ASSERT_LT(strip.wedges.uv[2 * size_t(w)], 0.25f); // the left chart
    Mesh fitted = strip;
    fitted.wedges.uv[2 * size_t(w)] += 0.04f; // OBJ's v is flipped: the chart lies at v in [0.8, 1]
    fitted.wedges.uv[2 * size_t(w) + 1] -= 0.01f;
    SeamIntegrity f = seam_integrity(strip, fitted);
    EXPECT_GT(f.located, 0u);
    EXPECT_EQ(f.unmatched, 0u);
    EXPECT_EQ(f.broken, 0u);
    Mesh crossed = strip;
    crossed.wedges.uv[2 * size_t(w)] = 0.35f; // the right chart, between x = 3 and 4
    crossed.wedges.uv[2 * size_t(w) + 1] = 0.95f;
    SeamIntegrity x = seam_integrity(strip, crossed);
    EXPECT_GT(x.located, 0u);
    EXPECT_GT(x.broken, 0u);
}

TEST(Attributes, ObjKeepsUvsNormalsAndMaterialsAsWedges) {
    FilterReport report;
    Mesh spider = read_mesh(asset("spider.obj"), &report);
    ASSERT_TRUE(spider.has_attributes());
    EXPECT_EQ(spider.vertex_count(), 722u); // welded by position, as before
    EXPECT_EQ(spider.triangle_count(), 1312u);
    EXPECT_EQ(spider.wedges.uv.size(), 2 * spider.wedges.count());
    EXPECT_EQ(spider.wedges.normal.size(), 3 * spider.wedges.count());
    EXPECT_GT(spider.wedges.count(), spider.vertex_count());
    EXPECT_GT(seam_vertex_count(spider), 100u);
    ASSERT_EQ(spider.materials.size(), 5u); // spider.mtl defines five
    EXPECT_EQ(spider.materials[0].name, "Skin");
    // "map_Kd .\wal67ar_small.jpg": a Windows path, relative to the .mtl
    EXPECT_EQ(spider.materials[0].base_color_texture, asset("wal67ar_small.jpg"));
    EXPECT_NEAR(spider.materials[0].base_color[0], 0.827451f, 1e-6);
    EXPECT_TRUE(report.warnings.empty()) << report.warnings[0];
    for (size_t i = 0; i < spider.indices.size(); ++i)
        ASSERT_EQ(spider.wedges.vertex[spider.wedges.corner[i]], spider.indices[i]);
    // four materials are used by triangles, each triangle's corners in one
    std::set<uint32_t> used;
    for (size_t t = 0; t < spider.triangle_count(); ++t) {
        used.insert(spider.triangle_material(t));
        for (int c = 1; c < 3; ++c)
            ASSERT_EQ(spider.wedges.material[spider.wedges.corner[3 * t + c]], spider.triangle_material(t));
    }
    EXPECT_EQ(used.size(), 4u);
    // --geometry-only reads the same surface, bare
    FilterOptions bare;
    bare.keep_attributes = false;
    Mesh plain = read_mesh(asset("spider.obj"), nullptr, bare);
    EXPECT_FALSE(plain.has_attributes());
    EXPECT_EQ(plain.positions, spider.positions);
    EXPECT_EQ(plain.indices, spider.indices);
    // a bare file has no wedges at all
    EXPECT_FALSE(read_mesh(asset("cow.off")).has_attributes());
}

TEST(Attributes, MissingMaterialLibraryAndTextureAreWarnedNotFatal) {
    std::string dir = lodtest::temp_dir();
    std::string obj = "mtllib none.mtl\nmtllib here.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 "
                      "1\nusemtl Red\nf 1/1 2/2 3/3\nusemtl Lost\nf 2/2 4/1 3/3\n";
    std::ofstream(dir + "/m.obj") << obj;
    std::ofstream(dir + "/here.mtl") << "newmtl Red\nKd 1 0 0\nmap_Kd gone.png\n";
    FilterReport report;
    Mesh m = read_mesh(dir + "/m.obj", &report);
    ASSERT_EQ(m.materials.size(), 2u);
    EXPECT_EQ(m.materials[0].name, "Red");
    EXPECT_EQ(m.materials[1].name, "Lost"); // named by usemtl, defined nowhere: kept, white
    EXPECT_EQ(m.materials[1].base_color[0], 1.0f);
    ASSERT_EQ(report.warnings.size(), 2u);
    EXPECT_NE(report.warnings[0].find("none.mtl cannot be read"), std::string::npos) << report.warnings[0];
    EXPECT_NE(report.warnings[1].find("gone.png of material 'Red' is missing"), std::string::npos)
        << report.warnings[1];
    // a vt index past the pool is an error naming the face
    try {
        parse_raw_mesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/7\n", "obj", "bad.obj");
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("face 1 refers to texture coordinate 7"), std::string::npos) << e.what();
    }
}

// A material name is the rest of its line, in the MTL (newmtl) and in the OBJ (usemtl) alike,
// spaces and trailing blanks included (Blender and 3ds Max write such names); faces before the
// first usemtl get a default material of their own.
TEST(Attributes, MaterialNamesWithSpacesMatchTheirLibrary) {
    std::string dir = lodtest::temp_dir();
    std::ofstream(dir + "/s.obj")
        << "mtllib s.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\n"
           "f 1 2 3\nusemtl  Hard Shiny Plastic \t\nf 2 4 3\nusemtl Two words # note\nf 2 5 4\n";
    std::ofstream(dir + "/s.mtl") << "newmtl Two words\nKd 0 0 1\nnewmtl Hard Shiny Plastic\nKd 0 1 0\n";
    Mesh m = read_mesh(dir + "/s.obj");
    ASSERT_EQ(m.triangle_count(), 3u);
    ASSERT_EQ(m.materials.size(), 3u);
    std::vector<std::string> names;
    for (size_t t = 0; t < 3; ++t)
        names.push_back(m.materials[m.triangle_material(t)].name);
    EXPECT_EQ(names, (std::vector<std::string>{"lodlab_default", "Hard Shiny Plastic", "Two words"}));
    EXPECT_EQ(m.materials[m.triangle_material(1)].base_color[1], 1.0f);
    EXPECT_EQ(m.materials[m.triangle_material(2)].base_color[2], 1.0f);
}

TEST(Attributes, SeamVertexMovesOnlyAlongItsSeam) {
    Mesh strip = filter_mesh(parse_raw_mesh(seam_strip_obj(), "obj", "strip.obj"), "strip.obj");
    ASSERT_TRUE(strip.has_attributes());
    EXPECT_EQ(strip.vertex_count(), 15u);
    EXPECT_EQ(seam_vertex_count(strip), 3u); // the column x = 2
    // the seam's middle vertex (2, 1) is vertex 7: onto (1, 1) it would pull the right chart
    // across the seam; onto (2, 0), along the seam, both sides stay whole
    SimplifyOptions o;
    o.method = MethodDescriptor::single(Measure::DCLOD);
    EXPECT_FALSE(evaluate_collapse(strip, 7, 6, o).legal);
    EXPECT_FALSE(evaluate_collapse(strip, 7, 8, o).legal);
    EXPECT_TRUE(evaluate_collapse(strip, 7, 2, o).legal);
    // an interior vertex of the left chart moves freely inside it
    EXPECT_TRUE(evaluate_collapse(strip, 6, 5, o).legal);
    // and the geometry alone would allow the cross-seam collapse
    FilterOptions bare;
    bare.keep_attributes = false;
    Mesh plain = filter_mesh(parse_raw_mesh(seam_strip_obj(), "obj", "strip.obj"), "strip.obj", nullptr, bare);
    EXPECT_TRUE(evaluate_collapse(plain, 7, 6, o).legal);
    // run to the end: no level tears the seam
    for (Measure k : {Measure::DCLOD, Measure::PVLOD, Measure::QEM}) {
        o.method = MethodDescriptor::single(k);
        ProgressiveSequence s = build_sequence(strip, o);
        for (size_t level = 0; level <= s.collapse_count(); ++level) {
            SeamCheck c = check_level(strip, s, level);
            EXPECT_EQ(c.torn, 0u) << measure_info(k).name << " level " << level;
        }
    }
}

TEST(Attributes, SpiderLevelsKeepEveryChartWholeAndUseTheFilesOwnValues) {
    Mesh spider = read_mesh(asset("spider.obj"));
    auto charts = wedge_charts(spider);
    for (Measure k : {Measure::DCLOD, Measure::TCLOD, Measure::VolLOD, Measure::PVLOD, Measure::QEM}) {
        SimplifyOptions o;
        o.method = MethodDescriptor::single(k);
        o.fold_budget_percent = kDefaultFoldBudgetPercent;
        // among the invariants, the seam guard's vertices of one wedge (its shortcut past the
        // walk of their fans) keep that wedge at every corner
        o.check_invariants = k == Measure::DCLOD || k == Measure::QEM;
        ProgressiveSequence s = build_sequence(spider, o);
        // seams cost reach, but not much of it on this model: close to half the vertices go
        EXPECT_GT(s.collapse_count(), spider.vertex_count() * 4 / 10) << measure_info(k).name;
        std::printf("%s: %zu of %zu vertices go\n", measure_info(k).name, s.collapse_count(), spider.vertex_count());
        for (size_t level : {s.collapse_count() / 4, s.collapse_count() / 2, s.collapse_count()}) {
            SeamCheck c = check_level(spider, s, level);
            EXPECT_EQ(c.torn, 0u) << measure_info(k).name << " level " << level;
            EXPECT_EQ(c.mixed_material, 0u) << measure_info(k).name << " level " << level;
        }
        // the extracted level's wedges carry the input's values: every uv is one of the input's
        // (QEM's, which the attribute quadric sets afresh, are checked on their own below)
        Mesh level = extract_level(spider, s, s.collapse_count() / 2);
        ASSERT_TRUE(level.has_attributes());
        if (s.moves_vertices()) continue;
        std::set<std::pair<float, float>> input_uv;
        for (size_t i = 0; i < spider.wedges.count(); ++i)
            input_uv.emplace(spider.wedges.uv[2 * i], spider.wedges.uv[2 * i + 1]);
        for (size_t i = 0; i < level.wedges.count(); ++i)
            ASSERT_TRUE(input_uv.count({level.wedges.uv[2 * i], level.wedges.uv[2 * i + 1]}));
        for (size_t i = 0; i < level.indices.size(); ++i)
            ASSERT_EQ(level.wedges.vertex[level.wedges.corner[i]], level.indices[i]);
    }
}

// docs/attributes.md, the attribute quadric: QEM moves the kept vertex, and its wedges take the
// values the quadric with attributes fits there (Hoppe 1999). Against the same levels with the
// wedges' old values, the normals and texture coordinates lie closer to the original's; replay
// in either direction restores the values exactly, and the values survive a .lodseq.
TEST(Attributes, QemAttributeQuadricMovesTheValuesWithThePosition) {
    Mesh spider = read_mesh(asset("spider.obj"));
    SimplifyOptions o;
    o.method = MethodDescriptor::single(Measure::QEM);
    o.normal_weight = kDefaultNormalWeight;
    o.uv_weight = kDefaultUvWeight;
    ProgressiveSequence s = build_sequence(spider, o);
    ASSERT_TRUE(s.moves_vertices());
    ASSERT_TRUE(s.sets_values());
    EXPECT_EQ(s.value_stride, 5u); // a normal and a texture coordinate per wedge
    ProgressiveSequence stale = s; // the same collapses, the wedges keeping their old values
    stale.value_offsets.clear();
    for (size_t level : {s.collapse_count() / 2, s.collapse_count()}) {
        AttributeDeviation fitted = attribute_deviation(spider, extract_level(spider, s, level), 40000);
        AttributeDeviation kept = attribute_deviation(spider, extract_level(spider, stale, level), 40000);
        EXPECT_LT(fitted.uv_mean, 0.8 * kept.uv_mean) << level;
        EXPECT_LT(fitted.normal_mean_degrees, kept.normal_mean_degrees) << level;
        std::printf("level %zu: uv mean %.3g against %.3g kept, normals %.2f against %.2f degrees\n", level,
                    fitted.uv_mean, kept.uv_mean, fitted.normal_mean_degrees, kept.normal_mean_degrees);
        SeamCheck c = check_level(spider, s, level);
        EXPECT_EQ(c.torn, 0u);
        EXPECT_EQ(c.mixed_material, 0u);
        if (level == s.collapse_count() / 2) {
            // the fitted texture coordinates stay in their charts (the clamp to the fan)
            SeamIntegrity si = seam_integrity(spider, extract_level(spider, s, level));
            EXPECT_GT(si.located, 0u);
            EXPECT_EQ(si.unmatched, 0u);
            EXPECT_EQ(si.broken, 0u);
        }
    }
    // every normal the quadric set is a unit vector
    Mesh coarsest = extract_level(spider, s, s.collapse_count());
    for (size_t i = 0; i < coarsest.wedges.count(); ++i) {
        const float* n = &coarsest.wedges.normal[3 * i];
        ASSERT_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1.0, 1e-5);
    }
    // replay: walking anywhere and back gives what a fresh replay gives, level 0 the file's values
    Replayer walk(spider, s);
    for (size_t level : {s.collapse_count(), size_t(17), s.collapse_count() / 3, size_t(0)}) {
        walk.set_level(level);
        Replayer direct(spider, s);
        direct.set_level(level);
        ASSERT_EQ(walk.wedge_values(), direct.wedge_values()) << level;
    }
    Replayer fresh(spider, s);
    EXPECT_EQ(walk.wedge_values(), fresh.wedge_values());
    Mesh level0 = walk.mesh();
    EXPECT_EQ(corner_set(level0, 5), corner_set(spider, 5));
    // through a .lodseq, the values come back bit for bit; one set on another vertex's wedge is refused
    LodFile f;
    f.base = spider;
    f.sequences.push_back(s);
    LodFile back = decode_lodseq(encode_lodseq(f), "q.lodseq");
    ASSERT_EQ(back.sequences.size(), 1u);
    EXPECT_EQ(back.sequences[0].value_stride, s.value_stride);
    EXPECT_EQ(back.sequences[0].value_offsets, s.value_offsets);
    EXPECT_EQ(back.sequences[0].value_wedges, s.value_wedges);
    EXPECT_EQ(back.sequences[0].values_after, s.values_after);
    EXPECT_EQ(back.sequences[0].values_before, s.values_before);
    ProgressiveSequence& bad = f.sequences[0];
    uint32_t target = bad.target[0];
    bad.value_wedges[0] = bad.wedge_offsets[target + 1] % uint32_t(bad.wedge_order.size());
    try {
        decode_lodseq(encode_lodseq(f), "q.lodseq");
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("wedge of another vertex"), std::string::npos) << e.what();
    }
}

TEST(Attributes, ReplayingBackAndForthGivesTheSameWedges) {
    Mesh spider = read_mesh(asset("spider.obj"));
    SimplifyOptions o;
    o.method = MethodDescriptor::single(Measure::PVLOD);
    ProgressiveSequence s = build_sequence(spider, o);
    Replayer walk(spider, s);
    for (size_t level : {size_t(300), size_t(40), s.collapse_count(), size_t(0), size_t(123)}) {
        walk.set_level(level);
        Replayer direct(spider, s);
        direct.set_level(level);
        ASSERT_EQ(walk.wedge_indices(), direct.wedge_indices()) << level;
        for (size_t i = 0; i < 3 * size_t(walk.triangle_count()); ++i) {
            uint32_t wedge = walk.wedge_indices()[i];
            ASSERT_LT(wedge, walk.wedge_count());
            ASSERT_EQ(spider.wedges.vertex[s.wedge_order[wedge]], s.vertex_order[walk.indices()[i]]);
        }
    }
}

TEST(Attributes, ObjAndPlyWritersRoundTripTheAttributes) {
    Mesh spider = read_mesh(asset("spider.obj"));
    SimplifyOptions o;
    ProgressiveSequence s = build_sequence(spider, o);
    Mesh level = extract_level(spider, s, s.collapse_count() / 2);
    std::string dir = lodtest::temp_dir();
    EXPECT_TRUE(write_mesh(dir + "/half.obj", level).empty());
    // the MTL beside it, named after it, and the textures copied
    for (const char* f : {"half.mtl", "SpiderTex.jpg", "wal67ar_small.jpg", "drkwood2.jpg"})
        EXPECT_TRUE(std::ifstream(dir + "/" + f).good()) << f;
    FilterReport report;
    Mesh back = read_mesh(dir + "/half.obj", &report);
    EXPECT_TRUE(report.warnings.empty());
    EXPECT_EQ(back.vertex_count(), level.vertex_count());
    ASSERT_EQ(back.triangle_count(), level.triangle_count());
    ASSERT_EQ(back.materials.size(), level.materials.size());
    EXPECT_EQ(back.materials[2].base_color_texture, dir + "/SpiderTex.jpg");
    // per corner, the same position, uv and material (the writer groups triangles by material)
    EXPECT_EQ(corner_set(back, 5), corner_set(level, 5));
    // PLY: per-vertex attributes, a vertex per wedge; read back and welded, the same corners
    EXPECT_EQ(write_mesh(dir + "/half.ply", level).size(), 1u); // materials cannot go into PLY
    Mesh ply = read_mesh(dir + "/half.ply");
    ASSERT_TRUE(ply.has_attributes());
    EXPECT_EQ(ply.vertex_count(), level.vertex_count());
    EXPECT_EQ(ply.wedges.normal.size(), 3 * ply.wedges.count());
    ASSERT_EQ(ply.triangle_count(), level.triangle_count());
    for (size_t i = 0; i < ply.indices.size(); ++i) {
        uint32_t a = ply.wedges.corner[i], b = level.wedges.corner[i];
        ASSERT_EQ(ply.wedges.uv[2 * a], level.wedges.uv[2 * b]);
        ASSERT_NEAR(ply.wedges.uv[2 * a + 1], level.wedges.uv[2 * b + 1], 1e-6);
        ASSERT_EQ(ply.wedges.normal[3 * a + 2], level.wedges.normal[3 * b + 2]);
    }
    // OFF holds positions only, and says so
    std::vector<std::string> warnings = write_mesh(dir + "/half.off", level);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("positions only"), std::string::npos);
}

TEST(Attributes, PlyReadsNormalsColoursAndTextureCoordinates) {
    std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
                      "z\nproperty float nx\nproperty float ny\nproperty float nz\nproperty uchar red\nproperty "
                      "uchar green\nproperty uchar blue\nproperty float texture_u\nproperty float texture_v\n"
                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                      "0 0 0 0 0 1 255 0 0 0 0\n1 0 0 0 0 1 0 255 0 1 0\n0 1 0 0 0 1 0 0 51 0 1\n3 0 1 2\n";
    Mesh m = filter_mesh(parse_raw_mesh(ply, "ply", "c.ply"), "c.ply");
    ASSERT_TRUE(m.has_attributes());
    ASSERT_EQ(m.wedges.count(), 3u);
    EXPECT_EQ(m.wedges.normal[2], 1.0f);
    EXPECT_EQ(m.wedges.color[0], 1.0f);
    EXPECT_FLOAT_EQ(m.wedges.color[4 * 2 + 2], 0.2f);
    EXPECT_EQ(m.wedges.color[3], 1.0f); // no alpha: opaque
    EXPECT_EQ(m.wedges.uv[2], 1.0f);
    EXPECT_EQ(attribute_summary(m), "normals, uv, colours");
}

TEST(Attributes, LodseqRefusesAWedgeMapThatMixesVertices) {
    LodFile f;
    f.base = read_mesh(asset("spider.obj"), &f.filter);
    SimplifyOptions o;
    f.sequences.push_back(build_sequence(f.base, o));
    ProgressiveSequence& s = f.sequences[0];
    // a wedge that a switching corner held maps onto a wedge of a vertex other than the target
    size_t c = s.corners.size() / 2, i = 0;
    while (s.corner_offsets[i + 1] <= c)
        ++i;
    uint32_t other = s.target[i] == 0 ? 1 : 0;
    s.wedge_target[s.corner_wedges[c]] = s.wedge_offsets[other];
    try {
        decode_lodseq(encode_lodseq(f), "w.lodseq");
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("maps a wedge wrongly"), std::string::npos) << e.what();
    }
}

TEST(Attributes, GltfRoundTripsTheSpidersLookInBothEncodings) {
    Mesh spider = read_mesh(asset("spider.obj"));
    SimplifyOptions o;
    ProgressiveSequence s = build_sequence(spider, o);
    Mesh level = extract_level(spider, s, s.collapse_count() / 2);
    std::string dir = lodtest::temp_dir();
    for (const char* name : {"half.gltf", "half.glb"}) {
        SCOPED_TRACE(name);
        EXPECT_TRUE(write_mesh(dir + "/" + name, level).empty());
        FilterReport report;
        Mesh back = read_mesh(dir + "/" + name, &report);
        EXPECT_TRUE(report.warnings.empty()) << report.warnings[0];
        EXPECT_EQ(back.vertex_count(), level.vertex_count());
        ASSERT_EQ(back.triangle_count(), level.triangle_count());
        ASSERT_EQ(back.materials.size(), level.materials.size());
        EXPECT_EQ(back.materials[0].name, "Skin");
        EXPECT_EQ(corner_set(back), corner_set(level));
        // the texture: beside a .gltf, inside a .glb, byte for byte
        std::string original = read_file(asset("SpiderTex.jpg"));
        if (std::string(name) == "half.gltf") {
            EXPECT_EQ(back.materials[2].base_color_texture, dir + "/SpiderTex.jpg");
            EXPECT_EQ(read_file(dir + "/SpiderTex.jpg"), original);
            EXPECT_TRUE(std::ifstream(dir + "/half.bin").good());
        } else {
            EXPECT_TRUE(back.materials[2].base_color_texture.empty());
            EXPECT_EQ(back.materials[2].base_color_image, original);
            EXPECT_EQ(back.materials[2].base_color_image_mime, "image/jpeg");
        }
    }
    // an embedded image goes on: into a .lodseq, into a .glb again, or beside a .gltf as a file
    Mesh glb = read_mesh(dir + "/half.glb");
    LodFile f;
    f.base = glb;
    f.sequences.push_back(build_sequence(glb, o));
    LodFile g = decode_lodseq(encode_lodseq(f), "g.lodseq");
    EXPECT_EQ(g.base.materials[2].base_color_image, read_file(asset("SpiderTex.jpg")));
    EXPECT_EQ(g.base.materials[2].base_color_image_mime, "image/jpeg");
    EXPECT_TRUE(write_mesh(dir + "/again.gltf", glb).empty());
    Mesh again = read_mesh(dir + "/again.gltf");
    EXPECT_EQ(read_file(again.materials[2].base_color_texture), read_file(asset("SpiderTex.jpg")));
}

TEST(Attributes, GltfNodeTransformsStripsAndWarnings) {
    const std::string bad = std::string(LODLAB_TEST_DATA) + "/bad/";
    // KHR_mesh_quantization: 16-bit positions, the node's scale 0.001 and translation (5, 0, 0)
    FilterReport report;
    Mesh q = read_mesh(bad + "ok_gltf_quantized.gltf", &report);
    EXPECT_TRUE(report.warnings.empty()) << report.warnings[0];
    ASSERT_EQ(q.vertex_count(), 8u);
    EXPECT_FLOAT_EQ(q.positions[0], 5.0f);
    EXPECT_FLOAT_EQ(q.positions[3 * 6], 6.0f);
    EXPECT_NEAR(bounding_box_diagonal(q.positions.data(), q.vertex_count()), std::sqrt(3.0), 1e-6);
    // a strip of 8 indices is 6 triangles, all wound the same way round (+z)
    Mesh strip = read_mesh(bad + "ok_gltf_strip.gltf");
    ASSERT_EQ(strip.triangle_count(), 6u);
    for (size_t t = 0; t < 6; ++t) {
        const float* a = &strip.positions[3 * size_t(strip.indices[3 * t])];
        const float* b = &strip.positions[3 * size_t(strip.indices[3 * t + 1])];
        const float* c = &strip.positions[3 * size_t(strip.indices[3 * t + 2])];
        float z = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        EXPECT_GT(z, 0.0f) << t; // counter-clockwise seen from +z, every one
    }
    // sparse substitution lifts vertex 6 to z = 3; the line primitive is named, not read
    Mesh sparse = read_mesh(bad + "ok_gltf_sparse_and_lines.gltf", &report);
    EXPECT_FLOAT_EQ(sparse.positions[3 * 6 + 2], 3.0f);
    ASSERT_EQ(report.warnings.size(), 1u);
    EXPECT_NE(report.warnings[0].find("1 point or line primitives"), std::string::npos) << report.warnings[0];
    // a missing image: a warning, and the material keeps its colour
    std::string dir = lodtest::temp_dir();
    std::string doc = read_file(bad + "ok_gltf_cube.gltf");
    doc.insert(doc.rfind('}'),
               ", \"materials\": [{\"name\": \"Painted\", \"pbrMetallicRoughness\": {\"baseColorFactor\": "
               "[0.5, 0.25, 1, 1], \"baseColorTexture\": {\"index\": 0}}}], \"textures\": [{\"source\": "
               "0}], \"images\": [{\"uri\": \"nowhere.png\"}]");
    size_t prim = doc.find("\"indices\": 1");
    doc.insert(prim, "\"material\": 0, ");
    std::ofstream(dir + "/painted.gltf") << doc;
    Mesh painted = read_mesh(dir + "/painted.gltf", &report);
    ASSERT_EQ(painted.materials.size(), 1u);
    EXPECT_EQ(painted.materials[0].base_color[1], 0.25f);
    bool warned = false;
    for (const std::string& w : report.warnings)
        warned = warned || w.find("nowhere.png of material 'Painted' is missing") != std::string::npos;
    EXPECT_TRUE(warned) << (report.warnings.empty() ? "" : report.warnings[0]);
}

TEST(Attributes, TexturesOfTheSameNameFromTwoFoldersStayApartAndEmbeddedOnesBecomeFiles) {
    std::string dir = lodtest::temp_dir();
    ASSERT_EQ(system(("mkdir -p " + dir + "/a " + dir + "/b").c_str()), 0);
    std::ofstream(dir + "/a/tex.png") << "first image";
    std::ofstream(dir + "/b/tex.png") << "second image";
    std::ofstream(dir + "/m.mtl")
        << "newmtl A\nmap_Kd a/tex.png\nnewmtl B\nmap_Kd b/tex.png\nnewmtl C\nmap_Kd a/tex.png\n";
    std::ofstream(dir + "/m.obj") << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\nvt 0 0\nvt 1 0\nvt 0 "
                                     "1\nusemtl A\nf 1/1 2/2 3/3\nusemtl B\nf 2/2 4/1 3/3\nusemtl C\nf 2/2 5/1 4/3\n";
    Mesh m = read_mesh(dir + "/m.obj");
    ASSERT_EQ(m.materials.size(), 3u);
    ASSERT_EQ(system(("mkdir -p " + dir + "/out").c_str()), 0);
    // a file per distinct source, named apart; C shares A's
    write_mesh(dir + "/out/x.obj", m);
    EXPECT_EQ(read_file(dir + "/out/tex.png"), "first image");
    EXPECT_EQ(read_file(dir + "/out/tex_2.png"), "second image");
    Mesh back = read_mesh(dir + "/out/x.obj");
    EXPECT_EQ(back.materials[2].base_color_texture, dir + "/out/tex.png");
    write_mesh(dir + "/out/y.gltf", m);
    Mesh y = read_mesh(dir + "/out/y.gltf");
    EXPECT_EQ(read_file(y.materials[1].base_color_texture), "second image");
    EXPECT_EQ(y.materials[0].base_color_texture, y.materials[2].base_color_texture);
    // into a .glb (embedded), then out to OBJ: the embedded bytes become a file beside it
    write_mesh(dir + "/out/z.glb", m);
    Mesh z = read_mesh(dir + "/out/z.glb");
    EXPECT_EQ(z.materials[1].base_color_image, "second image");
    write_mesh(dir + "/out/w.obj", z);
    Mesh w = read_mesh(dir + "/out/w.obj");
    EXPECT_EQ(read_file(w.materials[0].base_color_texture), "first image");
    EXPECT_EQ(read_file(w.materials[1].base_color_texture), "second image");
    EXPECT_EQ(w.materials[0].base_color_texture, w.materials[2].base_color_texture);
}
