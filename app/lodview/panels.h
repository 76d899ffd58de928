// lodview's panels, drawn each frame between ImGui::NewFrame and ImGui::Render.
#pragma once

#include "lodview/viewer.h"

namespace lodview {

/// The key and mouse help (F1 or ?), while *open.
void draw_help(bool* open);
/// The file browser, while v.ui.browser; opens the file chosen.
void draw_browser(Viewer& v);
/// The main panel: file, method, blend, level, shading, mode, stats; then the browser.
void draw_panel(Viewer& v);

} // namespace lodview
