// lodlab core: the connectivity checker (see checker.h).
#include "simplify/checker.h"
#include "lodlab/classify.h"
#include "simplify/adjacency.h"

namespace lod {

TopologySummary summarize_topology(const std::vector<uint32_t>& indices, size_t vertex_count, const uint8_t* alive,
                                   bool fans) {
    TopologySummary s;
    size_t nt = indices.size() / 3;
    // The live triangles only, so that the adjacency and the fans see nothing else.
    std::vector<uint32_t> live;
    live.reserve(indices.size());
    for (size_t t = 0; t < nt; ++t) {
        if (alive && !alive[t]) continue;
        const uint32_t* c = &indices[3 * t];
        if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) ++s.repeated_vertex_triangles;
        live.insert(live.end(), c, c + 3);
    }
    s.faces = live.size() / 3;
    detail::Adjacency adj;
    adj.build(live, vertex_count);
    detail::DisjointSets loops(vertex_count);
    std::vector<uint8_t> on_boundary(vertex_count, 0);
    std::vector<detail::RingEntry> ring;
    detail::VertexMarks marks;
    marks.resize(vertex_count);
    std::vector<std::pair<uint32_t, uint32_t>> links;
    for (uint32_t v = 0; v < vertex_count; ++v) {
        if (adj.count(v) == 0) continue;
        ++s.vertices;
        detail::collect_ring(adj, live, v, marks, ring);
        for (const detail::RingEntry& r : ring) {
            if (r.vertex > v) ++s.edges;
            if (r.edge_triangles == 1) {
                on_boundary[v] = 1;
                loops.unite(v, r.vertex);
            }
        }
        if (fans && classify_fan(v, adj.begin(v), adj.count(v), live, links, UINT32_MAX) == VertexClass::Locked)
            ++s.nonmanifold_vertices;
    }
    for (uint32_t v = 0; v < vertex_count; ++v)
        if (on_boundary[v] && loops.find(v) == v) ++s.boundary_loops;
    s.euler = (long long)s.vertices - (long long)s.edges + (long long)s.faces;
    return s;
}

std::string topology_change(const TopologySummary& a, const TopologySummary& b) {
    if (a.euler != b.euler)
        return "Euler characteristic changed from " + std::to_string(a.euler) + " to " + std::to_string(b.euler);
    if (a.boundary_loops != b.boundary_loops)
        return "boundary loops changed from " + std::to_string(a.boundary_loops) + " to " +
               std::to_string(b.boundary_loops);
    if (b.nonmanifold_vertices > a.nonmanifold_vertices)
        return "non-manifold vertices grew from " + std::to_string(a.nonmanifold_vertices) + " to " +
               std::to_string(b.nonmanifold_vertices);
    return "";
}

std::string check_level(const Mesh& input, const Mesh& level) {
    TopologySummary a = summarize_topology(input), b = summarize_topology(level);
    if (b.repeated_vertex_triangles > 0)
        return std::to_string(b.repeated_vertex_triangles) + " triangle(s) with a repeated vertex";
    return topology_change(a, b);
}

} // namespace lod
