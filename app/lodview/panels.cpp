// lodview's panels (Dear ImGui): the help overlay, the file browser and the main panel, one
// function each.
#include "lodview/panels.h"

#include "lodlab/io.h"
#include "lodlab/level_error.h"
#include "lodlab/lod_select.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace lodview {

void draw_help(bool* open) {
    if (!*open) return;
    // at the top right, clear of the panel (which opens on the left)
    ImGui::SetNextWindowPos(ImVec2(ImGui::GetIO().DisplaySize.x - 20, 20), ImGuiCond_Always, ImVec2(1, 0));
    ImGui::Begin("Keys and mouse (F1)", open, ImGuiWindowFlags_AlwaysAutoResize);
    const char* rows[][2] = {{"left drag", "orbit (turntable, or trackball: T)"},
                             {"double click", "turn about the point clicked (the pivot)"},
                             {"right drag", "pan"},
                             {"wheel", "zoom"},
                             {"1 2 3 4", "the four views of Fig. 14"},
                             {"R", "reset the camera (and fit the model)"},
                             {"W", "wireframe on/off"},
                             {"O", "orthographic / perspective"},
                             {"T", "trackball / turntable"},
                             {"E", "error map: distance to the original"},
                             {"V", "the original's edges over the level"},
                             {"A", "animate: sweep the levels"},
                             {"P", "screenshot (lodview_NNNN.png)"},
                             {"S", "save the level on screen (the format chosen in the panel)"},
                             {"+ / -", "one collapse coarser / finer"},
                             {"PageDown / PageUp", "1 % of the vertices coarser / finer"},
                             {"End / Home", "the coarsest level / full resolution"},
                             {"F1 or ?", "this help"},
                             {"Esc", "close the innermost popup; else quit (asks while building)"},
                             {"drop a file", "open it"}};
    for (auto& r : rows) {
        ImGui::TextUnformatted(r[0]);
        ImGui::SameLine(150);
        ImGui::TextUnformatted(r[1]);
    }
    ImGui::End();
}

// An ImGui-drawn file browser: directories, and the files lodview reads.
void draw_browser(Viewer& v) {
    UiState& ui = v.ui;
    if (!ui.browser) return;
    ImGui::SetNextWindowSize(ImVec2(520, 420), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("Open a mesh", &ui.browser)) {
        ImGui::End();
        return;
    }
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path dir(ui.browser_dir);
    ImGui::TextWrapped("%s", dir.string().c_str());
    if (ImGui::Button("..")) ui.browser_dir = dir.parent_path().string();
    std::vector<fs::directory_entry> entries;
    for (fs::directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec), end; !ec && it != end;
         it.increment(ec))
        entries.push_back(*it);
    std::sort(entries.begin(), entries.end(), [](const fs::directory_entry& a, const fs::directory_entry& b) {
        std::error_code e1, e2;
        bool da = a.is_directory(e1), db = b.is_directory(e2);
        return da != db ? da : a.path().filename() < b.path().filename();
    });
    ImGui::BeginChild("entries", ImVec2(0, 0), true);
    for (const fs::directory_entry& e : entries) {
        std::error_code e1;
        std::string name = e.path().filename().string();
        if (e.is_directory(e1)) {
            if (ImGui::Selectable((name + "/").c_str())) ui.browser_dir = e.path().string();
            continue;
        }
        std::string ext = lod::file_extension(name);
        if (!lod::is_mesh_extension(ext) && ext != "lodseq") continue;
        if (ImGui::Selectable(name.c_str())) {
            ui.browser = false;
            v.open(e.path().string());
        }
    }
    ImGui::EndChild();
    ImGui::End();
}

