// The baked normal map (lodlab/normal_map.h): the base's shading normals over its texture
// coordinates, one object-space map for every level.
#include "lodlab/io.h"
#include "lodlab/normal_map.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace lod;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A bumpy sheet over [0, 1]², z = 0.2 sin(3x) cos(2y), whose texture coordinates are (x, y)
// scaled into [lo, lo + span] and whose wedge normals are the height field's analytic normals.
Mesh textured_sheet(int n, double lo = 0.0, double span = 1.0) {
    return lodtest::textured_height_field(n, 0.2, 3, 2, lo, span);
}

double angle_degrees(const float a[3], const double b[3]) {
    const double blen = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    const double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    const double sine = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) / blen;
    const double cosine = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / blen;
    return std::atan2(sine, cosine) * 180.0 / kPi;
}

// The normal the sheet's triangles interpolate at texture coordinate (u, v), found by brute force.
bool sheet_normal_at(const Mesh& m, double u, double v, double out[3]) {
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        const float* q[3];
        for (int c = 0; c < 3; ++c)
            q[c] = &m.wedges.uv[2 * size_t(m.wedges.corner[3 * t + size_t(c)])];
        const double e1[2] = {q[1][0] - q[0][0], q[1][1] - q[0][1]}, e2[2] = {q[2][0] - q[0][0], q[2][1] - q[0][1]};
        const double d[2] = {u - q[0][0], v - q[0][1]};
        const double det = e1[0] * e2[1] - e1[1] * e2[0];
        const double b1 = (d[0] * e2[1] - d[1] * e2[0]) / det, b2 = (e1[0] * d[1] - e1[1] * d[0]) / det;
        if (b1 < -1e-9 || b2 < -1e-9 || b1 + b2 > 1 + 1e-9) continue;
        const double b[3] = {1 - b1 - b2, b1, b2};
        for (int k = 0; k < 3; ++k) {
            out[k] = 0;
            for (int c = 0; c < 3; ++c)
                out[k] += b[c] * m.wedges.normal[3 * size_t(m.wedges.corner[3 * t + size_t(c)]) + size_t(k)];
        }
        return true;
    }
    return false;
}

} // namespace

// Every texel of the chart holds the normal the surface interpolates at the texel's centre, to
// the 8-bit encoding's precision; texels off the chart are empty beyond the padding; one chart
// conflicts nowhere.
TEST(NormalMap, EachTexelHoldsTheSurfaceNormalAtItsTextureCoordinate) {
    const Mesh sheet = textured_sheet(16, 0.25, 0.5); // the chart covers the middle quarter
    NormalMapOptions o;
    o.size = 64;
    o.padding = 2;
    const NormalMap map = bake_normal_map(sheet, o);
    ASSERT_EQ(map.size, 64);
    ASSERT_EQ(map.layers.size(), 1u);
    ASSERT_EQ(map.layer_of_material, std::vector<int>{0});
    EXPECT_EQ(map.covered_texels, 32u * 32u); // centres 16.5 .. 47.5 of the texels 16 .. 47
    EXPECT_EQ(map.conflicting_texels, 0u);
    double worst = 0;
    for (int y = 16; y < 48; ++y)
        for (int x = 16; x < 48; ++x) {
            float n[3];
            ASSERT_TRUE(map.normal_at(0, x, y, n)) << x << " " << y;
            double want[3];
            ASSERT_TRUE(sheet_normal_at(sheet, (x + 0.5) / 64, (y + 0.5) / 64, want));
            worst = std::max(worst, angle_degrees(n, want));
        }
    EXPECT_LT(worst, 0.6); // 8 bits a component: half a step is 0.22°
    EXPECT_GT(worst, 0.0);
    // texel 15, whose square the chart's edge touches, takes the border's nearest normal, and
    // the padding two texels more; beyond, nothing
    float n[3], border[3];
    ASSERT_TRUE(map.normal_at(0, 16, 30, border));
    for (int x = 13; x <= 15; ++x) {
        ASSERT_TRUE(map.normal_at(0, x, 30, n)) << x;
        EXPECT_LT(std::fabs(n[0] - border[0]) + std::fabs(n[1] - border[1]) + std::fabs(n[2] - border[2]), 0.05);
    }
    EXPECT_FALSE(map.normal_at(0, 12, 30, n));
    EXPECT_FALSE(map.normal_at(0, 30, 5, n));
    EXPECT_FALSE(map.normal_at(0, 64, 0, n));
    EXPECT_FALSE(map.normal_at(1, 30, 30, n));
    // premultiplied: an empty texel is all zero
    EXPECT_EQ(map.layers[0][4 * (5 * 64 + 30) + 0], 0);
}

