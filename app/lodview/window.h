// lodview's interactive window.
#pragma once

#include "lodview/options.h"

namespace lodview {

/// The interactive window (GLFW + Dear ImGui). With no display it falls back to a headless
/// screenshot of the same scene. Returns the process exit code.
int run_window(const Options& options);

} // namespace lodview
