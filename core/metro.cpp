// lodlab core: Metro-style sampled surface distance (Cignoni et al. 1998), see metro.h.
#include "metro.h"
#include "random.h"
#include "vec3.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lod {

namespace {

constexpr uint32_t kLeafSize = 4;

using detail::Random;
using detail::Vec3;
inline Vec3 lerp(Vec3 a, Vec3 b, double t) { return a + t * (b - a); }

// Squared distance from p to triangle (a, b, c): the Voronoi-region walk of Ericson,
// "Real-Time Collision Detection" §5.1.5, written with barycentric parameters.
double point_triangle_sq(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
    Vec3 ab = b - a, ac = c - a, ap = p - a;
    double d1 = dot(ab, ap), d2 = dot(ac, ap);
    Vec3 q;
    if (d1 <= 0 && d2 <= 0) {
        q = a; // vertex region A
    } else {
        Vec3 bp = p - b;
        double d3 = dot(ab, bp), d4 = dot(ac, bp);
        if (d3 >= 0 && d4 <= d3) {
            q = b; // vertex region B
        } else {
            double vc = d1 * d4 - d3 * d2;
            if (vc <= 0 && d1 >= 0 && d3 <= 0) {
                q = lerp(a, b, d1 / (d1 - d3)); // edge AB
            } else {
                Vec3 cp = p - c;
                double d5 = dot(ab, cp), d6 = dot(ac, cp);
                if (d6 >= 0 && d5 <= d6) {
                    q = c; // vertex region C
                } else {
                    double vb = d5 * d2 - d1 * d6;
                    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
                        q = lerp(a, c, d2 / (d2 - d6)); // edge AC
                    } else {
                        double va = d3 * d6 - d5 * d4;
                        if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
                            q = lerp(b, c, (d4 - d3) / ((d4 - d3) + (d5 - d6))); // edge BC
                        } else {
                            double denom = va + vb + vc;
                            if (!(denom > 0)) {
                                // degenerate triangle: the closest of its three edges
                                auto seg = [&](Vec3 s, Vec3 e) {
                                    Vec3 d = e - s;
                                    double len = dot(d, d);
                                    double t = len > 0 ? std::clamp(dot(p - s, d) / len, 0.0, 1.0) : 0.0;
                                    Vec3 r = p - lerp(s, e, t);
                                    return dot(r, r);
                                };
                                return std::min(seg(a, b), std::min(seg(b, c), seg(a, c)));
                            }
                            double v = vb / denom, w = vc / denom;
                            q = {a.x + ab.x * v + ac.x * w, a.y + ab.y * v + ac.y * w, a.z + ab.z * v + ac.z * w};
                        }
                    }
                }
            }
        }
    }
    Vec3 r = p - q;
    return dot(r, r);
}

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
// The tree
// ===========================================================================================

ClosestPointTree::ClosestPointTree(const Mesh& mesh) {
    size_t nt = mesh.triangle_count();
    order_.resize(nt);
    std::vector<float> centroids(3 * nt);
    for (size_t t = 0; t < nt; ++t) {
        order_[t] = uint32_t(t);
        for (int k = 0; k < 3; ++k) {
            float s = 0;
            for (int c = 0; c < 3; ++c)
                s += mesh.positions[3 * size_t(mesh.indices[3 * t + c]) + k];
            centroids[3 * t + k] = s / 3.0f;
        }
    }
    nodes_.reserve(nt / kLeafSize * 2 + 1);
    if (nt > 0) build(0, uint32_t(nt), centroids);
    corners_.resize(9 * nt);
    for (size_t i = 0; i < nt; ++i)
        for (int c = 0; c < 3; ++c)
            for (int k = 0; k < 3; ++k)
                corners_[9 * i + 3 * c + k] = mesh.positions[3 * size_t(mesh.indices[3 * size_t(order_[i]) + c]) + k];
    // Node boxes from the triangles they hold (children first: they follow their parent).
    for (size_t n = nodes_.size(); n-- > 0;) {
        Node& node = nodes_[n];
        for (int k = 0; k < 3; ++k) {
            node.lo[k] = std::numeric_limits<float>::infinity();
            node.hi[k] = -std::numeric_limits<float>::infinity();
        }
        auto grow = [&](const Node& o) {
            for (int k = 0; k < 3; ++k) {
                node.lo[k] = std::min(node.lo[k], o.lo[k]);
                node.hi[k] = std::max(node.hi[k], o.hi[k]);
            }
        };
        if (node.count > 0) {
            for (uint32_t i = node.first; i < node.first + node.count; ++i)
                for (int c = 0; c < 3; ++c)
                    for (int k = 0; k < 3; ++k) {
                        // the corners came from floats, so the float box holds them exactly
                        float v = float(corners_[9 * size_t(i) + 3 * c + k]);
                        node.lo[k] = std::min(node.lo[k], v);
                        node.hi[k] = std::max(node.hi[k], v);
                    }
        } else {
            grow(nodes_[n + 1]);
            grow(nodes_[node.first]);
        }
    }
}

