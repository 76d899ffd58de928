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

constexpr uint32_t kLeafSize = 4; // at most 4: leaf_squared() fills four distances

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

// Squared distance from p to the triangle whose 9 float coordinates start at c.
double corners_squared(const float* c, Vec3 p) {
    return point_triangle_sq(p, {c[0], c[1], c[2]}, {c[3], c[4], c[5]}, {c[6], c[7], c[8]});
}

// The same distance for two triangles at once (SSE2's width), without the branches:
// every lane evaluates each Voronoi region's closest point with the scalar code's own
// operations, in its order, and keeps the one the scalar walk would have chosen, so each lane's
// result is the scalar result bit for bit. A lane whose triangle is degenerate (none of the
// regions holds and the face's denominator is not positive) is left to the scalar code.
#if defined(__GNUC__)
#define LODLAB_LANES 1
typedef double Lane2 __attribute__((vector_size(16)));
typedef long long Mask2 __attribute__((vector_size(16)));

void pair_squared(const float* corners, uint32_t count, Vec3 p, double out[2]) {
    Lane2 ax, ay, az, bx, by, bz, cx, cy, cz;
    for (uint32_t i = 0; i < 2; ++i) {
        const float* c = corners + 9 * size_t(i < count ? i : count - 1); // pad with the last
        ax[i] = c[0], ay[i] = c[1], az[i] = c[2];
        bx[i] = c[3], by[i] = c[4], bz[i] = c[5];
        cx[i] = c[6], cy[i] = c[7], cz[i] = c[8];
    }
    const Lane2 px = {p.x, p.x}, py = {p.y, p.y}, pz = {p.z, p.z};
    auto dot = [](Lane2 x1, Lane2 y1, Lane2 z1, Lane2 x2, Lane2 y2, Lane2 z2) { return x1 * x2 + y1 * y2 + z1 * z2; };
    const Lane2 abx = bx - ax, aby = by - ay, abz = bz - az, acx = cx - ax, acy = cy - ay, acz = cz - az;
    const Lane2 apx = px - ax, apy = py - ay, apz = pz - az;
    const Lane2 d1 = dot(abx, aby, abz, apx, apy, apz), d2 = dot(acx, acy, acz, apx, apy, apz);
    const Lane2 bpx = px - bx, bpy = py - by, bpz = pz - bz;
    const Lane2 d3 = dot(abx, aby, abz, bpx, bpy, bpz), d4 = dot(acx, acy, acz, bpx, bpy, bpz);
    const Lane2 vc = d1 * d4 - d3 * d2;
    const Lane2 cpx = px - cx, cpy = py - cy, cpz = pz - cz;
    const Lane2 d5 = dot(abx, aby, abz, cpx, cpy, cpz), d6 = dot(acx, acy, acz, cpx, cpy, cpz);
    const Lane2 vb = d5 * d2 - d1 * d6;
    const Lane2 va = d3 * d6 - d5 * d4;
    const Lane2 zero = {0, 0};
    // the regions, in the order the scalar walk tests them
    const Mask2 in_a = (d1 <= zero) & (d2 <= zero);
    const Mask2 in_b = (d3 >= zero) & (d4 <= d3);
    const Mask2 in_ab = (vc <= zero) & (d1 >= zero) & (d3 <= zero);
    const Mask2 in_c = (d6 >= zero) & (d5 <= d6);
    const Mask2 in_ac = (vb <= zero) & (d2 >= zero) & (d6 <= zero);
    const Lane2 e43 = d4 - d3, e56 = d5 - d6;
    const Mask2 in_bc = (va <= zero) & (e43 >= zero) & (e56 >= zero);
    const Lane2 denom = va + vb + vc;
    // the face (the scalar code: v = vb / denom, w = vc / denom, q = a + ab v + ac w)
    const Lane2 v = vb / denom, w = vc / denom;
    Lane2 qx = ax + abx * v + acx * w, qy = ay + aby * v + acy * w, qz = az + abz * v + acz * w;
    // lerp(s, e, t) = s + t * (e - s), as Vec3's
    auto pick_lerp = [&](Mask2 m, Lane2 sx, Lane2 sy, Lane2 sz, Lane2 ex, Lane2 ey, Lane2 ez, Lane2 t) {
        qx = m ? sx + t * (ex - sx) : qx;
        qy = m ? sy + t * (ey - sy) : qy;
        qz = m ? sz + t * (ez - sz) : qz;
    };
    auto pick = [&](Mask2 m, Lane2 x, Lane2 y, Lane2 z) {
        qx = m ? x : qx;
        qy = m ? y : qy;
        qz = m ? z : qz;
    };
    // later picks override earlier ones: from the last region tested to the first
    pick_lerp(in_bc, bx, by, bz, cx, cy, cz, e43 / (e43 + e56));
    pick_lerp(in_ac, ax, ay, az, cx, cy, cz, d2 / (d2 - d6));
    pick(in_c, cx, cy, cz);
    pick_lerp(in_ab, ax, ay, az, bx, by, bz, d1 / (d1 - d3));
    pick(in_b, bx, by, bz);
    pick(in_a, ax, ay, az);
    const Lane2 rx = px - qx, ry = py - qy, rz = pz - qz;
    const Lane2 d = rx * rx + ry * ry + rz * rz;
    const Mask2 region = in_a | in_b | in_ab | in_c | in_ac | in_bc;
    for (uint32_t i = 0; i < count && i < 2; ++i)
        out[i] = region[i] || denom[i] > 0 ? d[i] : corners_squared(corners + 9 * size_t(i), p);
}

