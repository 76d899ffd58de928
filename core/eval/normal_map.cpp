// lodlab core: the base's shading normals baked over its texture coordinates (normal_map.h).
#include "lodlab/normal_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lod {

namespace {

// A texel whose centre lies this close to a triangle (in texels) is within the texel's square
// of it (half the square's diagonal): the triangle passes through the texel.
constexpr double kReach = 0.7072;
// Two normals further apart than this on one texel are two charts on it (cos 10°).
const double kConflictCos = std::cos(10.0 * 3.14159265358979323846 / 180.0);

// The point of triangle q nearest p (all in texels): its barycentric weights and the distance,
// for points within kReach of it (further, only "further than kReach": infinity).
class NearestOnTriangle {
public:
    explicit NearestOnTriangle(const double (&q)[3][2]) : q_(q) {
        // each edge's line as a x + b y + c, positive inside, scaled to a distance where the
        // edge has length (a triangle of no area in texture space is only its edges)
        const double area2 = (q[1][0] - q[0][0]) * (q[2][1] - q[0][1]) - (q[1][1] - q[0][1]) * (q[2][0] - q[0][0]);
        const double sign = area2 < 0 ? -1.0 : 1.0;
        flat_ = !(std::fabs(area2) > 0);
        for (int k = 0; k < 3; ++k) {
            const double* u = q[(k + 1) % 3];
            const double* v = q[(k + 2) % 3];
            // edge k is opposite corner k: from u to v
            double a = -(v[1] - u[1]) * sign, b = (v[0] - u[0]) * sign;
            const double len = std::sqrt(a * a + b * b);
            if (len > 0) {
                a /= len;
                b /= len;
            }
            len_[k] = len;
            a_[k] = a;
            b_[k] = b;
            c_[k] = -(a * u[0] + b * u[1]);
        }
        area2_ = std::fabs(area2);
    }

    double operator()(const double p[2], double b[3]) const {
        double e[3];
        for (int k = 0; k < 3; ++k) {
            e[k] = a_[k] * p[0] + b_[k] * p[1] + c_[k];
            if (!flat_ && e[k] < -kReach) return INFINITY; // beyond that edge's line: too far
        }
        if (!flat_ && e[0] >= 0 && e[1] >= 0 && e[2] >= 0) {
            // inside: the barycentric weight of corner k is its sub-triangle's share of the area
            for (int k = 0; k < 3; ++k)
                b[k] = e[k] * len_[k] / area2_;
            const double sum = b[0] + b[1] + b[2];
            for (int k = 0; k < 3; ++k)
                b[k] /= sum;
            return 0;
        }
        double best = INFINITY;
        for (int k = 0; k < 3; ++k) {
            const double* a = q_[k];
            const double* c = q_[(k + 1) % 3];
            const double d0[2] = {c[0] - a[0], c[1] - a[1]};
            const double len2 = d0[0] * d0[0] + d0[1] * d0[1];
            double t = len2 > 0 ? ((p[0] - a[0]) * d0[0] + (p[1] - a[1]) * d0[1]) / len2 : 0.0;
            t = std::clamp(t, 0.0, 1.0);
            const double dx = a[0] + t * d0[0] - p[0], dy = a[1] + t * d0[1] - p[1];
            const double d = std::sqrt(dx * dx + dy * dy);
            if (d < best) {
                best = d;
                b[k] = 1 - t;
                b[(k + 1) % 3] = t;
                b[(k + 2) % 3] = 0;
            }
        }
        return best;
    }

private:
    const double (&q_)[3][2];
    double a_[3], b_[3], c_[3], len_[3], area2_ = 0; // len_: each edge's length
    bool flat_ = false;
};

int wrap(long long x, int size) {
    long long m = x % size;
    return int(m < 0 ? m + size : m);
}

// One layer's texels while it is baked.
struct Scratch {
    std::vector<float> normal;    // 3 a texel
    std::vector<float> distance;  // to the nearest triangle written (infinity: none)
    std::vector<uint32_t> owner;  // that triangle
    std::vector<char> conflicted; // two charts hold the texel
};

} // namespace

bool NormalMap::normal_at(int layer, int x, int y, float n[3]) const {
    if (layer < 0 || size_t(layer) >= layers.size() || x < 0 || y < 0 || x >= size || y >= size) return false;
    const unsigned char* t = &layers[size_t(layer)][4 * (size_t(y) * size_t(size) + size_t(x))];
    if (t[3] == 0) return false;
    double len = 0;
    for (int k = 0; k < 3; ++k) {
        n[k] = float(t[k]) / 127.5f - 1.0f;
        len += double(n[k]) * n[k];
    }
    len = std::sqrt(len);
    if (!(len > 0)) return false;
    for (int k = 0; k < 3; ++k)
        n[k] = float(n[k] / len);
    return true;
}

