// lodlab core: the QSlim baseline (Garland & Heckbert 1997; see qem.h).
#include "simplify/qem.h"

namespace lod {
namespace detail {

std::vector<Quadric> vertex_quadrics(LiveMesh& mesh) {
    std::vector<Quadric> quadric(mesh.vertex_count, Quadric());
    size_t nt = mesh.triangle_count();
    const std::vector<Vec3>& pos = mesh.pos;
    for (size_t t = 0; t < nt; ++t) {
        const uint32_t* c = mesh.corners(uint32_t(t));
        Vec3 p0 = pos[c[0]], p1 = pos[c[1]], p2 = pos[c[2]];
        Vec3 cr = cross(p1 - p0, p2 - p0);
        double area = 0.5 * length(cr);
        if (area <= 0) continue;
        Vec3 n = normalized(cr);
        Quadric q = Quadric::plane(n, -dot(n, p0), area);
        for (int k = 0; k < 3; ++k)
            quadric[c[k]] += q;
    }
    std::vector<RingEntry> ring;
    for (uint32_t v = 0; v < mesh.vertex_count; ++v) {
        mesh.gather_ring(v, ring);
        for (const RingEntry& r : ring) {
            if (r.edge_triangles != 1 || r.vertex < v) continue;
            // the face that holds the boundary edge (v, r.vertex)
            const uint32_t* tris = mesh.adj.begin(v);
            for (uint32_t i = 0; i < mesh.adj.count(v); ++i) {
                const uint32_t* t = mesh.corners(tris[i]);
                if (!holds(t, r.vertex)) continue;
                Vec3 a = pos[v], b = pos[r.vertex];
                Vec3 fn = normalized(cross(pos[t[1]] - pos[t[0]], pos[t[2]] - pos[t[0]]));
                Vec3 edge = b - a;
                Vec3 n = normalized(cross(edge, fn));
                double weight = 1000.0 * dot(edge, edge);
                Quadric q = Quadric::plane(n, -dot(n, a), weight);
                quadric[v] += q;
                quadric[r.vertex] += q;
                break;
            }
        }
    }
    return quadric;
}

void qem_collapse_cost(const LiveMesh& mesh, const std::vector<Quadric>& quadrics, uint32_t v, uint32_t w,
                       const Quadric* extra, CandidateCost* out, bool seam_v, bool seam_w) {
    Quadric q = quadrics[v];
    q += quadrics[w];
    if (extra) q += *extra;
    const std::vector<Vec3>& pos = mesh.pos;
    Vec3 p = pos[w];
    VertexClass cv = mesh.cls[v], cw = mesh.cls[w];
    bool may_move = cw != VertexClass::Locked && !(cw == VertexClass::Boundary && cv != VertexClass::Boundary) &&
                    !(seam_w && !seam_v);
    if (may_move) {
        Vec3 candidates[3] = {pos[w], pos[v], 0.5 * (pos[v] + pos[w])};
        double best = kInf;
        Vec3 opt;
        if (cv == VertexClass::Boundary || seam_v) {
            // A boundary collapse keeps the outline on the old outline: the optimum is sought on
            // the segment [w, v] only (docs/engine.md, legality: boundaries are kept).
            if (q.segment_optimum(pos[w], pos[v], &opt)) {
                best = q.error(opt);
                p = opt;
            }
        } else if (q.optimum(&opt) && length(opt - 0.5 * (pos[v] + pos[w])) < 2.0 * length(pos[v] - pos[w]) + 1e-12) {
            best = q.error(opt);
            p = opt;
        }
        for (Vec3 c : candidates) {
            double e = q.error(c);
            if (e < best) {
                best = e;
                p = c;
            }
        }
    }
    out->total = q.error(p);
    out->per = {};
    out->per[int(Measure::QEM)] = out->total;
    out->placement = p;
}

} // namespace detail
} // namespace lod
