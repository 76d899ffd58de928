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
#pragma once

#include "lodlab/mesh.h"
#include "simplify/live_mesh.h"

#include <cstdint>
#include <vector>

namespace lod {
namespace detail {

class SeamGuard {
public:
    /// Takes the mesh's wedges; inactive (allows everything, costs nothing) without attributes.
    void init(const Mesh& mesh) {
        active_ = mesh.has_attributes();
        if (!active_) return;
        corner_ = mesh.wedges.corner;
        target_.assign(mesh.wedges.count(), kNone);
    }
    bool active() const { return active_; }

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

private:
    // Fills map_ with (wedge of v -> wedge of w); false when the rule is broken.
    bool wedge_map(const LiveMesh& mesh, uint32_t v, uint32_t w) {
        map_.clear();
        const uint32_t* tris = mesh.adj.begin(v);
        const uint32_t n = mesh.adj.count(v);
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
    std::vector<uint32_t> target_; // per wedge: where it went
    std::vector<std::pair<uint32_t, uint32_t>> map_;
};

} // namespace detail
} // namespace lod
