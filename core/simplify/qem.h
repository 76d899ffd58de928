// lodlab core, internal: the QSlim baseline (Garland & Heckbert 1997): vertex quadrics and the
// placement of a full edge collapse (include only from core/*.cpp).
#pragma once

#include "simplify/live_mesh.h"
#include "simplify/measure_terms.h"
#include "simplify/quadric.h"

#include <vector>

namespace lod {
namespace detail {

/// Area-weighted face quadrics, plus a heavy plane through every boundary edge, perpendicular to
/// its face (§6.1 "boundary constraints"), so that the outline is preserved.
std::vector<Quadric> vertex_quadrics(LiveMesh& mesh);

/// Pure QEM: the full edge collapse v -> w with its optimal placement (§4), the cost its quadric
/// error. Where the target may not move (locked, or a Boundary target of a Centre vertex) p = w;
/// a Boundary vertex's target stays on the segment [w, v]. `extra`, when given, is added to the
/// summed quadric: the attribute part on a mesh with attributes (attribute_quadric.h).
/// `seam_v`, `seam_w`: the vertex has more than one wedge (a UV, normal or material seam); a seam
/// is then held as an outline is: a seam target of a vertex off the seam does not move, and a
/// seam vertex's target stays on the segment [w, v], along the seam. Off the seam line, the
/// charts on its far side would extrapolate their texture coordinates past their own chart.
void qem_collapse_cost(const LiveMesh& mesh, const std::vector<Quadric>& quadrics, uint32_t v, uint32_t w,
                       const Quadric* extra, CandidateCost* out, bool seam_v = false, bool seam_w = false);

} // namespace detail
} // namespace lod
