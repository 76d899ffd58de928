// Per-vertex deviation of a level from its original (lodlab/metro.h): the forward distance at
// the original's vertices, carried to the corners of the level triangle closest to each, and
// each level vertex's own distance to the original.
#include "eval/surface_point.h"
#include "eval/uv_locator.h"
#include "io/formats.h"
#include "lodlab/metro.h"
#include "util/hash.h"
#include "util/planar.h"
#include "util/random.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <numeric>
#include <unordered_map>
#include <vector>

namespace lod {

std::vector<float> vertex_deviation(const Mesh& original, const ClosestPointTree& original_tree, const Mesh& level) {
    std::vector<float> out(level.vertex_count(), 0.0f);
    if (level.triangle_count() == 0) return out;
    // (a) each used level vertex against the original surface
    std::vector<char> used(level.vertex_count(), 0);
    for (uint32_t v : level.indices)
        used[v] = 1;
    uint32_t hint = UINT32_MAX;
    for (size_t v = 0; v < level.vertex_count(); ++v) {
        if (!used[v]) continue;
        const double p[3] = {level.positions[3 * v], level.positions[3 * v + 1], level.positions[3 * v + 2]};
        out[v] = float(std::sqrt(original_tree.squared_distance(p, &hint)));
    }
    // (b) each original vertex against the level surface, given to the closest triangle's corners
    ClosestPointTree level_tree(level);
    std::vector<char> original_used(original.vertex_count(), 0);
    for (uint32_t v : original.indices)
        original_used[v] = 1;
    hint = UINT32_MAX;
    for (size_t v = 0; v < original.vertex_count(); ++v) {
        if (!original_used[v]) continue;
        const double p[3] = {original.positions[3 * v], original.positions[3 * v + 1], original.positions[3 * v + 2]};
        float d = float(std::sqrt(level_tree.squared_distance(p, &hint)));
        const uint32_t* corner = &level.indices[3 * size_t(level_tree.triangle_of(hint))];
        for (int k = 0; k < 3; ++k)
            out[corner[k]] = std::max(out[corner[k]], d);
    }
    return out;
}

namespace {

std::array<double, 2> uv_at(const Mesh& m, size_t t, const std::array<double, 3>& b) {
    std::array<double, 2> uv{0, 0};
    for (int k = 0; k < 3; ++k) {
        const float* w = &m.wedges.uv[2 * size_t(m.wedges.corner[3 * t + size_t(k)])];
        uv[0] += b[size_t(k)] * w[0];
        uv[1] += b[size_t(k)] * w[1];
    }
    return uv;
}

// Mean, 95th percentile and max of `x` (reordered).
void summarize(std::vector<double>& x, double* mean, double* p95, double* max) {
    if (x.empty()) return;
    double sum = 0;
    for (double v : x)
        sum += v;
    *mean = sum / double(x.size());
    size_t k = std::min(x.size() - 1, size_t(0.95 * double(x.size())));
    std::nth_element(x.begin(), x.begin() + long(k), x.end());
    *p95 = x[k];
    *max = *std::max_element(x.begin(), x.end());
}

// What a material's texture coordinates index: a hash of its base-colour image's bytes (an
// embedded image's, or the file's), of its path when the file cannot be read, and 0 untextured.
// Two tools may renumber, merge or move a file's materials and images; the same image is what
// makes texture coordinates comparable.
std::vector<uint64_t> texture_keys(const Mesh& m) {
    std::vector<uint64_t> keys;
    auto fnv = [](const std::string& bytes) { return detail::fnv1a(bytes.data(), bytes.size()) | 1; }; // never 0
    for (const Material& x : m.materials) {
        std::string bytes;
        if (!x.base_color_image.empty())
            keys.push_back(fnv(x.base_color_image));
        else if (x.base_color_texture.empty())
            keys.push_back(0);
        else if (detail::read_regular_file(x.base_color_texture, size_t(1) << 30, &bytes))
            keys.push_back(fnv(bytes));
        else
            keys.push_back(fnv("path:" + x.base_color_texture));
    }
    return keys;
}

} // namespace

AttributeDeviation attribute_deviation(const Mesh& original, const Mesh& level, size_t samples, uint64_t seed) {
    AttributeDeviation out;
    if (original.triangle_count() == 0 || level.triangle_count() == 0 || samples == 0) return out;
    const bool shading = !original.wedges.normal.empty() && !level.wedges.normal.empty();
    const bool uv = !original.wedges.uv.empty() && !level.wedges.uv.empty();
    out.shading_normals = shading;
    // area-uniform samples: a triangle by its share of the area, then a point in it
    std::vector<double> cdf(original.triangle_count());
    double area = 0;
    for (size_t t = 0; t < original.triangle_count(); ++t) {
        std::array<double, 3> n = detail::triangle_cross(original, t);
        area += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        cdf[t] = area;
    }
    if (!(area > 0)) return out;
    ClosestPointTree tree(level);
    detail::Random rng{seed};
    std::vector<double> angles, uvs;
    angles.reserve(samples);
    uint32_t hint = UINT32_MAX;
    // Texture coordinates are compared where both triangles show the same image: where no
    // texture is shown they show nothing, and a tool may renumber or merge untextured materials.
    // When neither mesh shows any texture, where the two have the same material index.
    const std::vector<uint64_t> key_o = texture_keys(original), key_l = texture_keys(level);
    const bool textured = std::any_of(key_o.begin(), key_o.end(), [](uint64_t k) { return k != 0; }) ||
                          std::any_of(key_l.begin(), key_l.end(), [](uint64_t k) { return k != 0; });
    auto comparable = [&](size_t t, size_t lt) {
        uint32_t a = original.triangle_material(t), b = level.triangle_material(lt);
        if (!textured) return a == b;
        uint64_t ka = a < key_o.size() ? key_o[a] : 0, kb = b < key_l.size() ? key_l[b] : 0;
        return ka != 0 && ka == kb;
    };
    for (size_t i = 0; i < samples; ++i) {
        size_t t = size_t(std::lower_bound(cdf.begin(), cdf.end(), rng.next() * area) - cdf.begin());
        t = std::min(t, original.triangle_count() - 1);
        double r1 = std::sqrt(rng.next()), r2 = rng.next();
        std::array<double, 3> b = {1 - r1, r1 * (1 - r2), r1 * r2};
        double p[3] = {0, 0, 0};
        for (int k = 0; k < 3; ++k)
            for (int q = 0; q < 3; ++q)
                p[q] += b[size_t(k)] * original.positions[3 * size_t(original.indices[3 * t + size_t(k)]) + size_t(q)];
        tree.squared_distance(p, &hint);
        size_t lt = tree.triangle_of(hint);
        std::array<double, 3> lb = detail::closest_weights(level, lt, p);
        std::array<double, 3> no = detail::shading_normal_at(original, t, b, shading),
                              nl = detail::shading_normal_at(level, lt, lb, shading);
        double cosine = std::clamp(no[0] * nl[0] + no[1] * nl[1] + no[2] * nl[2], -1.0, 1.0);
        angles.push_back(std::acos(cosine) * 180.0 / 3.14159265358979323846);
        if (uv && comparable(t, lt)) {
            std::array<double, 2> uo = uv_at(original, t, b), ul = uv_at(level, lt, lb);
            uvs.push_back(std::hypot(uo[0] - ul[0], uo[1] - ul[1]));
        }
    }
    out.samples = angles.size();
    summarize(angles, &out.normal_mean_degrees, &out.normal_p95_degrees, &out.normal_max_degrees);
    out.uv_samples = uvs.size();
    summarize(uvs, &out.uv_mean, &out.uv_p95, &out.uv_max);
    return out;
}

namespace {

uint32_t bits_of(float f) {
    if (f == 0.0f) f = 0.0f; // -0 and +0 alike
    uint32_t b;
    std::memcpy(&b, &f, 4);
    return b;
}

// A corner as the seam check compares it: position and texture coordinate, bit for bit.
struct CornerKey {
    uint32_t b[5];
    bool operator==(const CornerKey& o) const { return std::memcmp(b, o.b, sizeof b) == 0; }
};
struct CornerHash {
    size_t operator()(const CornerKey& k) const {
        uint64_t h = 1469598103934665603ull;
        for (uint32_t x : k.b)
            h = (h ^ x) * 1099511628211ull;
        return size_t(h ^ (h >> 31));
    }
};

CornerKey corner_key(const Mesh& m, size_t corner) {
    uint32_t w = m.wedges.corner[corner];
    const float* p = &m.positions[3 * size_t(m.wedges.vertex[w])];
    const float* uv = &m.wedges.uv[2 * size_t(w)];
    return {{bits_of(p[0]), bits_of(p[1]), bits_of(p[2]), bits_of(uv[0]), bits_of(uv[1])}};
}

uint32_t find_root(std::vector<uint32_t>& parent, uint32_t x) {
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}

} // namespace

SeamIntegrity seam_integrity(const Mesh& original, const Mesh& level) {
    SeamIntegrity out;
    if (original.wedges.uv.empty() || level.wedges.uv.empty()) return out;
    // the original's charts: triangles joined across an edge whose ends match on both sides
    const size_t nt = original.triangle_count();
    std::vector<uint32_t> parent(nt);
    std::iota(parent.begin(), parent.end(), 0u);
    struct EdgeKey {
        CornerKey a, b;
        bool operator==(const EdgeKey& o) const { return a == o.a && b == o.b; }
    };
    struct EdgeHash {
        size_t operator()(const EdgeKey& k) const { return CornerHash()(k.a) * 31 + CornerHash()(k.b); }
    };
    std::unordered_map<EdgeKey, uint32_t, EdgeHash> first;
    first.reserve(3 * nt);
    for (size_t t = 0; t < nt; ++t)
        for (int i = 0; i < 3; ++i) {
            CornerKey a = corner_key(original, 3 * t + size_t(i)),
                      b = corner_key(original, 3 * t + size_t((i + 1) % 3));
            if (std::memcmp(a.b, b.b, sizeof a.b) > 0) std::swap(a, b);
            auto [it, fresh] = first.emplace(EdgeKey{a, b}, uint32_t(t));
            if (!fresh) parent[find_root(parent, uint32_t(t))] = find_root(parent, it->second);
        }
    // each corner of the original: the charts it lies in
    std::unordered_map<CornerKey, std::vector<uint32_t>, CornerHash> charts;
    for (size_t t = 0; t < nt; ++t) {
        uint32_t root = find_root(parent, uint32_t(t));
        if (root == t) ++out.charts;
        for (int i = 0; i < 3; ++i) {
            std::vector<uint32_t>& c = charts[corner_key(original, 3 * t + size_t(i))];
            if (std::find(c.begin(), c.end(), root) == c.end()) c.push_back(root);
        }
    }
    // by texture coordinate alone, for a level whose positions moved (QEM's placement)
    std::unordered_map<CornerKey, std::vector<uint32_t>, CornerHash> by_uv;
    for (const auto& [key, list] : charts) {
        std::vector<uint32_t>& c = by_uv[CornerKey{{0, 0, 0, key.b[3], key.b[4]}}];
        for (uint32_t x : list)
            if (std::find(c.begin(), c.end(), x) == c.end()) c.push_back(x);
    }
    // by where the texture coordinate lies in the original's charts, for a level that fitted new
    // ones (built, with each triangle's chart, on the first such corner)
    std::vector<uint32_t> chart_of;
    std::unique_ptr<detail::UvLocator> locator;
    std::vector<uint32_t> located[3];
    for (size_t t = 0; t < level.triangle_count(); ++t) {
        const std::vector<uint32_t>* c[3];
        bool matched = true, uv_only = false, by_location = false;
        for (int i = 0; i < 3 && matched; ++i) {
            CornerKey key = corner_key(level, 3 * t + size_t(i));
            auto it = charts.find(key);
            if (it != charts.end()) {
                c[i] = &it->second;
                continue;
            }
            auto jt = by_uv.find(CornerKey{{0, 0, 0, key.b[3], key.b[4]}});
            if (jt != by_uv.end()) {
                c[i] = &jt->second;
                uv_only = true;
                continue;
            }
            if (!locator) {
                chart_of.resize(nt);
                for (size_t x = 0; x < nt; ++x)
                    chart_of[x] = find_root(parent, uint32_t(x));
                locator = std::make_unique<detail::UvLocator>(original);
            }
            // the charts whose triangles hold it (within a hundredth of the triangle)
            const float* uv = &level.wedges.uv[2 * size_t(level.wedges.corner[3 * t + size_t(i)])];
            const double at[2] = {uv[0], uv[1]};
            located[i].clear();
            locator->triangles_at(at, 0.01, [&](uint32_t x, const std::array<double, 3>&) {
                uint32_t chart = chart_of[x];
                if (std::find(located[i].begin(), located[i].end(), chart) == located[i].end())
                    located[i].push_back(chart);
            });
            if (located[i].empty()) {
                matched = false;
            } else {
                c[i] = &located[i];
                by_location = true;
            }
        }
        if (!matched) {
            ++out.unmatched;
            continue;
        }
        if (by_location)
            ++out.located;
        else if (uv_only)
            ++out.matched_by_uv;
        ++out.checked;
        bool shared = false;
        for (uint32_t x : *c[0])
            if (std::find(c[1]->begin(), c[1]->end(), x) != c[1]->end() &&
                std::find(c[2]->begin(), c[2]->end(), x) != c[2]->end())
                shared = true;
        if (!shared) ++out.broken;
    }
    return out;
}

} // namespace lod
