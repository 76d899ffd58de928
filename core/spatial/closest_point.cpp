// lodlab core: closest-point queries against a triangle mesh, for Metro (eval/metro.cpp) and
// the fold tests of the engine (simplify/legality.cpp). See lodlab/closest_point.h.
#include "lodlab/closest_point.h"
#include "util/normal_cone.h"
#include "util/vec3.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lod {

namespace {

constexpr uint32_t kLeafSize = 4;

using detail::angle_between;
using detail::merge_cones;
using detail::NormalCone;
using detail::Vec3;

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

// Squared distance from q to the box [lo, hi] (0 inside).
double box_squared(const float lo[3], const float hi[3], const double q[3]) {
    double d = 0;
    for (int k = 0; k < 3; ++k) {
        double e = std::max({double(lo[k]) - q[k], 0.0, q[k] - double(hi[k])});
        d += e * e;
    }
    return d;
}

// Squared distance from p to the triangle whose 9 float coordinates start at c.
double corners_squared(const float* c, Vec3 p) {
    return point_triangle_sq(p, {c[0], c[1], c[2]}, {c[3], c[4], c[5]}, {c[6], c[7], c[8]});
}

// The nodes build() makes for `count` triangles (leaves of at most kLeafSize, median splits).
size_t node_count(size_t count) {
    if (count <= kLeafSize) return 1;
    return 1 + node_count(count / 2) + node_count(count - count / 2);
}

} // namespace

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
    nodes_.reserve(node_count(nt)); // exactly: growing by doubling would hold up to twice as much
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
                        float v = corners_[9 * size_t(i) + 3 * c + k];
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
    auto tri = [&](uint32_t i) { return corners_squared(&corners_[9 * size_t(i)], p); };
    auto box = [&](const Node& n) { return box_squared(n.lo, n.hi, q); };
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

// The cone of a node's normals, bottom-up: a leaf's from its triangles, an inner node's as the
// smallest cone holding its children's (lodlab's NormalCone, after Sander et al. 2000). Each
// step widens the angle by 1e-6 rad so that the float axes and angles never make a cone narrower
// than the normals it stands for; all_face() then only prunes where it is sure.
void ClosestPointTree::build_normal_cones() {
    constexpr double kWiden = 1e-6;
    std::vector<NormalCone> cone(nodes_.size());
    std::vector<char> empty(nodes_.size(), 0);
    for (size_t n = nodes_.size(); n-- > 0;) {
        const Node& node = nodes_[n];
        if (node.count > 0) {
            Vec3 sum{0, 0, 0}, u[kLeafSize];
            bool has[kLeafSize];
            for (uint32_t i = 0; i < node.count; ++i) {
                double un[3];
                unit_normal(node.first + i, un);
                u[i] = {un[0], un[1], un[2]};
                has[i] = dot(u[i], u[i]) > 0;
                sum = sum + u[i];
            }
            double l = std::sqrt(dot(sum, sum));
            Vec3 axis{0, 0, 0};
            if (l > 1e-9) {
                axis = (1.0 / l) * sum;
            } else {
                for (uint32_t i = 0; i < node.count; ++i)
                    if (has[i]) axis = u[i];
            }
            if (!(dot(axis, axis) > 0)) {
                empty[n] = 1; // degenerate triangles only
                continue;
            }
            double angle = 0;
            for (uint32_t i = 0; i < node.count; ++i)
                if (has[i]) angle = std::max(angle, angle_between(axis, u[i]));
            cone[n] = {float(axis.x), float(axis.y), float(axis.z), float(angle + kWiden)};
        } else {
            size_t left = n + 1, right = node.first;
            if (empty[left] && empty[right]) {
                empty[n] = 1;
            } else if (empty[left] || empty[right]) {
                cone[n] = cone[empty[left] ? right : left];
            } else {
                cone[n] = merge_cones(cone[left], cone[right]);
                cone[n].angle = float(double(cone[n].angle) + kWiden);
            }
        }
    }
    cones_.resize(nodes_.size());
    for (size_t n = 0; n < nodes_.size(); ++n) {
        const NormalCone& c = cone[n];
        float s = empty[n] ? -1.0f : c.angle < 0.5 * M_PI - 1e-3 ? float(std::sin(double(c.angle))) : 2.0f;
        cones_[n] = {c.x, c.y, c.z, s};
    }
}

bool ClosestPointTree::all_face(const double q[3], double radius, const double n[3]) const {
    if (nodes_.empty()) return true;
    Vec3 p{q[0], q[1], q[2]};
    double r2 = radius * radius;
    uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        uint32_t index = stack[--top];
        const Node& node = nodes_[index];
        if (box_squared(node.lo, node.hi, q) > r2) continue;
        if (!cones_.empty()) {
            // every normal u within angle a of the axis has u . n > 0 when the axis is within
            // 90 degrees - a of n, i.e. axis . n > sin a (with a margin for the float axis)
            const Cone& c = cones_[index];
            if (c.sin_angle < 0) continue;
            if (c.sin_angle <= 1 && c.x * n[0] + c.y * n[1] + c.z * n[2] > double(c.sin_angle) + 1e-6) continue;
        }
        if (node.count > 0) {
            for (uint32_t i = node.first; i < node.first + node.count; ++i) {
                if (corners_squared(&corners_[9 * size_t(i)], p) > r2) continue;
                double u[3];
                unit_normal(i, u);
                bool degenerate = u[0] == 0 && u[1] == 0 && u[2] == 0;
                if (!degenerate && u[0] * n[0] + u[1] * n[1] + u[2] * n[2] < 1e-9) return false;
            }
            continue;
        }
        stack[top++] = node.first;
        stack[top++] = index + 1;
    }
    return true;
}

void ClosestPointTree::unit_normal(uint32_t slot, double n[3]) const {
    n[0] = n[1] = n[2] = 0;
    if (slot >= order_.size()) return;
    const float* c = &corners_[9 * size_t(slot)];
    Vec3 a{c[0], c[1], c[2]}, b{c[3], c[4], c[5]}, d{c[6], c[7], c[8]};
    Vec3 e = cross(b - a, d - a);
    double l = std::sqrt(dot(e, e));
    if (l > 0) n[0] = e.x / l, n[1] = e.y / l, n[2] = e.z / l;
}

} // namespace lod
