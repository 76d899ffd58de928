// lodlab core, internal: seams, the wedges of a mesh with attributes (docs/attributes.md;
// include only from core/*.cpp).
//
// The engine collapses welded vertices; every corner of a triangle also has a wedge, the group of
// a vertex's corners that share all attributes and the material (Hoppe 1998, "Efficient
// implementation of progressive meshes", §3: wedges). When v collapses onto w, each triangle of
// v's fan that survives takes a wedge of w for its corner at v. The wedge comes from the (one or
// two) triangles on the edge (v, w), which vanish: in each, the corner at v holds a wedge a of v
// and the corner at w a wedge b of w, and a maps to b. The collapse is allowed only when
//   - every wedge of v around its fan appears in a vanishing triangle (else a chart of v's fan
//     would take a wedge from another chart: a tear), and
//   - each wedge of v maps to one wedge of w (else one chart would have to take two).
// A vertex inside a chart (one wedge) passes whenever the edge lies inside the chart; a seam
// vertex passes only along its seam, onto a vertex of the same seam, and a seam's corner (three
// or more wedges) never goes; a border between two materials is a seam like any other, since
// wedges do not cross materials. meshoptimizer's simplifier keeps its "seam" vertices the same
// way (only along the seam, both sides alike); this is that rule stated on wedges.
// A level is then an index remap over the file's own wedges: no attribute value is invented.
//
// The attribute term (docs/attributes.md, costs; our construction). After v -> w the fan of
// w covers where v was, and there the surface now interpolates its new corners' values instead
// of v's own: the attribute analogue of the removed vertex's distance to the new triangles
// (PVLOD's d_k, Eq. 7). attribute_change() projects v onto the surviving triangle of its fan
// that holds it best (the largest smallest barycentric weight), interpolates that triangle's
// normals and texture coordinates with v's corner given w's wedge, and returns the distance to
// v's own values there (|n - n_v| of unit normals, |uv - uv_v|), each times the fan's area so
// that large fans weigh more. The engine scales each by the ratio of the median geometric cost
// to the median term over a sample of the initial candidates and adds it, weighted, to the
// measure's cost (SimplifyOptions::normal_weight, uv_weight).
#pragma once

#include "lodlab/mesh.h"
#include "simplify/live_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace lod {
namespace detail {

class SeamGuard {
public:
    /// Takes the mesh's wedges (and reads its normals and texture coordinates in place: `mesh`
    /// must outlive the guard); inactive (allows everything, costs nothing) without attributes.
    void init(const Mesh& mesh) {
        active_ = mesh.has_attributes();
        if (!active_) return;
        corner_ = mesh.wedges.corner;
        target_.assign(mesh.wedges.count(), kNone);
        // each vertex's one wedge, or kNone for a seam vertex (or one without corners)
        single_.assign(mesh.vertex_count(), kNone);
        std::vector<uint8_t> seen(mesh.vertex_count(), 0);
        for (uint32_t x : corner_) {
            const uint32_t v = mesh.wedges.vertex[x];
            if (!seen[v]) {
                seen[v] = 1;
                single_[v] = x;
            } else if (single_[v] != x) {
                single_[v] = kNone;
            }
        }
        normal_ = &mesh.wedges.normal;
        uv_ = &mesh.wedges.uv;
    }
    bool active() const { return active_; }
    bool has_normals() const { return active_ && !normal_->empty(); }
    bool has_uvs() const { return active_ && !uv_->empty(); }