NormalMap bake_normal_map(const Mesh& base, const NormalMapOptions& options) {
    NormalMap map;
    const Wedges& w = base.wedges;
    const size_t nt = base.triangle_count();
    if (w.uv.empty() || nt == 0) return map;
    const int size = std::clamp(options.size, 1, 4096);
    const int padding = std::clamp(options.padding, 0, 64);
    const size_t texels = size_t(size) * size_t(size);
    map.size = size;
    const size_t nm = std::max<size_t>(1, base.materials.size());
    map.layer_of_material.assign(nm, -1);
    // the triangles of each layer, in file order
    std::vector<std::vector<uint32_t>> of_layer;
    for (size_t t = 0; t < nt; ++t) {
        uint32_t m = std::min<uint32_t>(base.triangle_material(t), uint32_t(nm - 1));
        if (map.layer_of_material[m] < 0) {
            map.layer_of_material[m] = int(of_layer.size());
            of_layer.emplace_back();
        }
        of_layer[size_t(map.layer_of_material[m])].push_back(uint32_t(t));
    }
    // the shading normal at each corner: the file's, else the smooth vertex normal
    const std::vector<float> smooth = w.normal.empty() ? smooth_vertex_normals(base) : std::vector<float>();
    auto corner_normal = [&](size_t corner) -> const float* {
        return w.normal.empty() ? &smooth[3 * size_t(base.indices[corner])] : &w.normal[3 * size_t(w.corner[corner])];
    };

    Scratch s;
    map.layers.resize(of_layer.size());
    for (size_t layer = 0; layer < of_layer.size(); ++layer) {
        s.normal.assign(3 * texels, 0.0f);
        s.distance.assign(texels, std::numeric_limits<float>::infinity());
        s.owner.assign(texels, 0);
        s.conflicted.assign(texels, 0);
        for (uint32_t t : of_layer[layer]) {
            double q[3][2];
            const float* n[3];
            double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
            bool finite = true;
            for (int c = 0; c < 3; ++c) {
                const size_t corner = 3 * size_t(t) + size_t(c);
                const float* uv = &w.uv[2 * size_t(w.corner[corner])];
                for (int k = 0; k < 2; ++k) {
                    // texel centres on the integers
                    q[c][k] = double(uv[k]) * size - 0.5;
                    finite &= std::fabs(q[c][k]) < 1e12; // (false for NaN) texels a long long holds
                    lo[k] = std::min(lo[k], q[c][k]);
                    hi[k] = std::max(hi[k], q[c][k]);
                }
                n[c] = corner_normal(corner);
            }
            if (!finite) continue;
            // a triangle wider than the map covers each texel once (more would only repeat)
            const long long x0 = (long long)std::floor(lo[0] - kReach), y0 = (long long)std::floor(lo[1] - kReach);
            const long long x1 = std::min((long long)std::ceil(hi[0] + kReach), x0 + size);
            const long long y1 = std::min((long long)std::ceil(hi[1] + kReach), y0 + size);
            const NearestOnTriangle nearest(q);
            for (long long y = y0; y <= y1; ++y)
                for (long long x = x0; x <= x1; ++x) {
                    const double p[2] = {double(x), double(y)};
                    double b[3];
                    const double d = nearest(p, b);
                    if (!(d <= kReach)) continue;
                    double v[3];
                    for (int k = 0; k < 3; ++k)
                        v[k] = b[0] * n[0][k] + b[1] * n[1][k] + b[2] * n[2][k];
                    const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                    if (!(len > 0)) continue;
                    const size_t i = size_t(wrap(y, size)) * size_t(size) + size_t(wrap(x, size));
                    float* here = &s.normal[3 * i];
                    if (d == 0 && s.distance[i] == 0 && s.owner[i] != t &&
                        (v[0] * here[0] + v[1] * here[1] + v[2] * here[2]) / len < kConflictCos)
                        s.conflicted[i] = 1;
                    if (float(d) <= s.distance[i]) {
                        s.distance[i] = float(d);
                        s.owner[i] = t;
                        for (int k = 0; k < 3; ++k)
                            here[k] = float(v[k] / len);
                    }
                }
        }
        // the charts' padding: each round, an empty texel next to a written one takes the mean
        // of its written neighbours (wrapped, as the texture repeats)
        // (a texel two charts hold is left off the map, and no padding fills it)
        std::vector<char> written(texels);
        for (size_t i = 0; i < texels; ++i) {
            written[i] = std::isfinite(s.distance[i]) && !s.conflicted[i] ? 1 : 0;
            map.covered_texels += s.distance[i] == 0;
            map.conflicting_texels += size_t(s.conflicted[i]);
        }
        for (int round = 0; round < padding; ++round) {
            std::vector<char> next = written;
            for (int y = 0; y < size; ++y)
                for (int x = 0; x < size; ++x) {
                    const size_t i = size_t(y) * size_t(size) + size_t(x);
                    if (written[i] || s.conflicted[i]) continue;
                    double v[3] = {0, 0, 0};
                    bool any = false;
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dx = -1; dx <= 1; ++dx) {
                            const size_t j = size_t(wrap(y + dy, size)) * size_t(size) + size_t(wrap(x + dx, size));
                            if (!written[j]) continue;
                            any = true;
                            for (int k = 0; k < 3; ++k)
                                v[k] += s.normal[3 * j + size_t(k)];
                        }
                    const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                    if (!any || !(len > 0)) continue;
                    for (int k = 0; k < 3; ++k)
                        s.normal[3 * i + size_t(k)] = float(v[k] / len);
                    next[i] = 1;
                }
            written.swap(next);
        }
        std::vector<unsigned char>& out = map.layers[layer];
        out.assign(4 * texels, 0);
        for (size_t i = 0; i < texels; ++i) {
            if (!written[i]) continue;
            for (int k = 0; k < 3; ++k)
                out[4 * i + size_t(k)] =
                    (unsigned char)std::lround(std::clamp((s.normal[3 * i + size_t(k)] + 1.0f) * 127.5f, 0.0f, 255.0f));
            out[4 * i + 3] = 255;
        }
    }
    return map;
}

} // namespace lod
