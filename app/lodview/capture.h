// lodview's headless captures: one picture with its JSON sidecar, and the Fig. 14 grid of
// methods by views.
#pragma once

#include "cli_support.h"
#include "lodview/gl_context.h"
#include "lodview/image.h"
#include "lodview/options.h"
#include "lodview/renderer.h"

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
/// Headless grid (--compare): rows the original and each method, columns the views.
int run_compare(const Options& options);

} // namespace lodview