    /// The attribute term of v -> w (above): *normal and *uv, 0 for an attribute the mesh lacks;
    /// false, with both 0, when the seam rule refuses the collapse.
    bool attribute_change(const LiveMesh& mesh, uint32_t v, uint32_t w, double* normal, double* uv) {
        *normal = *uv = 0;
        if (!active_ || !wedge_map(mesh, v, w)) return false;
        const Vec3 p = mesh.pos[v];
        const uint32_t* tris = mesh.adj.begin(v);
        double area = 0, best = -INFINITY;
        uint32_t best_t = kNone;
        double weights[3] = {0, 0, 0};
        for (uint32_t i = 0; i < mesh.adj.count(v); ++i) {
            uint32_t t = tris[i];
            const uint32_t* c = mesh.corners(t);
            if (holds(c, w)) continue;
            Vec3 q[3];
            for (int k = 0; k < 3; ++k)
                q[k] = mesh.pos[c[k] == v ? w : c[k]];
            Vec3 n = cross(q[1] - q[0], q[2] - q[0]);
            double nn = dot(n, n);
            area += 0.5 * std::sqrt(nn);
            if (!(nn > 0)) continue;
            // barycentric weights of p's projection
            double b[3] = {dot(cross(q[2] - q[1], p - q[1]), n) / nn, dot(cross(q[0] - q[2], p - q[2]), n) / nn, 0};
            b[2] = 1 - b[0] - b[1];
            double worst = std::min(b[0], std::min(b[1], b[2]));
            if (worst > best) {
                best = worst;
                best_t = t;
                for (int k = 0; k < 3; ++k)
                    weights[k] = std::max(0.0, b[k]);
            }
        }
        if (best_t == kNone) return true;
        double sum = weights[0] + weights[1] + weights[2];
        if (!(sum > 0)) return true;
        const uint32_t* c = mesh.corners(best_t);
        uint32_t own = corner_[3 * size_t(best_t) + corner_of(c, v)]; // v's wedge in this chart
        uint32_t wedge[3];
        for (int k = 0; k < 3; ++k) {
            wedge[k] = corner_[3 * size_t(best_t) + size_t(k)];
            if (c[k] == v)
                for (const auto& m : map_)
                    if (m.first == wedge[k]) wedge[k] = m.second;
        }
        if (has_normals()) {
            const std::vector<float>& normal_of = *normal_;
            double n[3] = {0, 0, 0};
            for (int k = 0; k < 3; ++k)
                for (int q = 0; q < 3; ++q)
                    n[q] += weights[k] / sum * normal_of[3 * size_t(wedge[k]) + size_t(q)];
            double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            const float* o = &normal_of[3 * size_t(own)];
            double ol = std::sqrt(double(o[0]) * o[0] + double(o[1]) * o[1] + double(o[2]) * o[2]);
            if (l > 0 && ol > 0) {
                double d2 = 0;
                for (int q = 0; q < 3; ++q)
                    d2 += (n[q] / l - o[q] / ol) * (n[q] / l - o[q] / ol);
                *normal = area * std::sqrt(d2);
            }
        }
        if (has_uvs()) {
            const std::vector<float>& uv_of = *uv_;
            double u[2] = {0, 0};
            for (int k = 0; k < 3; ++k)
                for (int q = 0; q < 2; ++q)
                    u[q] += weights[k] / sum * uv_of[2 * size_t(wedge[k]) + size_t(q)];
            const float* o = &uv_of[2 * size_t(own)];
            *uv = area * std::hypot(u[0] - o[0], u[1] - o[1]);
        }
        return true;
    }

    /// Whether v -> w keeps every chart whole (the rule above). O(valence of v).
    bool allows(const LiveMesh& mesh, uint32_t v, uint32_t w) {
        if (!active_) return true;
        return wedge_map(mesh, v, w);
    }

    /// Before the collapse v -> w changes the mesh (and after allows() said yes): points the
    /// surviving corners at v to their new wedges and books the map (wedge_targets()).
    void commit(const LiveMesh& mesh, uint32_t v, uint32_t w) {
        if (!active_) return;
        wedge_map(mesh, v, w);
        for (const auto& m : map_)
            target_[m.first] = m.second;
        const uint32_t* tris = mesh.adj.begin(v);
        for (uint32_t i = 0; i < mesh.adj.count(v); ++i) {
            uint32_t t = tris[i];
            const uint32_t* c = mesh.corners(t);
            if (holds(c, w)) continue;
            uint32_t& wedge = corner_[3 * size_t(t) + corner_of(c, v)];
            for (const auto& m : map_)
                if (m.first == wedge) {
                    wedge = m.second;
                    break;
                }
        }
    }