uint32_t ClosestPointTree::build(uint32_t first, uint32_t count, std::vector<float>& centroids) {
    uint32_t index = uint32_t(nodes_.size());
    nodes_.push_back(Node{{0, 0, 0}, {0, 0, 0}, first, count});
    if (count <= kLeafSize) return index;
    // Median split along the longest axis of the centroids' box.
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (uint32_t i = first; i < first + count; ++i)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], centroids[3 * size_t(order_[i]) + k]);
            hi[k] = std::max(hi[k], centroids[3 * size_t(order_[i]) + k]);
        }
    int axis = 0;
    for (int k = 1; k < 3; ++k)
        if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
    uint32_t half = count / 2;
    std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                     [&](uint32_t a, uint32_t b) {
                         float ca = centroids[3 * size_t(a) + axis], cb = centroids[3 * size_t(b) + axis];
                         return ca < cb || (ca == cb && a < b);
                     });
    build(first, half, centroids);
    uint32_t right = build(first + half, count - half, centroids);
    nodes_[index].first = right;
    nodes_[index].count = 0;
    return index;
}

double ClosestPointTree::squared_distance(const double q[3], uint32_t* hint) const {
    if (nodes_.empty()) return std::numeric_limits<double>::infinity();
    Vec3 p{q[0], q[1], q[2]};
    auto tri = [&](uint32_t i) {
        const double* c = &corners_[9 * size_t(i)];
        return point_triangle_sq(p, {c[0], c[1], c[2]}, {c[3], c[4], c[5]}, {c[6], c[7], c[8]});
    };
    auto box = [&](const Node& n) {
        double d = 0;
        for (int k = 0; k < 3; ++k) {
            double e = std::max({double(n.lo[k]) - q[k], 0.0, q[k] - double(n.hi[k])});
            d += e * e;
        }
        return d;
    };
    double best = std::numeric_limits<double>::infinity();
    uint32_t best_slot = UINT32_MAX;
    if (hint && *hint < order_.size()) {
        best = tri(*hint);
        best_slot = *hint;
    }
    uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& n = nodes_[stack[--top]];
        if (box(n) >= best) continue;
        if (n.count > 0) {
            for (uint32_t i = n.first; i < n.first + n.count; ++i) {
                double d = tri(i);
                if (d < best) {
                    best = d;
                    best_slot = i;
                }
            }
            continue;
        }
        uint32_t left = uint32_t(&n - nodes_.data()) + 1, right = n.first;
        double dl = box(nodes_[left]), dr = box(nodes_[right]);
        // Push the farther child first so the nearer one is searched first. The median split
        // keeps the depth at log2(F / 4) + 1, far below the stack's 64.
        if (dl < dr) std::swap(left, right), std::swap(dl, dr);
        if (dl < best) stack[top++] = left;
        if (dr < best) stack[top++] = right;
    }
    if (hint) *hint = best_slot;
    return best;
}

void ClosestPointTree::unit_normal(uint32_t slot, double n[3]) const {
    n[0] = n[1] = n[2] = 0;
    if (slot >= order_.size()) return;
    const double* c = &corners_[9 * size_t(slot)];
    Vec3 e = cross(Vec3{c[3] - c[0], c[4] - c[1], c[5] - c[2]}, Vec3{c[6] - c[0], c[7] - c[1], c[8] - c[2]});
    double l = std::sqrt(dot(e, e));
    if (l > 0) n[0] = e.x / l, n[1] = e.y / l, n[2] = e.z / l;
}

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
