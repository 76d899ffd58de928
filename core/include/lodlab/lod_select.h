// lodlab core: choosing a level by projected screen-space error (docs/viewer.md, automatic LOD).
#pragma once

#include "lodlab/sequence.h"

namespace lod {

/// Which per-level error the selector projects to the screen.
enum class LodError {
    Measured,     ///< the measured Hausdorff distance (level_error.h); the estimate when unmeasured
    MeasuredMean, ///< the measured mean distance; the estimate when unmeasured
    Estimate,     ///< the engine's accumulated deviation estimate (ProgressiveSequence::deviation)
};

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
