// lodlab core: the engine's live mesh and adjacency (see live_mesh.h).
#include "live_mesh.h"

#include <cmath>
#include <limits>

namespace lod {
namespace detail {

void Adjacency::build(const std::vector<uint32_t>& tri, size_t vertex_count) {
    tri_ = &tri;
    begin_.assign(vertex_count, 0);
    count_.assign(vertex_count, 0);
    capacity_.assign(vertex_count, 0);
    where_.assign(tri.size(), 0);
    for (uint32_t v : tri)
        ++capacity_[v];
    size_t offset = 0;
    for (size_t v = 0; v < vertex_count; ++v) {
        begin_[v] = offset;
        offset += capacity_[v];
    }
    arena_.assign(offset + vertex_count / 4 + 16, 0);
    for (size_t c = 0; c < tri.size(); ++c) {
        uint32_t v = tri[c];
        where_[c] = count_[v];
        arena_[begin_[v] + count_[v]++] = uint32_t(c / 3);
    }
}

void Adjacency::append(uint32_t v, uint32_t t) {
    if (count_[v] == capacity_[v]) {
        uint32_t cap = std::max<uint32_t>(4, capacity_[v] * 2);
        size_t at = arena_.size();
        arena_.resize(at + cap);
        std::copy(arena_.begin() + begin_[v], arena_.begin() + begin_[v] + count_[v], arena_.begin() + at);
        begin_[v] = at;
        capacity_[v] = cap;
    }
    where_[corner(t, v)] = count_[v];
    arena_[begin_[v] + count_[v]++] = t;
}

void collect_ring(const Adjacency& adj, const std::vector<uint32_t>& tri, uint32_t v, VertexMarks& marks,
                  std::vector<RingEntry>& ring) {
    ring.clear();
    uint32_t e = marks.next();
    const uint32_t* tris = adj.begin(v);
    for (uint32_t i = 0; i < adj.count(v); ++i) {
        const uint32_t* t = &tri[3 * tris[i]];
        for (int k = 0; k < 3; ++k) {
            uint32_t x = t[k];
            if (x == v) continue;
            if (marks.mark[x] != e) {
                marks.mark[x] = e;
                marks.slot[x] = uint32_t(ring.size());
                ring.push_back({x, 0});
            }
            ++ring[marks.slot[x]].edge_triangles;
        }
    }
}

void LiveMesh::init(const Mesh& mesh, std::vector<VertexClass> classes) {
    vertex_count = mesh.vertex_count();
    tri = mesh.indices;
    tri_alive.assign(triangle_count(), 1);
    vertex_alive.assign(vertex_count, 1);
    cls = std::move(classes);
    marks.resize(vertex_count);

    // SPEC §4: costs are computed on the mesh scaled to a unit bounding-box diagonal.
    constexpr double kInf = std::numeric_limits<double>::infinity();
    double lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};
    for (size_t i = 0; i < vertex_count; ++i)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], double(mesh.positions[3 * i + k]));
            hi[k] = std::max(hi[k], double(mesh.positions[3 * i + k]));
        }
    centre = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
    double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                            (hi[2] - lo[2]) * (hi[2] - lo[2]));
    scale = diag > 0 ? diag : 1.0;
    pos.resize(vertex_count);
    for (size_t i = 0; i < vertex_count; ++i) {
        Vec3 p{mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2]};
        pos[i] = (1.0 / scale) * (p - centre);
    }
    adj.build(tri, vertex_count);
    tri_geometry.resize(triangle_count());
    for (size_t t = 0; t < triangle_count(); ++t)
        update_triangle(uint32_t(t));
}

} // namespace detail
} // namespace lod
