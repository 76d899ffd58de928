// lodlab core: a measured surface distance per level, for automatic LOD.
//
// The engine's per-collapse deviation (ProgressiveSequence::deviation) is an accumulated
// estimate; against Metro it comes out several times too high, so a screen-space tolerance of
// τ pixels chose levels far finer than τ needed. Here the real distance is measured at a few
// levels when a sequence is built — Metro's sampled symmetric Hausdorff distance and its mean
// (Cignoni et al. 1998, see metro.h), between the base mesh and the replayed level — and stored
// in the .lodseq. Between two measured levels the error follows the shape of the estimate,
// rescaled to pass through both measurements (our construction; docs/viewer.md, automatic LOD).
//
// Beside the distance, each measured level gets its normal deviation: at the base's face
// samples, the angle between the base's shading normal and the level's at its closest point
// (Cohen, Olano & Manocha 1998 bound it; here it is sampled, as Metro samples the distance). The
// shading normals are the ones lodview draws every level with: the file's wedge normals,
// interpolated over each triangle, or, for a mesh without normals, the full-resolution mesh's
// smooth (area-weighted) vertex normals carried by each vertex to every level (docs/viewer.md,
// appearance error).
//
// A mesh with texture coordinates also gets its texture deviation (Cohen, Olano & Manocha 1998):
// how far apart in space the level and the base put the same texture coordinates. At the level
// point closest to each base face sample, its texture coordinate is found on the base (in a
// triangle of the same material; the nearest such point where charts overlap) and the distance
// between the two points taken; largest and mean, relative to the diagonal.
#pragma once

#include "lodlab/lodseq.h"
#include "lodlab/metro.h"
#include "lodlab/sequence.h"

#include <array>
#include <functional>
#include <memory>

namespace lod {

namespace detail {
class UvLocator;
}

struct LevelErrorOptions {
    /// Face samples per direction and level; edges get a quarter of it; every vertex of the
    /// level is a sample, and of the base mesh up to this many (every k-th vertex). On the
    /// Stanford bunny the default's sampled maximum came out 0.71-1.00 (median 0.95) of a
    /// 1 M-sample `lodlab metro` run (docs/results.md); a sampled maximum is never high.
    size_t samples = 10000;
    /// Measured levels: the first whose triangle count falls below base / step^j, j = 1, 2, ...,
    /// and the last level.
    double step = 2.0;
    uint64_t seed = 1;
};

/// Measures levels of any sequence of one base mesh: the base's samples and its closest-point
/// tree are made once. measure() is const and may run on several threads at once.
/// A base with texture coordinates must outlive its meter (the texture deviation reads it).
class LevelErrorMeter {
public:
    explicit LevelErrorMeter(const Mesh& base, const LevelErrorOptions& options = {});
    ~LevelErrorMeter();

    struct Reading {
        double max = 0;             ///< sampled symmetric Hausdorff distance, relative to the base's diagonal
        double mean = 0;            ///< larger of the two directions' face-sample means, relative too
        double normal_max = 0;      ///< largest angle between the two shading normals, degrees
        double normal_mean = 0;     ///< their mean angle, degrees
        double texture_max = 0;     ///< largest texture deviation, relative to the diagonal (0 without UVs)
        double texture_mean = 0;    ///< its mean
        size_t texture_samples = 0; ///< samples whose texture coordinate was found on the base
    };
    /// `vertices_on_base`: every vertex of `level` is a vertex of the base (true of every
    /// measure's levels but pure QEM's), so its vertex samples are at distance 0 and skipped.
    /// `base_vertex` (optional): the base vertex of each of the level's vertices (a sequence's
    /// vertex_order), which carries the base's smooth normals to a level without wedge normals;
    /// without it such a level is compared by its own face normals.
    Reading measure(const Mesh& level, bool vertices_on_base = false, const uint32_t* base_vertex = nullptr) const;
    const LevelErrorOptions& options() const { return options_; }
    /// The base has texture coordinates: readings include the texture deviation.
    bool measures_texture() const { return uv_locator_ != nullptr; }

private:
    LevelErrorOptions options_;
    std::unique_ptr<ClosestPointTree> base_tree_;
    std::vector<double> base_points_; ///< 3 per sample of the base mesh
    size_t base_face_begin_ = 0;      ///< first face sample (the ones that count for the mean)
    double diagonal_ = 1;
    /// The shading normal of triangle t of `m` at barycentric weights b (unit; 0 if degenerate);
    /// `base_vertex` as measure() takes it, or, for the base itself, `is_base`.
    std::array<double, 3> shading_normal(const Mesh& m, size_t t, const std::array<double, 3>& b,
                                         const uint32_t* base_vertex, bool is_base) const;
    /// The distance from the point of triangle t of `level` at weights b to the base's point with
    /// its texture coordinate (the nearest, where several hold it); -1 where none does.
    double texture_distance(const Mesh& level, size_t t, const std::array<double, 3>& b) const;
    std::vector<float> base_normals_;               ///< 3 per face sample: the base's unit shading normal there
    std::vector<float> vertex_normals_;             ///< 3 per base vertex, unit: its smooth normal (no wedge normals)
    const Mesh* textured_base_ = nullptr;           ///< the base, when it has texture coordinates
    std::unique_ptr<detail::UvLocator> uv_locator_; ///< its triangles by texture coordinate
};

/// The levels measure_levels() measures, increasing, ending with the last level (none when the
/// sequence has no collapse).
std::vector<size_t> levels_to_measure(const ProgressiveSequence& seq, double step);

/// Replays `seq` through its measured levels and stores the readings (measured_levels,
/// measured_max, measured_mean) and the per-level errors derived from them. `progress` gets the
/// fraction done after each level; returning false stops and leaves `seq` unmeasured (returns
/// false). With `threads` above 1 the levels are measured that many at once, each thread
/// replaying its own copy of the sequence; the readings are the same for any thread count, and
/// `progress` is called from one thread at a time.
bool measure_levels(const LevelErrorMeter& meter, const Mesh& base, ProgressiveSequence* seq,
                    const std::function<bool(double)>& progress = {}, unsigned threads = 1);

/// The normal deviation of level k (degrees; max or mean): 0 at level 0, the running maximum of
/// the readings at measured levels, linear in the level between them, the last reading past the
/// last; 0 when the sequence holds none.
double level_normal_deviation(const ProgressiveSequence& seq, size_t level, bool max);
/// The same for the texture deviation (relative to the diagonal).
double level_texture_deviation(const ProgressiveSequence& seq, size_t level, bool max);

/// Fills seq->lod_max and seq->lod_mean (one entry per collapse) from the stored readings: the
/// readings made non-decreasing (a running maximum), level 0 at zero, and between two measured
/// levels the deviation estimate's shape rescaled through both (linear in the level where the
/// estimate is flat). Clears them when the sequence holds no reading. measure_levels() calls it;
/// call it after reading a .lodseq.
void derive_level_errors(ProgressiveSequence* seq);
/// The same for every sequence of a file.
void derive_level_errors(LodFile* file);

} // namespace lod
