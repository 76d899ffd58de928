// lodlab core: vertex classification (Ng & Wong §3 step 1).
#pragma once

#include "lodlab/mesh.h"

#include <cstdint>
#include <utility>
#include <vector>

namespace lod {

/// Paper §3: "Each Centre vertex is surrounded by a complete triangles-fan. The vertices with
/// incomplete triangles-fan are classified as Boundary vertices." Anything else (pinched
/// vertices, non-manifold edges, inconsistent orientation around the vertex) is Locked: never
/// removed.
enum class VertexClass : uint8_t { Centre = 0, Boundary = 1, Locked = 2 };

struct Classification {
    std::vector<VertexClass> classes; ///< one per vertex
    size_t centre_count = 0;
    size_t boundary_count = 0;
    size_t locked_count = 0;
    size_t boundary_edge_count = 0;
};

/// A vertex with more incident triangles than this is locked by classify_vertices: every
/// measure's evaluation is O(valence^2), and so is collapsing onto a hub, which would let one
/// pathological vertex stall the whole run.
constexpr uint32_t kMaxFanTriangles = 512;

/// O(V + F). Classifies every vertex of a filtered mesh.
Classification classify_vertices(const Mesh& mesh);

/// How far the engine's collapses can go on a mesh, whatever the measure or the legality options
/// (docs/engine.md, legality). No collapse removes a Locked vertex or joins or splits pieces; a closed piece keeps
/// at least 4 vertices (the link condition refuses every collapse of a tetrahedron) and a piece
/// with a boundary at least 3 (no 3-edge boundary loop vanishes); a vertex in no triangle stays.
/// An upper bound on the reach: geometry and topology may stop a run sooner.
struct ReachBound {
    size_t pieces = 0;         ///< connected through shared vertices of triangles
    size_t floor_vertices = 0; ///< sum over pieces of min(size, max(locked in it, 4 closed / 3 open))
    double max_percent = 0;    ///< 100 (V - floor) / V: no level removes a larger share of the vertices
};

/// O(V + F log F). `classes` from classify_vertices(mesh).
ReachBound reach_bound(const Mesh& mesh, const Classification& classes);

/// The class of vertex v from its `count` incident triangles `tris` (ids into the corner array
/// `tri`): the directed link edges (a -> b) of the triangles (v, a, b) must form one cycle
/// (Centre) or one path (Boundary). A fan of more than `max_fan` triangles is Locked. `links`
/// is scratch.
VertexClass classify_fan(uint32_t v, const uint32_t* tris, uint32_t count, const std::vector<uint32_t>& tri,
                         std::vector<std::pair<uint32_t, uint32_t>>& links, uint32_t max_fan = kMaxFanTriangles);

} // namespace lod
