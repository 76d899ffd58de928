// lodlab core: the connectivity checker (geometry-central's validateConnectivity in spirit).
// The engine runs it after every collapse when SimplifyOptions::check_invariants is set; tests
// run it on any replayed level.
#pragma once

#include "lodlab/mesh.h"

#include <cstdint>
#include <string>
#include <vector>

namespace lod {

/// What a collapse sequence must keep: the Euler characteristic V - E + F of the live mesh
/// (V counts vertices used by a triangle), its boundary loops (connected pieces of boundary
/// edges), and its manifold vertices.
struct TopologySummary {
    size_t vertices = 0, edges = 0, faces = 0;
    long long euler = 0;
    size_t boundary_loops = 0;
    size_t nonmanifold_vertices = 0; ///< used vertices whose fan is neither one cycle nor one path
    size_t repeated_vertex_triangles = 0;
};

/// Over the triangles of `indices` (3 per triangle) with alive[t] != 0 (alive null: all).
/// O(V + F), plus O(valence^2) per vertex for the fans unless `fans` is false (then
/// nonmanifold_vertices stays 0).
TopologySummary summarize_topology(const std::vector<uint32_t>& indices, size_t vertex_count,
                                   const uint8_t* alive = nullptr, bool fans = true);
inline TopologySummary summarize_topology(const Mesh& mesh) {
    return summarize_topology(mesh.indices, mesh.vertex_count());
}

/// What differs between two summaries of one surface in the invariants a collapse must keep:
/// empty when nothing does, else the first change in one line (Euler characteristic, boundary
/// loops, more non-manifold vertices in `after`).
std::string topology_change(const TopologySummary& before, const TopologySummary& after);

/// A level of a lodlab sequence against its (filtered) input: empty when sound, else the first
/// broken invariant in one line (a triangle with a repeated vertex, a changed Euler
/// characteristic or boundary-loop count, more non-manifold vertices than the input has).
std::string check_level(const Mesh& input, const Mesh& level);

} // namespace lod
