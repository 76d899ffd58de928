// lodlab core: choosing a level by projected screen-space error (docs/viewer.md, automatic LOD).
#pragma once

#include "lodlab/sequence.h"

namespace lod {

/// Which per-level error the selector projects to the screen.
enum class LodError {
    Measured,     ///< the measured Hausdorff distance (level_error.h); the estimate when unmeasured
    MeasuredMean, ///< the measured mean distance; the estimate when unmeasured
    Estimate,     ///< the engine's accumulated deviation estimate (ProgressiveSequence::deviation)
    /// What the viewer would see (appearance_error_pixels): the measured distance, the measured
    /// texture deviation, and the measured normal deviation turned into a shading difference
    Appearance,
};

/// The largest change of a displayed colour channel (0..1, gamma-encoded) that turning a surface
/// normal by `degrees` can make under lodview's light (shaders/mesh.frag): linear colour
/// b (0.18 + 0.62 max(n.l, 0) + 0.25 max(n.v, 0)) for a base colour b <= 1, encoded as c^(1/2.2).
/// Each clamped dot product moves by at most the chord between the normals, 2 sin(theta / 2), so
/// the linear colour by at most 0.87 b 2 sin(theta / 2); the encoding is concave, so the
/// displayed change is largest at the darkest colour, 0.18 b, and at b = 1 (its scaling,
/// b^(1/2.2), is at most 1): (0.18 + 1.74 sin(theta / 2))^(1/2.2) - 0.18^(1/2.2). A bound, not
/// an estimate.
double shading_difference(double degrees);

/// The display step below which a difference is not counted (the field's comparison, 8/255).
constexpr double kVisibleShadingStep = 8.0 / 255.0;

/// Level k's error as the viewer would see it, in pixels, for an object whose bounding-box
/// diagonal spans `pixels_per_diagonal` (docs/viewer.md, appearance-aware selection; our model):
/// the largest of
///  - the measured distance (level_error.h) in pixels;
///  - the measured mean texture deviation in pixels (a texel that moves d moves d on screen);
///  - the shading difference of the measured mean normal deviation (shading_difference), in
///    display steps of kVisibleShadingStep, one step counting as one pixel, times the share of
///    a pixel the level's facets cover: facets smaller than a pixel blend several normals into
///    one pixel, and their errors average out. A facet is taken as diagonal / sqrt(triangles).
/// Non-decreasing in k. Without normal or texture readings those terms are 0.
double appearance_error_pixels(const ProgressiveSequence& seq, size_t k, double pixels_per_diagonal);

/// "measured", "mean" or "estimate"; false for anything else.
bool parse_lod_error(const std::string& text, LodError* out);
const char* lod_error_name(LodError source);

/// Per collapse, the non-decreasing error `source` names (relative to the diagonal).
const std::vector<float>& lod_errors(const ProgressiveSequence& seq, LodError source);
/// The error of level k (0 at level 0).
float lod_error_at(const ProgressiveSequence& seq, size_t k, LodError source);

/// Coarsest level whose error, projected to the screen, stays within `tau_pixels`. The
/// conservative bound (`error`) is far too loose for this: on flat regions it counts every
/// vertex slide as error. `pixels_per_diagonal`: how many pixels the object's bounding-box
/// diagonal spans at its distance. O(log n).
size_t coarsest_level_within(const ProgressiveSequence& seq, double pixels_per_diagonal, double tau_pixels,
                             LodError source = LodError::Measured);

/// The same with hysteresis, so that a level never flickers: refine at once when the current
/// level's projected error exceeds tau; coarsen only to a level whose error stays within
/// tau / `hysteresis` (default 1.25). With a still camera the answer is a fixed point after
/// one call.
size_t select_level(const ProgressiveSequence& seq, double pixels_per_diagonal, double tau_pixels, size_t current_level,
                    LodError source = LodError::Measured, double hysteresis = 1.25);

/// Triangle-budget mode: the smallest tau for which the coarsest levels within tau
/// of every instance draw at most `budget` triangles together, found by bisection on log tau
/// (projected error and triangle counts are both monotone in the level). `pixels_per_diagonal`
/// holds one entry per instance; `levels` gets each one's level. When even the coarsest levels
/// exceed the budget, those are returned with tau = infinity. O(iterations x n log L).
double levels_for_budget(const ProgressiveSequence& seq, const std::vector<double>& pixels_per_diagonal, size_t budget,
                         std::vector<size_t>* levels, LodError source = LodError::Measured);

} // namespace lod