void leaf_squared(const float* corners, uint32_t count, Vec3 p, double out[4]) {
    for (uint32_t i = 0; i < count; i += 2)
        pair_squared(corners + 9 * size_t(i), count - i, p, out + i);
}
#endif

// A binary node of the median-split tree the 4-wide one is gathered from.
struct BinaryNode {
    float lo[3], hi[3];
    uint32_t first; // leaf: first slot; inner: right child (left is this + 1)
    uint32_t count; // leaf: triangle count; inner: 0
};

float box_area(const float lo[3], const float hi[3]) {
    float e[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
    return e[0] * e[1] + e[1] * e[2] + e[2] * e[0];
}

// Cuts items [first, first + count) in two by the surface area heuristic (MacDonald & Booth
// 1990), binned over the boxes' centres as in Wald 2007: the plane of least
// area(left) x count(left) + area(right) x count(right) of 16 bins on each axis. Long thin
// triangles (tessellated cylinders, CAD parts) make the boxes of median splits overlap so much
// that a query opens twice the nodes. Falls back to the median of the longest axis when every
// centre falls in one bin, and below kSahLevels levels, so that the tree is at most kSahLevels
// levels deeper than the median splits' (the query stacks count on under 64 levels in all). The
// answers never depend on how the tree is cut.
constexpr int kSahBins = 16;
constexpr int kSahLevels = 30;

// The bin of a centre c on an axis from lo, kSahBins / extent apart (a centre that is not a
// number goes to the first).
int bin_of(float c, float lo, float to_bin) {
    float f = (c - lo) * to_bin;
    return f > 0 ? int(std::min(f, float(kSahBins - 1))) : 0;
}

// A triangle while the tree is cut: its box, its box's centre and its index, kept in the order
// the cuts give, so that every pass reads them in sequence.
struct TreeItem {
    float lo[3], hi[3], centre[3];
    uint32_t t;
};

uint32_t build_binary(uint32_t first, uint32_t count, int level, std::vector<TreeItem>& items,
                      std::vector<BinaryNode>& nodes) {
    uint32_t index = uint32_t(nodes.size());
    nodes.push_back(BinaryNode{{0, 0, 0}, {0, 0, 0}, first, count});
    if (count <= kLeafSize) return index;
    TreeItem* begin = items.data() + first;
    TreeItem* end = begin + count;
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (const TreeItem* it = begin; it != end; ++it)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], it->centre[k]);
            hi[k] = std::max(hi[k], it->centre[k]);
        }
    int axis = 0;
    for (int k = 1; k < 3; ++k)
        if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
    int split_axis = -1, split_bin = 0;
    float to_bin[3] = {0, 0, 0};
    if (level < kSahLevels) {
        bool binned[3];
        for (int k = 0; k < 3; ++k) {
            float extent = hi[k] - lo[k];
            binned[k] = extent > 0 && std::isfinite(extent);
            to_bin[k] = binned[k] ? kSahBins / extent : 0.0f;
        }
        // every axis's bins in one pass: per axis and bin, the box of the triangles and their count
        float bin_lo[3][kSahBins][3], bin_hi[3][kSahBins][3];
        uint32_t bin_count[3][kSahBins] = {};
        for (int k = 0; k < 3; ++k)
            for (int b = 0; b < kSahBins; ++b)
                for (int j = 0; j < 3; ++j)
                    bin_lo[k][b][j] = INFINITY, bin_hi[k][b][j] = -INFINITY;
        for (const TreeItem* it = begin; it != end; ++it)
            for (int k = 0; k < 3; ++k) {
                int b = bin_of(it->centre[k], lo[k], to_bin[k]);
                ++bin_count[k][b];
                for (int j = 0; j < 3; ++j) {
                    bin_lo[k][b][j] = std::min(bin_lo[k][b][j], it->lo[j]);
                    bin_hi[k][b][j] = std::max(bin_hi[k][b][j], it->hi[j]);
                }
            }
        double best_cost = INFINITY;
        for (int k = 0; k < 3; ++k) {
            if (!binned[k]) continue;
            // the area and count left of each plane, then the sweep from the right
            double left_area[kSahBins];
            uint32_t left_count[kSahBins];
            float run_lo[3] = {INFINITY, INFINITY, INFINITY}, run_hi[3] = {-INFINITY, -INFINITY, -INFINITY};
            uint32_t n = 0;
            for (int b = 0; b + 1 < kSahBins; ++b) {
                for (int j = 0; j < 3; ++j)
                    run_lo[j] = std::min(run_lo[j], bin_lo[k][b][j]), run_hi[j] = std::max(run_hi[j], bin_hi[k][b][j]);
                n += bin_count[k][b];
                left_count[b] = n;
                left_area[b] = n ? box_area(run_lo, run_hi) : 0.0;
            }
            for (int j = 0; j < 3; ++j)
                run_lo[j] = INFINITY, run_hi[j] = -INFINITY;
            n = 0;
            for (int b = kSahBins - 1; b > 0; --b) {
                for (int j = 0; j < 3; ++j)
                    run_lo[j] = std::min(run_lo[j], bin_lo[k][b][j]), run_hi[j] = std::max(run_hi[j], bin_hi[k][b][j]);
                n += bin_count[k][b];
                if (n == 0 || left_count[b - 1] == 0) continue;
                double cost = left_area[b - 1] * left_count[b - 1] + box_area(run_lo, run_hi) * double(n);
                if (cost < best_cost) best_cost = cost, split_axis = k, split_bin = b;
            }
        }
    }
    uint32_t half = count / 2;
    if (split_axis >= 0) {
        int k = split_axis;
        TreeItem* mid = std::partition(
            begin, end, [&](const TreeItem& it) { return bin_of(it.centre[k], lo[k], to_bin[k]) < split_bin; });
        half = uint32_t(mid - begin);
    } else {
        std::nth_element(begin, begin + half, end, [&](const TreeItem& a, const TreeItem& b) {
            return a.centre[axis] < b.centre[axis] || (a.centre[axis] == b.centre[axis] && a.t < b.t);
        });
    }
    build_binary(first, half, level + 1, items, nodes);
    uint32_t right = build_binary(first + half, count - half, level + 1, items, nodes);
    nodes[index].first = right;
    nodes[index].count = 0;
    return index;
}

