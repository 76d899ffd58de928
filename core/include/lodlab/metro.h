// lodlab core: Metro-style surface distance between two meshes.
//
// Cignoni, Rocchini & Scopigno, "Metro: measuring error on simplified surfaces", Computer
// Graphics Forum 17(2), 1998. The one-sided distance from A to B is sampled on A (its vertices,
// points along its edges and area-uniform points on its faces); for each sample the distance to
// the closest point of B is found through a bounding-volume hierarchy over B's triangles. The
// symmetric (Hausdorff-style) figures are the larger of the two directions.
//
// Our reading of how the three kinds of sample combine: the mean and the RMS are surface
// integrals, so they are estimated from the area-uniform face samples alone (vertex and edge
// samples would over-weight small triangles); the maximum is taken over all samples, since
// vertices and edges are where the largest deviations of a simplified mesh usually sit.
#pragma once

#include "lodlab/closest_point.h"
#include "lodlab/mesh.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace lod {

/// Dense enough that the sampled maximum (Hausdorff) is within 2 % of a 2 M-sample run on
/// meshes up to 100 k triangles (10 samples a face read the maximum well below MeshLab's
/// Hausdorff filter; docs/evaluation.md). The mean converges far sooner; `lodlab bench` passes fewer.
constexpr size_t kDefaultMetroSamples = 1000000;

struct MetroOptions {
    /// Face samples per direction; 0: the default, max(kDefaultMetroSamples, 10 x the triangle
    /// count of the sampled mesh). Edge samples are a quarter of it, spread by length; every
    /// vertex is a sample too.
    size_t samples = 0;
    uint64_t seed = 1; ///< fixed seed: the same inputs always give the same figures
};

/// One direction: samples on `from`, distances to `to`.
struct MetroDirection {
    double mean = 0; ///< mean distance over the face samples (area-weighted)
    double rms = 0;  ///< root mean square over the face samples
    double max = 0;  ///< largest distance over all samples
    size_t vertex_samples = 0;
    size_t edge_samples = 0;
    size_t face_samples = 0;
    double area = 0; ///< surface area of the sampled mesh
    /// Fraction of the sampled area (face samples) whose face points away from the nearest
    /// triangle of the other mesh (negative dot product of the two unit normals): folded or
    /// flipped surface. lodlab's own check, not a Metro figure.
    double facing_away = 0;
};

struct MetroResult {
    MetroDirection forward;  ///< samples on the original, distances to the simplified mesh
    MetroDirection backward; ///< samples on the simplified mesh, distances to the original
    double mean = 0;         ///< max(forward.mean, backward.mean)
    double rms = 0;          ///< max(forward.rms, backward.rms)
    double max = 0;          ///< max(forward.max, backward.max): the sampled Hausdorff distance
    double diagonal = 0;     ///< bounding-box diagonal of the original (for relative figures)
    double folded_area = 0;  ///< backward.facing_away: share of the simplified surface that is folded
};

/// One-sided sampled distance from `from` to `to`. Both meshes need at least one triangle.
MetroDirection metro_direction(const Mesh& from, const Mesh& to, const MetroOptions& options = {});
/// The same against a tree built once (for many meshes measured against one).
MetroDirection metro_direction(const Mesh& from, const ClosestPointTree& to, const MetroOptions& options = {});

enum class SampleKind { Vertex, Edge, Face };
/// Receives one sample point; `face_normal` (unnormalised) is given for face samples only.
using SampleVisitor = std::function<void(const double p[3], SampleKind kind, const double* face_normal)>;

/// Metro's sample set on `from`, in a fixed order: every vertex used by a triangle, then
/// face_samples / 4 points along the edges (spread by length), then `face_samples` area-uniform
/// points on the faces (drawn from `seed`). The same inputs always give the same points.
/// Returns the surface area of `from`.
double sample_surface(const Mesh& from, size_t face_samples, uint64_t seed, const SampleVisitor& visit);

/// Symmetric comparison of a simplified mesh with its original.
MetroResult metro(const Mesh& original, const Mesh& simplified, const MetroOptions& options = {});

/// How far a level's attributes are from the original's (docs/attributes.md, measuring
/// appearance; our construction beside Metro). At `samples` area-uniform points of the original
/// (drawn from `seed`), the closest point of the level is found and there the two shading
/// normals are compared (each interpolated from its triangle's wedge normals, or the triangle's
/// own normal where a mesh has none), and the two texture coordinates, where both meshes have
/// them and the two triangles show the same base-colour image (the same bytes, wherever each
/// file keeps it), so that a tool that renumbers or merges materials is still compared; where
/// neither mesh shows a texture, where the two triangles have the same material index.
struct AttributeDeviation {
    bool shading_normals = false;   ///< both meshes had normals (else face normals were compared)
    size_t samples = 0;             ///< normal comparisons
    double normal_mean_degrees = 0; ///< mean angle between the original's and the level's normal
    double normal_p95_degrees = 0;  ///< its 95th percentile
    double normal_max_degrees = 0;
    size_t uv_samples = 0; ///< texture-coordinate comparisons (0: none made)
    double uv_mean = 0;    ///< mean distance of the texture coordinates, in UV units
    double uv_p95 = 0;
    double uv_max = 0;
};
AttributeDeviation attribute_deviation(const Mesh& original, const Mesh& level, size_t samples = 100000,
                                       uint64_t seed = 1);

/// Whether a level keeps the original's texture charts apart (docs/attributes.md, measuring
/// appearance). A chart is a set of the original's triangles joined across edges whose two ends
/// have the same texture coordinates on both sides; a level's corner lies in the charts of the
/// original's corners with its position and texture coordinate, bit for bit, or, where the
/// level moved the position (QEM's placement), with its texture coordinate alone; a texture
/// coordinate the original lacks (one QEM's attribute quadric fitted) lies in the charts whose
/// triangles hold it in texture space. A level triangle whose three corners share no chart spans
/// a seam: its texture is torn or stretched across charts. Both meshes need texture coordinates
/// (else nothing is checked).
struct SeamIntegrity {
    size_t charts = 0;        ///< the original's charts
    size_t checked = 0;       ///< level triangles whose corners all matched a corner of the original
    size_t matched_by_uv = 0; ///< of those, triangles with a corner matched by texture coordinate alone
    size_t located = 0;       ///< of those, triangles with a corner located in texture space (a new texture coordinate)
    size_t broken = 0;        ///< of those, triangles whose corners share no chart
    size_t unmatched = 0; ///< level triangles with a corner whose texture coordinate lies in no chart of the original
};
SeamIntegrity seam_integrity(const Mesh& original, const Mesh& level);

/// Per-vertex deviation of a simplified level from its original, for an error colour map
/// (lodview's). For each vertex u that a triangle of `level` uses, the largest of
///   - u's own distance to the original surface (non-zero only where the vertex has moved,
///     as QEM's do), and
///   - the distance to the level's surface of each original vertex whose closest level
///     triangle has u as a corner (the vertices a collapse removed, carried to the survivors
///     around where they were).
/// The second term is the forward direction of metro() sampled at the original's vertices
/// only, so the largest value returned never exceeds metro()'s maximum by more than rounding.
/// Vertices no triangle of `level` uses get 0. `original_tree` is a tree over `original`.
/// `level` may keep unused vertices (a Replayer's buffers): only its triangles are read.
std::vector<float> vertex_deviation(const Mesh& original, const ClosestPointTree& original_tree, const Mesh& level);

} // namespace lod
