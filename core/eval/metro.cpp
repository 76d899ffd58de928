// lodlab core: Metro-style sampled surface distance (Cignoni et al. 1998), see metro.h.
#include "lodlab/metro.h"
#include "lodlab/closest_point.h"
#include "util/random.h"
#include "util/vec3.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lod {

namespace {

using detail::Random;
using detail::Vec3;

Vec3 vertex(const Mesh& m, uint32_t i) {
    return {m.positions[3 * size_t(i)], m.positions[3 * size_t(i) + 1], m.positions[3 * size_t(i) + 2]};
}

// Spreads `total` samples over items in proportion to weight[i] by systematic sampling: the
// cumulative weight scaled to `total`, floored at each item's end. Deterministic, and every
// item gets floor or ceil of its share.
template <class Fn> void distribute(const std::vector<double>& weight, size_t total, Fn&& emit) {
    double sum = 0;
    for (double w : weight)
        sum += w;
    if (!(sum > 0) || total == 0) return;
    double scale = double(total) / sum, acc = 0;
    size_t given = 0;
    for (size_t i = 0; i < weight.size(); ++i) {
        acc += weight[i] * scale;
        size_t upto = std::min(total, size_t(acc + 0.5));
        if (i + 1 == weight.size()) upto = total;
        if (upto > given) emit(i, upto - given);
        given = std::max(given, upto);
    }
}

} // namespace

// ===========================================================================================
// Sampling
// ===========================================================================================

double sample_surface(const Mesh& from, size_t face_samples, uint64_t seed, const SampleVisitor& visit) {
    size_t nt = from.triangle_count();
    Random rng{seed};

    // Vertex samples: every vertex used by a triangle.
    std::vector<uint8_t> used(from.vertex_count(), 0);
    for (uint32_t i : from.indices)
        used[i] = 1;
    for (uint32_t v = 0; v < from.vertex_count(); ++v)
        if (used[v]) {
            Vec3 p = vertex(from, v);
            double q[3] = {p.x, p.y, p.z};
            visit(q, SampleKind::Vertex, nullptr);
        }

    // Edge samples: each undirected edge once, equally spaced points strictly inside it, as
    // many as its share of the total length.
    std::vector<std::pair<uint32_t, uint32_t>> edges = sorted_edges(from);
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    std::vector<double> weight(edges.size());
    for (size_t e = 0; e < edges.size(); ++e) {
        Vec3 d = vertex(from, edges[e].second) - vertex(from, edges[e].first);
        weight[e] = std::sqrt(dot(d, d));
    }
    distribute(weight, face_samples / 4, [&](size_t e, size_t n) {
        Vec3 a = vertex(from, edges[e].first), b = vertex(from, edges[e].second);
        for (size_t i = 0; i < n; ++i) {
            Vec3 p = lerp(a, b, (double(i) + 0.5) / double(n));
            double q[3] = {p.x, p.y, p.z};
            visit(q, SampleKind::Edge, nullptr);
        }
    });

    // Face samples: area-proportional counts, uniform points inside each triangle
    // (Turk 1990 / Osada et al. 2002: p = (1 - sqrt r1) a + sqrt r1 (1 - r2) b + sqrt r1 r2 c).
    weight.assign(nt, 0);
    double area = 0;
    for (size_t t = 0; t < nt; ++t) {
        Vec3 a = vertex(from, from.indices[3 * t]), b = vertex(from, from.indices[3 * t + 1]),
             c = vertex(from, from.indices[3 * t + 2]);
        Vec3 n = cross(b - a, c - a);
        weight[t] = 0.5 * std::sqrt(dot(n, n));
        area += weight[t];
    }
    distribute(weight, face_samples, [&](size_t t, size_t n) {
        Vec3 a = vertex(from, from.indices[3 * t]), b = vertex(from, from.indices[3 * t + 1]),
             c = vertex(from, from.indices[3 * t + 2]);
        Vec3 face = cross(b - a, c - a);
        double normal[3] = {face.x, face.y, face.z};
        for (size_t i = 0; i < n; ++i) {
            double r1 = std::sqrt(rng.next()), r2 = rng.next();
            double wa = 1 - r1, wb = r1 * (1 - r2), wc = r1 * r2;
            double q[3] = {wa * a.x + wb * b.x + wc * c.x, wa * a.y + wb * b.y + wc * c.y,
                           wa * a.z + wb * b.z + wc * c.z};
            visit(q, SampleKind::Face, normal);
        }
    });
    return area;
}

MetroDirection metro_direction(const Mesh& from, const ClosestPointTree& tree, const MetroOptions& options) {
    MetroDirection out;
    size_t nt = from.triangle_count();
    size_t face_budget = options.samples > 0 ? options.samples : std::max(kDefaultMetroSamples, 10 * nt);
    uint32_t hint = UINT32_MAX;
    double max_sq = 0, sum = 0, sum_sq = 0;
    size_t away = 0;
    out.area =
        sample_surface(from, face_budget, options.seed, [&](const double p[3], SampleKind kind, const double* face) {
            double d2 = tree.squared_distance(p, &hint);
            max_sq = std::max(max_sq, d2);
            if (kind == SampleKind::Vertex) {
                ++out.vertex_samples;
            } else if (kind == SampleKind::Edge) {
                ++out.edge_samples;
            } else {
                ++out.face_samples;
                sum += std::sqrt(d2);
                sum_sq += d2;
                double nearest[3];
                tree.unit_normal(hint, nearest);
                if (face[0] * nearest[0] + face[1] * nearest[1] + face[2] * nearest[2] < 0) ++away;
            }
        });
    if (out.face_samples > 0) {
        out.mean = sum / double(out.face_samples);
        out.rms = std::sqrt(sum_sq / double(out.face_samples));
        out.facing_away = double(away) / double(out.face_samples);
    }
    out.max = std::sqrt(max_sq);
    return out;
}

MetroDirection metro_direction(const Mesh& from, const Mesh& to, const MetroOptions& options) {
    return metro_direction(from, ClosestPointTree(to), options);
}

MetroResult metro(const Mesh& original, const Mesh& simplified, const MetroOptions& options) {
    MetroResult r;
    r.forward = metro_direction(original, simplified, options);
    r.backward = metro_direction(simplified, original, options);
    r.mean = std::max(r.forward.mean, r.backward.mean);
    r.rms = std::max(r.forward.rms, r.backward.rms);
    r.max = std::max(r.forward.max, r.backward.max);
    r.diagonal = bounding_box_diagonal(original.positions.data(), original.vertex_count());
    r.folded_area = r.backward.facing_away;
    return r;
}

} // namespace lod