// The up to four descendants of binary node `root` that one 4-wide node takes: the inner one
// with the largest box is opened first (the usual collapse of a binary BVH into a wide one).
int wide_children(const std::vector<BinaryNode>& binary, uint32_t root, uint32_t pick[4]) {
    pick[0] = root;
    int n = 1;
    while (n < 4) {
        int open = -1;
        float largest = -1;
        for (int i = 0; i < n; ++i) {
            const BinaryNode& b = binary[pick[i]];
            float a = box_area(b.lo, b.hi);
            if (b.count == 0 && a > largest) open = i, largest = a;
        }
        if (open < 0) break;
        uint32_t inner = pick[open];
        pick[open] = inner + 1;
        pick[n++] = binary[inner].first;
    }
    return n;
}

// How many 4-wide nodes the gather below makes (so that they are allocated once, at their size:
// the tree's nodes are a tenth of the peak memory of a build with the fold budget).
size_t wide_node_count(const std::vector<BinaryNode>& binary) {
    size_t count = 0;
    std::vector<uint32_t> todo{0};
    while (!todo.empty()) {
        uint32_t root = todo.back();
        todo.pop_back();
        ++count;
        uint32_t pick[4];
        int n = wide_children(binary, root, pick);
        for (int i = 0; i < n; ++i)
            if (binary[pick[i]].count == 0) todo.push_back(pick[i]);
    }
    return count;
}

} // namespace

