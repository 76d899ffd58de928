// lodlab core: vertex classification (Ng & Wong §3 step 1).
#pragma once

#include "mesh.h"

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

/// The class of vertex v from its `count` incident triangles `tris` (ids into the corner array
/// `tri`): the directed link edges (a -> b) of the triangles (v, a, b) must form one cycle
/// (Centre) or one path (Boundary). A fan of more than `max_fan` triangles is Locked. `links`
/// is scratch.
VertexClass classify_fan(uint32_t v, const uint32_t* tris, uint32_t count, const std::vector<uint32_t>& tri,
                         std::vector<std::pair<uint32_t, uint32_t>>& links, uint32_t max_fan = kMaxFanTriangles);

} // namespace lod