    /// Per wedge of the input: the wedge it was mapped onto when its vertex went (kNone while it
    /// has not).
    const std::vector<uint32_t>& wedge_targets() const { return target_; }
    /// The current wedge of corner 3 * t + k.
    uint32_t corner_wedge(size_t corner) const { return corner_[corner]; }
    /// The wedge map of the last allows(), attribute_change() or commit() that passed: (wedge of
    /// the removed vertex, wedge of the target) pairs.
    const std::vector<std::pair<uint32_t, uint32_t>>& map() const { return map_; }
    /// w's one wedge while every corner at it holds it, else kNone.
    uint32_t single_wedge(uint32_t w) const { return single_[w]; }
    /// The distinct wedges at w's corners now, in the order its fan meets them; w is the end of
    /// an edge (so it has a triangle, and a vertex with one wedge needs no walk).
    void wedges_at(const LiveMesh& mesh, uint32_t w, std::vector<uint32_t>* out) const {
        out->clear();
        if (single_[w] != kNone) {
            out->push_back(single_[w]);
            return;
        }
        const uint32_t* tris = mesh.adj.begin(w);
        for (uint32_t i = 0; i < mesh.adj.count(w); ++i) {
            uint32_t t = tris[i];
            uint32_t wedge = corner_[3 * size_t(t) + corner_of(mesh.corners(t), w)];
            if (std::find(out->begin(), out->end(), wedge) == out->end()) out->push_back(wedge);
        }
    }

    /// For the engine's invariant check: "" while every corner at a vertex with one wedge holds
    /// that wedge, else which corner does not.
    std::string broken_single(const LiveMesh& mesh) const {
        if (!active_) return {};
        for (uint32_t t = 0; t < mesh.triangle_count(); ++t) {
            if (!mesh.tri_alive[t]) continue;
            const uint32_t* c = mesh.corners(t);
            for (int k = 0; k < 3; ++k)
                if (single_[c[k]] != kNone && corner_[3 * size_t(t) + size_t(k)] != single_[c[k]])
                    return "corner " + std::to_string(k) + " of triangle " + std::to_string(t) + " holds wedge " +
                           std::to_string(corner_[3 * size_t(t) + size_t(k)]) + ", not vertex " +
                           std::to_string(c[k]) + "'s one wedge " + std::to_string(single_[c[k]]);
        }
        return {};
    }

private:
    // Fills map_ with (wedge of v -> wedge of w); false when the rule is broken.
    bool wedge_map(const LiveMesh& mesh, uint32_t v, uint32_t w) {
        map_.clear();
        const uint32_t* tris = mesh.adj.begin(v);
        const uint32_t n = mesh.adj.count(v);
        if (n > 0 && single_[v] != kNone && single_[w] != kNone) {
            // both inside a chart: the walk below would find the one pair on any triangle of
            // the edge, and every corner of v in it (the rule passes when the edge exists)
            for (uint32_t i = 0; i < n; ++i)
                if (holds(mesh.corners(tris[i]), w)) {
                    map_.emplace_back(single_[v], single_[w]);
                    return true;
                }
            return false;
        }
        for (uint32_t i = 0; i < n; ++i) {
            const uint32_t* c = mesh.corners(tris[i]);
            if (!holds(c, w)) continue;
            size_t base = 3 * size_t(tris[i]);
            uint32_t a = corner_[base + corner_of(c, v)], b = corner_[base + corner_of(c, w)];
            bool found = false;
            for (const auto& m : map_)
                if (m.first == a) {
                    if (m.second != b) return false; // one chart would take two wedges
                    found = true;
                }
            if (!found) map_.emplace_back(a, b);
        }
        for (uint32_t i = 0; i < n; ++i) {
            const uint32_t* c = mesh.corners(tris[i]);
            if (holds(c, w)) continue;
            uint32_t a = corner_[3 * size_t(tris[i]) + corner_of(c, v)];
            bool found = false;
            for (const auto& m : map_)
                found = found || m.first == a;
            if (!found) return false; // this chart does not reach the edge: it would tear
        }
        return true;
    }

    static int corner_of(const uint32_t* c, uint32_t v) { return c[0] == v ? 0 : c[1] == v ? 1 : 2; }
    static bool holds(const uint32_t* c, uint32_t v) { return c[0] == v || c[1] == v || c[2] == v; }

    bool active_ = false;
    std::vector<uint32_t> corner_; // per corner of the live mesh: its wedge
    // per vertex: its one wedge while every corner at it holds that wedge, else kNone. A
    // collapse onto a vertex gives the moved corners one of the target's own wedges, so a vertex
    // with one wedge keeps it; one with several may come down to one and is then still walked
    // (kNone only ever costs the walk).
    std::vector<uint32_t> single_;
    std::vector<uint32_t> target_; // per wedge: where it went
    // per wedge, the input mesh's own values (init()'s mesh outlives the guard); empty vectors
    // when the mesh has none
    const std::vector<float>* normal_ = nullptr;
    const std::vector<float>* uv_ = nullptr;
    std::vector<std::pair<uint32_t, uint32_t>> map_;
};

} // namespace detail
} // namespace lod