ClosestPointTree::ClosestPointTree(const Mesh& mesh) {
    size_t nt = mesh.triangle_count();
    order_.resize(nt);
    std::vector<TreeItem> items(nt);
    for (size_t t = 0; t < nt; ++t) {
        TreeItem& it = items[t];
        it.t = uint32_t(t);
        for (int k = 0; k < 3; ++k) {
            it.lo[k] = INFINITY, it.hi[k] = -INFINITY;
            for (int c = 0; c < 3; ++c) {
                float v = mesh.positions[3 * size_t(mesh.indices[3 * t + c]) + k];
                it.lo[k] = std::min(it.lo[k], v), it.hi[k] = std::max(it.hi[k], v);
            }
            it.centre[k] = 0.5f * (it.lo[k] + it.hi[k]);
        }
    }
    if (nt == 0) return;
    std::vector<BinaryNode> binary;
    binary.reserve(nt / 2 + 1); // about what leaves of 4 make; it grows where leaves are smaller
    build_binary(0, uint32_t(nt), 0, items, binary);
    for (size_t i = 0; i < nt; ++i)
        order_[i] = items[i].t;
    std::vector<TreeItem>().swap(items);
    corners_.resize(9 * nt);
    for (size_t i = 0; i < nt; ++i)
        for (int c = 0; c < 3; ++c)
            for (int k = 0; k < 3; ++k) {
                float v = mesh.positions[3 * size_t(mesh.indices[3 * size_t(order_[i]) + c]) + k];
                corners_[9 * i + 3 * c + k] = v;
                if (std::isfinite(v)) scale_ = std::max(scale_, std::fabs(v));
            }
    // Binary boxes from the triangles they hold (children first: they follow their parent).
    for (size_t n = binary.size(); n-- > 0;) {
        BinaryNode& node = binary[n];
        for (int k = 0; k < 3; ++k) {
            node.lo[k] = std::numeric_limits<float>::infinity();
            node.hi[k] = -std::numeric_limits<float>::infinity();
        }
        auto grow = [&](const BinaryNode& o) {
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
            grow(binary[n + 1]);
            grow(binary[node.first]);
        }
    }
    // Gather 4-wide nodes: each takes up to four descendants of a binary node (wide_children).
    // The slots stay those of the binary tree's order.
    nodes_.reserve(wide_node_count(binary));
    struct Todo {
        uint32_t binary, wide;
    };
    std::vector<Todo> todo;
    nodes_.emplace_back();
    todo.push_back({0, 0});
    while (!todo.empty()) {
        Todo job = todo.back();
        todo.pop_back();
        uint32_t pick[4];
        int n = wide_children(binary, job.binary, pick);
        for (int i = 0; i < 4; ++i) {
            WideNode& w = nodes_[job.wide];
            if (i >= n) {
                for (int k = 0; k < 3; ++k)
                    w.lo[k][i] = INFINITY, w.hi[k][i] = -INFINITY;
                w.child[i] = 0;
                w.count[i] = kEmptyChild;
                continue;
            }
            const BinaryNode& b = binary[pick[i]];
            for (int k = 0; k < 3; ++k)
                w.lo[k][i] = b.lo[k], w.hi[k][i] = b.hi[k];
            if (b.count > 0) {
                w.child[i] = b.first;
                w.count[i] = b.count;
            } else {
                uint32_t wide = uint32_t(nodes_.size());
                nodes_.emplace_back(); // within the reserve; w is not used again below either way
                nodes_[job.wide].child[i] = wide;
                nodes_[job.wide].count[i] = 0;
                todo.push_back({pick[i], wide});
            }
        }
    }
}