namespace {

// A combo over the method entries, each with its descriptor as a tooltip.
bool method_combo(Viewer& v, const char* label, int* index) {
    bool changed = false;
    if (ImGui::BeginCombo(label, v.entries[size_t(*index)].label.c_str())) {
        for (size_t i = 0; i < v.entries.size(); ++i) {
            if (ImGui::Selectable(v.entries[i].label.c_str(), int(i) == *index)) {
                *index = int(i);
                changed = true;
            }
            if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", v.entries[i].tooltip.c_str());
        }
        ImGui::EndCombo();
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", v.entries[size_t(*index)].tooltip.c_str());
    return changed;
}

// The file: the path box, Open, Browse and the recent files.
void file_section(Viewer& v) {
    UiState& ui = v.ui;
    bool enter = ImGui::InputText("file", ui.path, sizeof ui.path, ImGuiInputTextFlags_EnterReturnsTrue);
    ImGui::SameLine();
    if (ImGui::Button("Open") || enter) v.open(ui.path);
    ImGui::SameLine();
    if (ImGui::Button("Browse...")) {
        ui.browser = true;
        std::error_code ec;
        std::filesystem::path at = std::filesystem::absolute(ui.path, ec).parent_path();
        ui.browser_dir =
            !ec && std::filesystem::is_directory(at, ec) ? at.string() : std::filesystem::current_path(ec).string();
    }
    if (!ui.recent.empty() && ImGui::BeginCombo("recent", "recent files")) {
        std::string chosen;
        for (const std::string& r : ui.recent)
            if (ImGui::Selectable(r.c_str())) chosen = r;
        ImGui::EndCombo();
        if (!chosen.empty()) v.open(chosen);
    }
}

// The method on screen, and the blend of paper section 6 built from the weights.
void method_section(Viewer& v) {
    UiState& ui = v.ui;
    if (method_combo(v, "method", &ui.method)) {
        v.method_named = true; // a .lodseq opened later keeps this choice
        v.select(v.entries[size_t(ui.method)].method);
    }
    if (ImGui::CollapsingHeader("Blend (paper section 6)")) {
        // live: every change of a weight or of the ratio mode builds the blend it names
        // (Viewer::want_blend), shown as soon as its collapses are done
        bool changed = false;
        for (int m = 0; m < lod::kMeasureCount; ++m) {
            if (m == lod::kCanonicalMeasureCount && !ImGui::TreeNode("other readings")) break;
            changed |= ImGui::SliderFloat(lod::measure_info(lod::Measure(m)).name, &ui.weights[m], 0, 100);
            if (m == lod::kMeasureCount - 1) ImGui::TreePop();
        }
        changed |= ImGui::RadioButton("ratios: paper (Table 1)", &ui.ratio_mode, 0);
        ImGui::SameLine();
        changed |= ImGui::RadioButton("auto", &ui.ratio_mode, 1);
        if (changed) {
            lod::MethodDescriptor d;
            for (int m = 0; m < lod::kMeasureCount; ++m)
                d.weights[m] = ui.weights[m];
            d.ratio_mode = ui.ratio_mode ? lod::RatioMode::Auto : lod::RatioMode::Paper;
            v.want_blend(d);
        }
        if (!v.pending_select.empty()) {
            float progress = 0;
            for (const auto& job : v.builds.jobs())
                if (job->method.name() == v.pending_select)
                    progress = float(job->progress.load() / lodapp::BuildQueue::kCollapseShare);
            ImGui::ProgressBar(std::min(progress, 1.0f), ImVec2(-1, 0), "building the blend");
        } else {
            ImGui::TextDisabled("the blend builds as the weights move");
        }
    }
}

// The level: percentage, vertex count, the level's figures and the frame graph.
void level_section(Viewer& v) {
    UiState& ui = v.ui;
    if (ImGui::SliderFloat("percent removed", &ui.percent, 0, 99, "%.1f %%")) v.apply_level();
    if (v.current && ImGui::InputInt("vertices", &ui.vertex_target)) {
        int n = int(v.current->vertex_count);
        ui.percent = std::max(0.0f, std::min(99.0f, 100.0f * float(n - ui.vertex_target) / float(n)));
        v.apply_level();
    }
    if (v.current && !v.meshes.empty()) {
        const GpuMesh& m = *v.meshes[0];
        ImGui::Text("vertices %u  faces %u", m.replayer().vertex_count(), m.triangle_count());
        if (v.showing_placeholder())
            ImGui::Text("full resolution: the sequence is building  frame %.2f ms", ui.frame_ms);
        else
            ImGui::Text("build %.1f ms  replay %.1f us  frame %.2f ms", v.current->build_seconds * 1e3, ui.replay_us,
                        ui.frame_ms);
        ImGui::Text("error bound %.4f of the diagonal", m.replayer().error());
        const lod::ProgressiveSequence& s = m.sequence();
        if (!s.measured_normal_max.empty()) {
            ImGui::Text("normals %.1f deg max, %.2f deg mean", lod::level_normal_deviation(s, m.level(), true),
                        lod::level_normal_deviation(s, m.level(), false));
            if (ImGui::IsItemHovered())
                ImGui::SetTooltip("The angle between the full resolution's shading normals and this level's at the\n"
                                  "full resolution's sample points, measured at some levels and interpolated between");
        }
        if (!s.measured_texture_max.empty()) {
            ImGui::Text("texture %.4f max, %.5f mean of the diagonal", lod::level_texture_deviation(s, m.level(), true),
                        lod::level_texture_deviation(s, m.level(), false));
            if (ImGui::IsItemHovered())
                ImGui::SetTooltip("How far apart this level and the full resolution put the same texture coordinate\n"
                                  "(Cohen et al. 1998), measured at some levels and interpolated between");
        }
    }
    if (!ui.frame_history.empty()) {
        float sum = 0;
        for (float f : ui.frame_history)
            sum += f;
        float mean = sum / float(ui.frame_history.size());
        char overlay[64];
        std::snprintf(overlay, sizeof overlay, "%.1f ms, %.0f fps (mean of %zu)", mean,
                      mean > 0 ? 1000.0f / mean : 0.0f, ui.frame_history.size());
        ImGui::PlotLines("frame ms", ui.frame_history.data(), int(ui.frame_history.size()), 0, overlay, 0.0f, FLT_MAX,
                         ImVec2(0, 40));
    }
}

// Shading: smooth, normals, wireframe, the vertex classes and their legend.
void shading_section(Viewer& v) {
    UiState& ui = v.ui;
    // the surface: the file's look or a diagnostic view of its attributes (greyed out for bare geometry)
    ImGui::BeginDisabled(!v.scene.base.has_attributes());
    const char* surfaces[] = {"appearance", "plain", "normals", "uv checker"};
    for (int i = 0; i < 4; ++i) {
        if (i) ImGui::SameLine();
        ImGui::RadioButton(surfaces[i], &ui.shading, i);
    }
    ImGui::EndDisabled();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
        ImGui::SetTooltip("appearance: the file's base-colour textures, vertex and material colours and normals;\n"
                          "plain: one colour (smooth or flat below); normals: the file's as colours;\n"
                          "uv checker: a checker over the texture coordinates (stretch and seams show)");
    if (ImGui::Checkbox("smooth", &ui.smooth)) v.apply_level();
    // always there (greyed out without smooth), so that ticking smooth moves nothing
    ImGui::SameLine();
    ImGui::BeginDisabled(!ui.smooth);
    if (ImGui::Checkbox("full-res normals", &ui.base_normals)) v.apply_level();
    ImGui::EndDisabled();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
        ImGui::SetTooltip("Smooth shading: every level with the full-resolution mesh's vertex normals\n"
                          "(kept as attributes, as progressive meshes do) instead of the level's own");
    // the baked normal map: for a mesh with texture coordinates, in the appearance
    ImGui::SameLine();
    const bool can_map = v.meshes.empty() ? false : v.meshes[0]->has_uv();
    ImGui::BeginDisabled(!can_map);
    if (ImGui::Checkbox("normal map", &ui.normal_map)) v.bake_normal_map_once();
    ImGui::EndDisabled();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
        ImGui::SetTooltip("Appearance: every level shaded with the full-resolution surface's normals,\n"
                          "baked once into an object-space map over the texture coordinates\n"
                          "(Cohen, Olano & Manocha 1998; needs texture coordinates)");
    ImGui::SameLine();
    ImGui::Checkbox("wireframe", &ui.wireframe);
    ImGui::SameLine();
    ImGui::Checkbox("classes", &ui.classes);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Colour by vertex class, with the boundary edges drawn");
    if (ui.classes) {
        // the legend: the shader's class colours (shaders/mesh.frag) and the boundary lines
        const std::pair<ImVec4, const char*> legend[] = {{ImVec4(0.89f, 0.89f, 0.89f, 1), "Centre"},
                                                         {ImVec4(1.0f, 0.77f, 0.35f, 1), "Boundary"},
                                                         {ImVec4(0.95f, 0.35f, 0.35f, 1), "Locked"},
                                                         {ImVec4(1.0f, 0.70f, 0.0f, 1), "boundary edges"}};
        for (size_t i = 0; i < 4; ++i) {
            if (i) ImGui::SameLine();
            ImGui::ColorButton(legend[i].second, legend[i].first, ImGuiColorEditFlags_NoTooltip, ImVec2(12, 12));
            ImGui::SameLine();
            ImGui::TextUnformatted(legend[i].second);
        }
    }
}

// A glTF's skins and animations (docs/viewer.md, animation): shown only for a file that has them.
void animation_section(Viewer& v) {
    UiState& ui = v.ui;
    const lod::SceneAnimation& a = v.scene.animation;
    if (a.empty()) return;
    // the choices: none (the mesh as simplified), each clip, the rest pose
    std::vector<std::string> names = {"none (as simplified)"};
    for (size_t c = 0; c < a.clip_count(); ++c)
        names.push_back(a.clip_name(c));
    names.push_back("rest pose (skinned)");
    int choice = ui.clip < 0 ? 0 : ui.clip + 1;
    if (ImGui::BeginCombo("animation", names[size_t(choice)].c_str())) {
        for (size_t i = 0; i < names.size(); ++i)
            if (ImGui::Selectable(names[i].c_str(), int(i) == choice)) {
                ui.clip = int(i) - 1;
                ui.clip_time = 0;
            }
        ImGui::EndCombo();
    }
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Draws every level posed: morphed by the clip's morph target weights, skinned by the\n"
                          "file's joints and weights, nodes moved by the clip. The measures, the error map and\n"
                          "the boundary lines stay with the mesh at rest, as it is simplified.");
    if (ui.clip >= 0 && size_t(ui.clip) < a.clip_count()) {
        ImGui::Checkbox("play", &ui.playing);
        ImGui::SameLine();
        float t = float(ui.clip_time), d = float(a.clip_duration(size_t(ui.clip)));
        if (ImGui::SliderFloat("time (s)", &t, 0.0f, std::max(d, 1e-3f), "%.2f")) {
            ui.clip_time = double(t);
            ui.playing = false;
        }
    }
}

// The camera: the four views of Fig. 14, the up axis, fit.
void camera_section(Viewer& v) {
    UiState& ui = v.ui;
    const View views[4] = {View::AngledRight, View::Right, View::Left, View::AngledLeft};
    for (int i = 0; i < 4; ++i) {
        if (i) ImGui::SameLine();
        if (ImGui::Button(view_name(views[i]))) {
            reset_camera(ui.camera, camera_for_view(views[i]));
            ui.fit_request = true;
        }
    }
    ImGui::TextUnformatted("up");
    ImGui::SameLine();
    ImGui::RadioButton("+y", &ui.up_axis, 0);
    ImGui::SameLine();
    ImGui::RadioButton("+z", &ui.up_axis, 1);
    ImGui::SameLine();
    if (ImGui::Button("fit")) ui.fit_request = true;
}

// The mode: single, compare (its viewports) or field (its automatic LOD).
void mode_section(Viewer& v) {
    UiState& ui = v.ui;
    int mode = int(ui.mode); // ImGui's radio buttons take an int
    ImGui::RadioButton("single", &mode, 0);
    ImGui::SameLine();
    ImGui::RadioButton("compare", &mode, 1);
    ImGui::SameLine();
    ImGui::RadioButton("field", &mode, 2);
    ui.mode = ViewerMode(mode);
    if (ui.mode == ViewerMode::Compare) {
        ImGui::SliderInt("viewports", &ui.compare_count, 2, 8);
        for (int i = 0; i < ui.compare_count; ++i) {
            std::string label = "viewport " + std::to_string(i + 1);
            if (method_combo(v, label.c_str(), &ui.compare_methods[i])) v.meshes.clear(); // rebuilt at the next frame
        }
    }
    if (ui.mode == ViewerMode::Field) {
        ImGui::Checkbox("automatic LOD", &ui.auto_lod);
        ImGui::SliderFloat("tau (pixels)", &ui.tau, 0.1f, 10.0f);
        const char* sources[] = {"measured (Hausdorff)", "measured mean", "estimate", "appearance"};
        ImGui::Combo("LOD error", &ui.lod_error, sources, 4);
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("The per-level error tau is compared with: Metro's distance measured at a few\n"
                              "levels when the sequence was built, the engine's accumulated estimate, or what\n"
                              "the viewer would see (the distance, the texture deviation and the normal\n"
                              "deviation as a shading difference, in pixels)");
        if (ui.auto_lod) ImGui::SliderInt("triangle budget", &ui.budget, 0, 2000000, ui.budget ? "%d" : "off");
        if (ui.auto_lod) {
            const char* transitions[] = {"at once", "geomorph", "crossfade"};
            ImGui::Combo("level change", &ui.transition, transitions, 3);
            if (ImGui::IsItemHovered())
                ImGui::SetTooltip("What an instance does when its level changes: take the new level at once,\n"
                                  "slide each vertex to where the new level has it (a geomorph, Hoppe 1996), or\n"
                                  "draw both levels in a dither that shifts from one to the other (a crossfade)");
            if (ui.transition != 0) ImGui::SliderFloat("transition (ms)", &ui.transition_ms, 0.0f, 2000.0f, "%.0f");
        }
        if (!ui.auto_lod) ImGui::Checkbox("distance bands 0 / 60 / 90 %", &ui.bands);
        if (!ui.auto_lod && !ui.bands) ImGui::TextDisabled("every instance at the percentage above");
        if (ImGui::Button("reset field camera")) ui.field_camera = field_camera();
    }
}

// Projection, trackball, animation, the error map and overlay; screenshot and save.
void actions_section(Viewer& v) {
    UiState& ui = v.ui;
    ImGui::Checkbox("orthographic", &ui.camera.orthographic);
    ImGui::SameLine();
    bool trackball = ui.camera.trackball;
    if (ImGui::Checkbox("trackball", &trackball)) ui.camera.set_trackball(trackball);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Left drag turns the model freely (Shoemake's arcball); off, it orbits about +y");
    ImGui::SameLine();
    ImGui::Checkbox("animate", &ui.animate);
    // the error map and the overlay: always there (the scale greyed out), so nothing below moves
    ImGui::Checkbox("error map", &ui.error_map);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Each vertex coloured by its distance to the original (Metro's closest-point tree):\n"
                          "its own, and that of the original vertices closest to its triangles");
    ImGui::SameLine();
    ImGui::BeginDisabled(!ui.error_map || ui.mode == ViewerMode::Field);
    ImGui::SetNextItemWidth(110);
    ImGui::SliderFloat("red at % diag", &ui.error_scale, 0.05f, 5.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::Checkbox("overlay", &ui.overlay);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("The full-resolution mesh's edges over the level: they show where the original\n"
                          "lies outside the level (the rest is hidden behind it)");
    if (ui.error_map && ui.mode != ViewerMode::Field && !v.meshes.empty()) {
        char line[160];
        std::snprintf(line, sizeof line, "blue 0 - red %.2f %% of the diagonal; largest %.3f %% (%.0f ms)",
                      double(ui.error_scale), 100.0 * double(v.meshes[0]->max_deviation()), ui.deviation_ms);
        ImGui::TextUnformatted(line);
    } else {
        ImGui::TextDisabled(ui.mode == ViewerMode::Field && ui.error_map ? "error map: single and compare views"
                                                                         : "error map off");
    }
    if (ImGui::Button("Screenshot")) ui.screenshot = true;
    ImGui::SameLine();
    // the level on screen as a mesh file, in any format lodlab writes
    const std::vector<lod::MeshFormat>& formats = lod::mesh_formats();
    ImGui::SetNextItemWidth(70);
    if (ImGui::BeginCombo("##format", formats[size_t(ui.save_format)].extension)) {
        for (size_t i = 0; i < formats.size(); ++i)
            if (ImGui::Selectable(formats[i].extension, int(i) == ui.save_format)) ui.save_format = int(i);
        ImGui::EndCombo();
    }
    ImGui::SameLine();
    if (ImGui::Button("Save level")) ui.save_level = true;
    ImGui::SameLine();
    ImGui::TextDisabled("F1: keys");
}

// Messages: the field's figures, the status line, reading and build progress.
void status_section(Viewer& v) {
    UiState& ui = v.ui;
    if (ui.mode == ViewerMode::Field && !ui.field_stats.empty()) {
        ImGui::TextWrapped("%s", ui.field_stats.c_str());
        if (!ui.field_histogram.empty())
            ImGui::PlotHistogram("levels", ui.field_histogram.data(), int(ui.field_histogram.size()), 0,
                                 "instances by % removed, 0-100", 0.0f, FLT_MAX, ImVec2(0, 60));
    }
    ImGui::TextWrapped("%s", ui.status.c_str());
    if (v.loading()) {
        // a file is read on a thread of its own: how long so far (a reader cannot tell how far)
        double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - v.reading_since).count();
        char line[160];
        std::snprintf(line, sizeof line, "reading %.1f s", seconds);
        ImGui::ProgressBar(float(seconds - std::floor(seconds)), ImVec2(-1, 0), line);
    }
    if (v.builds.busy()) {
        // per-method progress of the background builds, last: as they finish, nothing above moves
        for (auto& job : v.builds.jobs()) {
            auto state = job->state.load();
            if (!lodapp::BuildQueue::in_flight(state)) continue;
            std::string label = job->method.name();
            if (label.size() > 24) label = label.substr(0, 21) + "...";
            label += state == lodapp::BuildQueue::State::Queued      ? " (queued)"
                     : state == lodapp::BuildQueue::State::Measuring ? " (measuring)"
                                                                     : "";
            ImGui::ProgressBar(float(job->progress.load()), ImVec2(-1, 0), label.c_str());
        }
        if (ImGui::Button("Cancel builds")) {
            v.builds.cancel();
            ui.status = "builds cancelled; the full-resolution mesh stays where a sequence is missing";
        }
    }
}

} // namespace

void draw_panel(Viewer& v) {
    UiState& ui = v.ui;
    // a wider panel at first use; it can be made wider or narrower (its corner)
    // and collapsed (its title bar), and the 3D view takes the area right of it.
    // Its height follows its content every frame (an expanded Blend section never pushes
    // Screenshot behind a scrollbar); its width is the user's, 430 px at first.
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    float width = ui.panel[2] > 0 ? ui.panel[2] : 430.0f;
    ImGui::SetNextWindowSize(ImVec2(width, 0), ImGuiCond_Always);
    // never taller than the window: past that, the panel scrolls
    ImGui::SetNextWindowSizeConstraints(ImVec2(300, 0),
                                        ImVec2(FLT_MAX, std::max(100.0f, ImGui::GetIO().DisplaySize.y - 20)));
    ImGui::Begin("lodlab");
    ImGui::PushItemWidth(-150); // room for every label
    file_section(v);
    method_section(v);
    level_section(v);
    shading_section(v);
    animation_section(v);
    camera_section(v);
    mode_section(v);
    actions_section(v);
    status_section(v);
    ImGui::PopItemWidth();
    ImVec2 at = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
    ui.panel = {at.x, at.y, size.x, size.y};
    ImGui::End();
    draw_browser(v);
}

} // namespace lodview
