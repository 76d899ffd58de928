// lodview's headless captures: one picture with its JSON sidecar, and the Fig. 14 grid of
// methods by views.
#pragma once

#include "cli_support.h"
#include "lodview/gl_context.h"
#include "lodview/image.h"
#include "lodview/options.h"
#include "lodview/renderer.h"

#include <cmath>
#include <memory>
#include <string>

namespace lodview {

struct Headless {
    std::unique_ptr<HeadlessContext> context;
    Renderer renderer;
    OffscreenTarget target;
    Headless(const std::string& backend, int width, int height) : context(HeadlessContext::create(backend)) {
        renderer.create();
        target.create(width, height);
    }
};

/// One frame of `mesh` into `target`, read back.
Image render_tile(Renderer& renderer, OffscreenTarget& target, const GpuMesh& mesh, const Camera& camera,
                  const DrawStyle& style);
/// {"yaw": ..., "pitch": ..., "distance": ..., "fov_y": ...}
lodapp::JsonValue camera_json(const Camera& camera);

/// Headless single capture: PNG plus JSON sidecar. Returns the process exit code.
int run_capture(const Options& options);
/// The difference between two frames of one camera, over the pixels covered in either
/// (docs/viewer.md, the appearance error).
struct AppearanceDifference {
    size_t covered = 0;    ///< pixels covered in either frame
    size_t differing = 0;  ///< of those, differing by more than 8/255 in a channel
    size_t silhouette = 0; ///< of those, covered in one frame only
    double squared = 0;    ///< sum over those pixels and the 3 channels of the squared difference (0..1 units)
    double rmse() const { return covered ? std::sqrt(squared / (3.0 * double(covered))) : 0.0; }
    double differing_fraction() const { return covered ? double(differing) / double(covered) : 0.0; }
    double silhouette_fraction() const { return covered ? double(silhouette) / double(covered) : 0.0; }
};
AppearanceDifference compare_frames(const Image& reference, const std::vector<unsigned char>& reference_covered,
                                    const Image& frame, const std::vector<unsigned char>& frame_covered);

/// Headless appearance error (--reference-mesh): the reference and the mesh (as it is, or the
/// level --percent or --faces asks for) drawn with one camera in the reference's frame from
/// each view; the RMSE over the covered pixels, per view and pooled. Returns the exit code.
int run_appearance(const Options& options);
/// Headless grid (--compare): rows the original and each method, columns the views.
int run_compare(const Options& options);

} // namespace lodview