// Lower bounds of the squared distances from q to a node's four boxes, in float, each at most
// the exact one: the float rounding of q and of the differences is taken off every axis's
// gap first (delta), and the sum is taken in double. An empty slot reads +infinity. Pruning on
// a bound below the exact distance only visits more, so the answers stay exact.
void ClosestPointTree::box_bounds(const WideNode& node, const float qf[3], float delta, double out[4]) {
    float gap[3][4];
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 4; ++i) {
            float e = std::max(node.lo[k][i] - qf[k], qf[k] - node.hi[k][i]);
            gap[k][i] = std::max(e - delta, 0.0f);
        }
    for (int i = 0; i < 4; ++i) {
        double x = gap[0][i], y = gap[1][i], z = gap[2][i];
        out[i] = x * x + y * y + z * z;
    }
}

// The query's rounding margin: q is rounded to float (half an ulp of |q|), and each difference
// with a box bound (at most scale_ in magnitude) rounds by half an ulp of its result. A few ulps
// of the largest magnitude involved cover both with room to spare.
float ClosestPointTree::query_delta(const double q[3]) const {
    double m = scale_;
    for (int k = 0; k < 3; ++k)
        m = std::max(m, std::fabs(q[k]));
    return float(m * 0x1p-21);
}

double ClosestPointTree::squared_distance(const double q[3], uint32_t* hint) const {
    if (nodes_.empty()) return std::numeric_limits<double>::infinity();
    Vec3 p{q[0], q[1], q[2]};
    const float qf[3] = {float(q[0]), float(q[1]), float(q[2])};
    const float delta = query_delta(q);
    // The answer is the least (distance, the mesh's triangle index) pair, whatever order the
    // search goes in and however the tree was cut, so that equally near triangles (sharing the
    // nearest edge or vertex) always resolve to the same one.
    double best = std::numeric_limits<double>::infinity();
    uint32_t best_slot = UINT32_MAX;
    auto nearer = [&](double d, uint32_t slot) {
        return d < best || (d == best && (best_slot == UINT32_MAX || order_[slot] < order_[best_slot]));
    };
    auto consider = [&](uint32_t slot) {
        double d = corners_squared(&corners_[9 * size_t(slot)], p);
        if (nearer(d, slot)) best = d, best_slot = slot;
    };
    if (hint && *hint < order_.size()) consider(*hint);
    // Entries: a wide node (count 0) or a leaf (its first slot and count), with its bound.
    struct Entry {
        double bound;
        uint32_t ref, count;
    };
    // Each node popped pushes at most 4 entries, so the stack holds 3 per level of the tree plus
    // one; the levels are at most kSahLevels more than those of median splits, log2(F / 4) + 1:
    // under 64 for any F below 2^32.
    Entry stack[3 * 64 + 4];
    int top = 0;
    stack[top++] = {0.0, 0, 0};
    while (top > 0) {
        Entry e = stack[--top];
        if (e.bound > best) continue;
        if (e.count > 0) {
#ifdef LODLAB_LANES
            double d[4];
            leaf_squared(&corners_[9 * size_t(e.ref)], e.count, p, d);
            for (uint32_t i = 0; i < e.count; ++i)
                if (nearer(d[i], e.ref + i)) best = d[i], best_slot = e.ref + i;
#else
            for (uint32_t i = e.ref; i < e.ref + e.count; ++i)
                consider(i);
#endif
            continue;
        }
        const WideNode& node = nodes_[e.ref];
        double bound[4];
        box_bounds(node, qf, delta, bound);
        // the children within reach, farthest pushed first so that the nearest is searched first
        int order[4], n = 0;
        for (int i = 0; i < 4; ++i) {
            if (node.count[i] == kEmptyChild || !(bound[i] <= best)) continue;
            int j = n++;
            while (j > 0 && bound[order[j - 1]] < bound[i]) {
                order[j] = order[j - 1];
                --j;
            }
            order[j] = i;
        }
        for (int j = 0; j < n; ++j)
            stack[top++] = {bound[order[j]], node.child[order[j]], node.count[order[j]]};
    }
    if (hint) *hint = best_slot;
    return best;
}

