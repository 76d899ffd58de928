// lodlab core: vertex classification (Ng & Wong §3 step 1; see classify.h).
#include "lodlab/classify.h"
#include "simplify/adjacency.h"

#include <algorithm>

namespace lod {

VertexClass classify_fan(uint32_t v, const uint32_t* tris, uint32_t count, const std::vector<uint32_t>& tri,
                         std::vector<std::pair<uint32_t, uint32_t>>& links, uint32_t max_fan) {
    links.clear();
    if (count > max_fan) return VertexClass::Locked;
    for (uint32_t i = 0; i < count; ++i) {
        const uint32_t* t = &tri[3 * tris[i]];
        int k = detail::corner_of(t, v);
        links.emplace_back(t[(k + 1) % 3], t[(k + 2) % 3]);
    }
    if (links.empty()) return VertexClass::Locked;
    // Each link vertex may start at most one link edge and end at most one.
    size_t n = links.size();
    size_t starts_without_end = 0, ends_without_start = 0;
    uint32_t path_start = links[0].first;
    for (size_t i = 0; i < n; ++i) {
        size_t as_start = 0, as_end = 0, other_start = 0, other_end = 0;
        for (size_t j = 0; j < n; ++j) {
            if (links[j].first == links[i].first) ++as_start;
            if (links[j].second == links[i].first) ++as_end;
            if (links[j].second == links[i].second) ++other_end;
            if (links[j].first == links[i].second) ++other_start;
        }
        if (as_start != 1 || other_end != 1 || as_end > 1 || other_start > 1) return VertexClass::Locked;
        if (as_end == 0) {
            ++starts_without_end;
            path_start = links[i].first;
        }
        if (other_start == 0) ++ends_without_start;
    }
    if (starts_without_end > 1 || starts_without_end != ends_without_start) return VertexClass::Locked;
    // Walk from the start; one chain must visit every link edge (else two fans: pinched).
    size_t visited = 0;
    uint32_t current = path_start;
    for (size_t step = 0; step < n; ++step) {
        size_t next = n;
        for (size_t j = 0; j < n; ++j)
            if (links[j].first == current) next = j;
        if (next == n) break;
        ++visited;
        current = links[next].second;
        if (current == path_start) break;
    }
    if (visited != n) return VertexClass::Locked;
    return starts_without_end == 0 ? VertexClass::Centre : VertexClass::Boundary;
}

Classification classify_vertices(const Mesh& mesh) {
    detail::Adjacency adj;
    adj.build(mesh.indices, mesh.vertex_count());
    Classification c;
    c.classes.resize(mesh.vertex_count());
    std::vector<std::pair<uint32_t, uint32_t>> links;
    std::vector<uint32_t> neighbours;
    for (uint32_t v = 0; v < mesh.vertex_count(); ++v) {
        c.classes[v] = classify_fan(v, adj.begin(v), adj.count(v), mesh.indices, links);
        if (c.classes[v] == VertexClass::Centre)
            ++c.centre_count;
        else if (c.classes[v] == VertexClass::Boundary)
            ++c.boundary_count;
        else
            ++c.locked_count;
        // Boundary edges (v, x), x > v: x appears in exactly one of v's triangles. O(k log k).
        neighbours.clear();
        const uint32_t* tris = adj.begin(v);
        for (uint32_t i = 0; i < adj.count(v); ++i)
            for (int k = 0; k < 3; ++k)
                if (mesh.indices[3 * tris[i] + k] != v) neighbours.push_back(mesh.indices[3 * tris[i] + k]);
        std::sort(neighbours.begin(), neighbours.end());
        for (size_t i = 0; i < neighbours.size();) {
            size_t j = i;
            while (j < neighbours.size() && neighbours[j] == neighbours[i])
                ++j;
            if (j - i == 1 && neighbours[i] > v) ++c.boundary_edge_count;
            i = j;
        }
    }
    return c;
}

ReachBound reach_bound(const Mesh& mesh, const Classification& classes) {
    ReachBound out;
    size_t nv = mesh.vertex_count(), nt = mesh.triangle_count();
    if (nv == 0) return out;
    detail::DisjointSets pieces(nv); // through the corners of each triangle
    std::vector<uint8_t> used(nv, 0);
    for (size_t t = 0; t < nt; ++t) {
        const uint32_t* c = &mesh.indices[3 * t];
        for (int k = 0; k < 3; ++k)
            used[c[k]] = 1;
        pieces.unite(c[1], c[0]);
        pieces.unite(c[2], c[0]);
    }
    // a piece is open when one of its edges lies in a single triangle
    std::vector<std::pair<uint32_t, uint32_t>> edges = sorted_edges(mesh);
    std::vector<uint8_t> open(nv, 0);
    for (size_t i = 0; i < edges.size();) {
        size_t j = i;
        while (j < edges.size() && edges[j] == edges[i])
            ++j;
        if (j - i == 1) open[pieces.find(edges[i].first)] = 1;
        i = j;
    }
    std::vector<size_t> size(nv, 0), locked(nv, 0);
    for (uint32_t v = 0; v < nv; ++v) {
        if (!used[v]) {
            ++out.floor_vertices; // in no triangle: never removed
            continue;
        }
        uint32_t r = pieces.find(v);
        ++size[r];
        locked[r] += classes.classes[v] == VertexClass::Locked;
    }
    for (uint32_t r = 0; r < nv; ++r) {
        if (!size[r]) continue;
        ++out.pieces;
        size_t least = open[r] ? 3 : 4;
        out.floor_vertices += std::min(size[r], std::max(locked[r], least));
    }
    out.max_percent = 100.0 * double(nv - out.floor_vertices) / double(nv);
    return out;
}

} // namespace lod
