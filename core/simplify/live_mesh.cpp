// lodlab core: the engine's live mesh (see live_mesh.h).
#include "simplify/live_mesh.h"

#include <cmath>
#include <limits>

namespace lod {
namespace detail {

void LiveMesh::init(const Mesh& mesh, std::vector<VertexClass> classes) {
    vertex_count = mesh.vertex_count();
    tri = mesh.indices;
    tri_alive.assign(triangle_count(), 1);
    vertex_alive.assign(vertex_count, 1);
    cls = std::move(classes);
    marks.resize(vertex_count);

    // docs/measures.md, the blend: costs are computed on the mesh scaled to a unit bounding-box diagonal.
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