// The cone of each child's normals, bottom-up: a leaf's from its triangles, a wide node's as the
// smallest cone holding its children's (lodlab's NormalCone, after Sander et al. 2000). Each
// step widens the angle by 1e-6 rad so that the float axes and angles never make a cone narrower
// than the normals it stands for; all_face() then only prunes where it is sure.
void ClosestPointTree::build_normal_cones() {
    constexpr double kWiden = 1e-6;
    cones_.assign(nodes_.size(), ChildCones{});
    // per wide node, the cone of all it holds (empty: degenerate triangles only)
    std::vector<NormalCone> whole(nodes_.size());
    std::vector<char> empty(nodes_.size(), 1);
    auto leaf_cone = [&](uint32_t first, uint32_t count, NormalCone* out) {
        Vec3 sum{0, 0, 0}, u[kLeafSize];
        bool has[kLeafSize];
        for (uint32_t i = 0; i < count; ++i) {
            double un[3];
            unit_normal(first + i, un);
            u[i] = {un[0], un[1], un[2]};
            has[i] = dot(u[i], u[i]) > 0;
            sum = sum + u[i];
        }
        double l = std::sqrt(dot(sum, sum));
        Vec3 axis{0, 0, 0};
        if (l > 1e-9) {
            axis = (1.0 / l) * sum;
        } else {
            for (uint32_t i = 0; i < count; ++i)
                if (has[i]) axis = u[i];
        }
        if (!(dot(axis, axis) > 0)) return false; // degenerate triangles only
        double angle = 0;
        for (uint32_t i = 0; i < count; ++i)
            if (has[i]) angle = std::max(angle, angle_between(axis, u[i]));
        *out = {float(axis.x), float(axis.y), float(axis.z), float(angle + kWiden)};
        return true;
    };
    // children are created after their parents, so a reverse sweep sees children first
    for (size_t n = nodes_.size(); n-- > 0;) {
        const WideNode& node = nodes_[n];
        ChildCones& out = cones_[n];
        bool any = false;
        NormalCone all;
        for (int i = 0; i < 4; ++i) {
            NormalCone c;
            bool has = false;
            if (node.count[i] == kEmptyChild) {
                // nothing there
            } else if (node.count[i] > 0) {
                has = leaf_cone(node.child[i], node.count[i], &c);
            } else if (!empty[node.child[i]]) {
                c = whole[node.child[i]];
                has = true;
            }
            out.x[i] = c.x, out.y[i] = c.y, out.z[i] = c.z;
            out.sin_angle[i] = !has ? -1.0f : c.angle < 0.5 * M_PI - 1e-3 ? float(std::sin(double(c.angle))) : 2.0f;
            if (!has) continue;
            if (!any) {
                all = c;
                any = true;
            } else {
                all = merge_cones(all, c);
                all.angle = float(double(all.angle) + kWiden);
            }
        }
        empty[n] = !any;
        whole[n] = all;
    }
}

bool ClosestPointTree::all_face(const double q[3], double radius, const double n[3]) const {
    if (nodes_.empty()) return true;
    Vec3 p{q[0], q[1], q[2]};
    const float qf[3] = {float(q[0]), float(q[1]), float(q[2])};
    const float delta = query_delta(q);
    double r2 = radius * radius;
    auto faces = [&](uint32_t first, uint32_t count) {
        for (uint32_t i = first; i < first + count; ++i) {
            if (corners_squared(&corners_[9 * size_t(i)], p) > r2) continue;
            double u[3];
            unit_normal(i, u);
            bool degenerate = u[0] == 0 && u[1] == 0 && u[2] == 0;
            if (!degenerate && u[0] * n[0] + u[1] * n[1] + u[2] * n[2] < 1e-9) return false;
        }
        return true;
    };
    uint32_t stack[3 * 64 + 4]; // as squared_distance's
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        uint32_t index = stack[--top];
        const WideNode& node = nodes_[index];
        double bound[4];
        box_bounds(node, qf, delta, bound);
        for (int i = 0; i < 4; ++i) {
            if (node.count[i] == kEmptyChild || bound[i] > r2) continue;
            if (!cones_.empty()) {
                // every normal u within angle a of the axis has u . n > 0 when the axis is within
                // 90 degrees - a of n, i.e. axis . n > sin a (with a margin for the float axis)
                const ChildCones& c = cones_[index];
                if (c.sin_angle[i] < 0) continue;
                if (c.sin_angle[i] <= 1 &&
                    c.x[i] * n[0] + c.y[i] * n[1] + c.z[i] * n[2] > double(c.sin_angle[i]) + 1e-6)
                    continue;
            }
            if (node.count[i] > 0) {
                if (!faces(node.child[i], node.count[i])) return false;
            } else {
                stack[top++] = node.child[i];
            }
        }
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