// A texture that repeats: coordinates beyond [0, 1) wrap onto the map as the sampler wraps them.
TEST(NormalMap, CoordinatesWrapAsARepeatingTexture) {
    NormalMapOptions o;
    o.size = 32;
    o.padding = 0;
    const NormalMap inside = bake_normal_map(textured_sheet(8, 0.0, 1.0), o);
    const NormalMap shifted = bake_normal_map(textured_sheet(8, 3.0, 1.0), o);
    const NormalMap negative = bake_normal_map(textured_sheet(8, -2.0, 1.0), o);
    EXPECT_EQ(inside.covered_texels, 32u * 32u);
    EXPECT_EQ(shifted.layers, inside.layers);
    EXPECT_EQ(negative.layers, inside.layers);
    EXPECT_EQ(shifted.conflicting_texels, 0u);
    // twice over the map: each texel is held twice, by points whose normals differ
    const NormalMap twice = bake_normal_map(textured_sheet(8, 0.0, 2.0), o);
    EXPECT_GT(twice.conflicting_texels, twice.covered_texels / 4);
}

// A mirrored chart (the sheet's far half reuses the near half's texture coordinates, mirrored)
// puts two normals on one texel: counted, not hidden.
TEST(NormalMap, MirroredChartsAreCounted) {
    Mesh sheet = textured_sheet(16);
    for (size_t w = 0; w < sheet.wedges.count(); ++w)
        if (sheet.wedges.uv[2 * w] > 0.5f) sheet.wedges.uv[2 * w] = 1.0f - sheet.wedges.uv[2 * w];
    NormalMapOptions o;
    o.size = 64;
    const NormalMap map = bake_normal_map(sheet, o);
    EXPECT_GT(map.conflicting_texels, map.covered_texels / 2);
    EXPECT_EQ(bake_normal_map(textured_sheet(16), o).conflicting_texels, 0u);
}

// One layer per material that has triangles; a mesh without normals bakes its smooth vertex
// normals; a mesh without texture coordinates bakes nothing.
TEST(NormalMap, LayersPerMaterialAndSmoothNormalsWithoutFileNormals) {
    Mesh sheet = textured_sheet(8);
    sheet.materials.resize(3);
    sheet.wedges.material.assign(sheet.wedges.count(), 2);
    for (size_t t = 0; t < sheet.triangle_count() / 2; ++t)
        for (int c = 0; c < 3; ++c)
            sheet.wedges.material[sheet.wedges.corner[3 * t + size_t(c)]] = 0;
    // (the wedges are shared, so some of the first half's corners went to material 0 and the
    // triangle's material is its first corner's)
    NormalMapOptions o;
    o.size = 32;
    NormalMap map = bake_normal_map(sheet, o);
    EXPECT_EQ(map.layers.size(), 2u);
    EXPECT_GE(map.layer_of_material[0], 0);
    EXPECT_EQ(map.layer_of_material[1], -1);
    EXPECT_GE(map.layer_of_material[2], 0);

    Mesh bare = textured_sheet(8);
    bare.wedges.normal.clear();
    const NormalMap smooth = bake_normal_map(bare, o);
    const std::vector<double> area = area_weighted_normals(bare);
    // at the texel over vertex (4, 4) of the 8 x 8 grid: its smooth normal
    float n[3];
    ASSERT_TRUE(smooth.normal_at(0, 16, 16, n));
    const size_t v = 4 * 9 + 4;
    const double want[3] = {area[3 * v], area[3 * v + 1], area[3 * v + 2]};
    EXPECT_LT(angle_degrees(n, want), 2.0); // the texel centre is half a texel off the vertex

    EXPECT_TRUE(bake_normal_map(lodtest::grid(4), o).empty());
}

// Hostile coordinates (NaN, infinite, 1e30, a triangle spanning the map many times) neither
// hang nor write outside the map; a size out of range is clamped.
TEST(NormalMap, HostileCoordinatesAreSafe) {
    Mesh sheet = textured_sheet(4);
    sheet.wedges.uv[0] = NAN;
    sheet.wedges.uv[3] = INFINITY;
    sheet.wedges.uv[6] = 1e30f;
    sheet.wedges.uv[9] = -1e30f;
    sheet.wedges.uv[12] = 1e6f;
    NormalMapOptions o;
    o.size = 16;
    const NormalMap map = bake_normal_map(sheet, o);
    ASSERT_EQ(map.layers.size(), 1u);
    EXPECT_EQ(map.layers[0].size(), 4u * 16u * 16u);
    o.size = -5;
    EXPECT_EQ(bake_normal_map(sheet, o).size, 1);
}

// The spider of assimp's test models: its four textured materials bake four layers, and its
// charts overlap on few texels (the file's own parameterisation).
TEST(NormalMap, TheSpiderBakesOneLayerAMaterial) {
    const Mesh spider = read_mesh(lodtest::asset("spider.obj"));
    NormalMapOptions o;
    o.size = 256;
    const NormalMap map = bake_normal_map(spider, o);
    size_t used = 0;
    for (int l : map.layer_of_material)
        used += l >= 0;
    EXPECT_EQ(used, map.layers.size());
    EXPECT_GE(map.layers.size(), 2u);
    EXPECT_GT(map.covered_texels, 10000u);
}
