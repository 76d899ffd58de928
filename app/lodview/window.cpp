// lodview window mode: GLFW + glad + Dear ImGui (set-up order as in ImGui's GLFW/OpenGL3
// example: error callback, window, loader, backends; per frame poll, new frame, UI, render,
// swap; shutdown in reverse).
#include "lodview/window.h"

#include "cli_support.h"
#include "lodlab/io.h"
#include "lodlab/lod_select.h"
#include "lodview/capture.h"
#include "lodview/gl_context.h"
#include "lodview/image.h"
#include "lodview/input_queue.h"
#include "lodview/panels.h"
#include "lodview/viewer.h"

#include <GLFW/glfw3.h>
#include <glm/gtc/matrix_transform.hpp>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <imgui_internal.h> // ClosePopupToLevel: Esc closes an open combo

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <thread>

namespace lodview {

namespace {

// The framebuffer as an Image (top row first).
Image read_framebuffer(int w, int h) {
    Image img;
    img.width = w;
    img.height = h;
    std::vector<unsigned char> rgba(size_t(w) * h * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    img.rgb.resize(size_t(w) * h * 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c)
                img.rgb[(size_t(y) * w + x) * 3 + c] = rgba[(size_t(h - 1 - y) * w + x) * 4 + c];
    return img;
}

void write_window_capture(const std::string& path, Viewer& v, const Options& o, int w, int h,
                          const std::array<int, 3>& view, long long frames_while_building,
                          long long frames_while_reading, long long frames_scripted) {
    write_png(path, read_framebuffer(w, h));
    lodapp::JsonValue list = lodapp::JsonValue::array();
    size_t n = v.ui.mode == ViewerMode::Compare ? std::min(v.meshes.size(), size_t(v.ui.compare_count))
                                                : std::min<size_t>(1, v.meshes.size());
    for (size_t i = 0; i < n; ++i) {
        const GpuMesh& m = *v.meshes[i];
        int e = v.ui.mode == ViewerMode::Compare ? v.shown[i] : v.ui.method;
        lodapp::Json j;
        j.str("method", v.entries[size_t(e)].method.name())
            .str("label", v.entries[size_t(e)].label)
            .integer("level", (long long)m.level())
            .integer("faces", m.triangle_count())
            .num("error", m.replayer().error())
            .boolean("measured", m.sequence().measured()); // its measured error has arrived
        if (v.ui.error_map) j.num("max_deviation", m.max_deviation());
        list.push_back(j.json());
    }
    lodapp::Json j;
    j.str("mesh", o.mesh)
        .str("mode", v.ui.mode == ViewerMode::Compare ? "compare"
                     : v.ui.mode == ViewerMode::Field ? "field"
                                                      : "single")
        .integer("width", w)
        .integer("height", h)
        .value("view", std::vector<int>{view[0], 0, view[1], view[2]}) // the 3D view: x, y, width, height
        .num("percent", v.ui.percent)
        .boolean("wireframe", v.ui.wireframe)
        .boolean("classes", v.ui.classes)
        .boolean("smooth", v.ui.smooth)
        .str("shading", shading_name(Shading(v.ui.shading)))
        .str("normals", v.ui.base_normals ? "base" : "level")
        .boolean("normal_map", v.ui.normal_map && v.normal_map != nullptr)
        .str("up", v.ui.up_axis == 1 ? "z" : "y")
        .str("status", v.ui.status)
        .str("title", v.title)
        .boolean("orthographic", v.ui.camera.orthographic)
        .boolean("animate", v.ui.animate)
        .boolean("help", v.ui.help)
        .boolean("browser", v.ui.browser)
        .boolean("quit_confirm", v.ui.quit_confirm)
        .num("camera_distance", v.ui.camera.distance)
        .value("camera", camera_json(v.ui.camera))
        .boolean("error_map", v.ui.error_map)
        .num("error_scale_percent", v.ui.error_scale)
        .boolean("overlay", v.ui.overlay)
        .integer("frames_while_building", frames_while_building)
        .integer("frames_while_reading", frames_while_reading)
        .integer("frames_scripted", frames_scripted);
    if (v.ui.mode == ViewerMode::Field) {
        j.integer("triangles_drawn", (long long)v.ui.field_triangles)
            .integer("covered_pixels", (long long)v.ui.field_pixels)
            .num("triangles_per_covered_pixel",
                 v.ui.field_pixels ? double(v.ui.field_triangles) / double(v.ui.field_pixels) : 0.0)
            .boolean("auto_lod", v.ui.auto_lod)
            .str("lod_error", lod::lod_error_name(lod::LodError(v.ui.lod_error)))
            .boolean("measured", v.current && v.current->measured())
            .value("field_camera", camera_json(v.ui.field_camera))
            .integer("culled_instances", (long long)v.ui.field_culled)
            .str("transition", transition_name(Transition(v.ui.transition)))
            .integer("morphing_instances", (long long)v.ui.field_morphing)
            .value("level_histogram", v.ui.field_histogram);
    }
    j.value("viewports", list);
    std::string sidecar = path.substr(0, path.size() - 4) + ".json";
    lod::write_file_atomic(sidecar, j.dump() + "\n");
}

// A file dropped on the window opens; the window's user pointer is its InputQueue, whose
// `user` is the Viewer (run_window).
void on_drop(GLFWwindow* window, int count, const char** paths) {
    auto* input = static_cast<InputQueue*>(glfwGetWindowUserPointer(window));
    auto* viewer = input ? static_cast<Viewer*>(input->user) : nullptr;
    if (count > 0 && viewer) viewer->open(paths[0]);
}

std::string imgui_settings_path() { return config_file("imgui.ini"); }

// ===========================================================================================
// Set-up: the command line's choices into the viewer
// ===========================================================================================

void apply_options(Viewer& viewer, const Options& options) {
    UiState& ui = viewer.ui;
    viewer.fold_budget_percent = viewer.builds.fold_budget_percent = fold_budget_percent(options);
    ui.method = viewer.entry_of(parse_method_or_blend(options.method, options.blend, options.ratios));
    viewer.method_named = method_named(options);
    ui.percent = float(options.percent);
    ui.mode = options.mode == "compare" ? ViewerMode::Compare
              : options.mode == "field" ? ViewerMode::Field
                                        : ViewerMode::Single;
    ui.smooth = options.smooth;
    {
        Shading sh = Shading::Appearance;
        parse_shading(options.shading, &sh);
        ui.shading = int(sh);
    }
    ui.base_normals = options.normals == "base";
    ui.normal_map = options.normal_map;
    ui.normal_map_size = options.normal_map_size;
    ui.animation_option = options.animation;
    ui.clip_time = options.time;
    lod::LodError source;
    if (!lod::parse_lod_error(options.lod_error, &source))
        throw UsageError("--lod-error must be measured, mean, estimate or appearance");
    ui.lod_error = int(source);
    ui.wireframe = options.wireframe;
    ui.classes = options.classes;
    ui.auto_lod = options.auto_lod == "on";
    ui.recent = load_recent();
    ui.tau = float(options.tau);
    Transition transition = Transition::None;
    if (!parse_transition(options.transition, &transition))
        throw UsageError("--transition must be none, geomorph or crossfade");
    ui.transition = int(transition);
    ui.transition_ms = float(options.transition_ms);
    ui.fixed_step = !options.events.empty() || options.screenshot_after > 0;
    ui.budget = int(std::min<long long>(options.budget, 2000000));
    View start_view;
    if (!parse_view(options.view, &start_view)) throw UsageError("unknown view '" + options.view + "'");
    ui.camera = camera_for_view(start_view);
    ui.up_axis = options.up == "z" ? 1 : 0;
    ui.fit_request = true;
    if (!options.compare.empty()) {
        std::stringstream list(options.compare);
        int n = 0;
        for (std::string item; std::getline(list, item, ',');) {
            if (n == 8) throw UsageError("--compare takes at most 8 methods in a window");
            ui.compare_methods[n++] = viewer.entry_of(parse_method_or_blend(item, "", options.ratios));
        }
        if (n < 2) throw UsageError("--compare takes 2 to 8 methods in a window");
        ui.compare_count = n;
        ui.mode = ViewerMode::Compare;
    }
}

// ===========================================================================================
// Quitting: never with work in flight without asking
// ===========================================================================================

void request_quit(Viewer& viewer, GLFWwindow* window) {
    if (viewer.builds.busy())
        viewer.ui.quit_confirm = true;
    else
        glfwSetWindowShouldClose(window, GLFW_TRUE);
}

// The window's close button: the same question while sequences build.
void on_close(GLFWwindow* window) {
    auto* input = static_cast<InputQueue*>(glfwGetWindowUserPointer(window));
    auto* viewer = input ? static_cast<Viewer*>(input->user) : nullptr;
    if (viewer && viewer->builds.busy()) {
        glfwSetWindowShouldClose(window, GLFW_FALSE);
        viewer->ui.quit_confirm = true;
    }
}

void draw_quit_confirm(Viewer& viewer, GLFWwindow* window) {
    if (viewer.ui.quit_confirm && !ImGui::IsPopupOpen("Quit lodview?")) ImGui::OpenPopup("Quit lodview?");
    if (!ImGui::BeginPopupModal("Quit lodview?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
    size_t running = 0, measuring = 0;
    for (const auto& job : viewer.builds.jobs()) {
        auto state = job->state.load();
        running += state == lodapp::BuildQueue::State::Queued || state == lodapp::BuildQueue::State::Running;
        measuring += state == lodapp::BuildQueue::State::Measuring;
    }
    if (running > 0) ImGui::Text("%zu sequences are still building; quitting loses them.", running);
    if (measuring > 0)
        ImGui::Text("%zu sequences are still being measured; quitting loses their measured error.", measuring);
    if (ImGui::Button("Quit")) {
        viewer.ui.quit_confirm = false;
        ImGui::CloseCurrentPopup();
        glfwSetWindowShouldClose(window, GLFW_TRUE);
    }
    ImGui::SameLine();
    if (ImGui::Button("Keep working")) {
        viewer.ui.quit_confirm = false;
        ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
}

// Esc closes the innermost thing open: the quit question, an ImGui popup (a combo), the file
// browser, the help; only then does it quit (asking first while sequences build). In a text
// field ImGui takes it (it ends the edit).
void on_escape(Viewer& viewer, GLFWwindow* window) {
    UiState& ui = viewer.ui;
    if (ui.quit_confirm) {
        ui.quit_confirm = false;
        ImGui::ClosePopupToLevel(0, true);
    } else if (ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId)) {
        ImGui::ClosePopupToLevel(0, true);
    } else if (ui.browser) {
        ui.browser = false;
    } else if (ui.help) {
        ui.help = false;
    } else {
        request_quit(viewer, window);
    }
}

// ===========================================================================================
// Input: the mouse moves the camera, the keys act (ProgViewer's level keys among them)
// ===========================================================================================

struct Cursor {
    double x = 0, y = 0; // last frame's position
};

// The mouse as ImGui sees it (so that a scripted button reaches the camera as a real one does):
// left drag turns (turntable or trackball), right drag pans, the wheel zooms, a left double click
// asks for a new pivot (pick_pivot, once the scene is drawn).
void handle_mouse(UiState& ui, Camera& cam, Cursor& cursor, const std::array<float, 4>& view) {
    ImGuiIO& io = ImGui::GetIO();
    double x = io.MousePos.x, y = io.MousePos.y;
    bool valid = ImGui::IsMousePosValid();
    if (!io.WantCaptureMouse && valid) {
        float dx = float(x - cursor.x), dy = float(y - cursor.y);
        if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
            ui.pick = {float(x), float(y)};
            ui.pick_request = true;
        } else if (ImGui::IsMouseDown(ImGuiMouseButton_Left) && (dx != 0 || dy != 0)) {
            if (cam.trackball) {
                // the view's normalised coordinates: the unit circle inscribed in the 3D view
                float cx = view[0] + 0.5f * view[2], cy = view[1] + 0.5f * view[3];
                float r = 0.5f * std::max(1.0f, std::min(view[2], view[3]));
                auto ball = [&](double px, double py) { return glm::vec2((float(px) - cx) / r, (cy - float(py)) / r); };
                cam.arcball(ball(cursor.x, cursor.y), ball(x, y));
            } else {
                cam.yaw -= dx * 0.4f;
                cam.pitch = std::max(-89.0f, std::min(89.0f, cam.pitch + dy * 0.4f));
            }
        }
        if (ImGui::IsMouseDown(ImGuiMouseButton_Right) && (dx != 0 || dy != 0)) {
            glm::mat4 inv = glm::inverse(cam.view());
            glm::vec3 right(inv[0]), up(inv[1]);
            cam.target -= (right * dx - up * dy) * 0.002f * cam.distance;
        }
        if (io.MouseWheel != 0) cam.distance = std::max(0.05f, cam.distance * std::pow(0.9f, io.MouseWheel));
    }
    if (valid) {
        cursor.x = x;
        cursor.y = y;
    }
}

void handle_keys(Viewer& viewer, GLFWwindow* window, Camera& cam) {
    ImGuiIO& io = ImGui::GetIO();
    UiState& ui = viewer.ui;
    if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE) && !io.WantTextInput) on_escape(viewer, window);
    if (io.WantCaptureKeyboard) return;
    const View views[4] = {View::AngledRight, View::Right, View::Left, View::AngledLeft};
    for (int i = 0; i < 4; ++i)
        if (ImGui::IsKeyPressed(GLFW_KEY_1 + i)) {
            reset_camera(cam, camera_for_view(views[i]));
            ui.fit_request = ui.mode != ViewerMode::Field;
        }
    if (ImGui::IsKeyPressed(GLFW_KEY_R)) {
        reset_camera(cam, ui.mode == ViewerMode::Field ? field_camera() : camera_for_view(View::AngledRight));
        ui.fit_request = ui.mode != ViewerMode::Field;
    }
    if (ImGui::IsKeyPressed(GLFW_KEY_T)) cam.set_trackball(!cam.trackball);
    if (ImGui::IsKeyPressed(GLFW_KEY_E)) ui.error_map = !ui.error_map;
    if (ImGui::IsKeyPressed(GLFW_KEY_V)) ui.overlay = !ui.overlay;
    if (ImGui::IsKeyPressed(GLFW_KEY_W)) ui.wireframe = !ui.wireframe;
    if (ImGui::IsKeyPressed(GLFW_KEY_O)) cam.orthographic = !cam.orthographic;
    if (ImGui::IsKeyPressed(GLFW_KEY_A)) ui.animate = !ui.animate;
    if (ImGui::IsKeyPressed(GLFW_KEY_P)) ui.screenshot = true;
    if (ImGui::IsKeyPressed(GLFW_KEY_S)) ui.save_level = true;
    // ProgViewer's keys: one collapse, 1 % of the vertices, the ends of the sequence
    bool shift = io.KeyShift;
    long long one_percent = viewer.current ? std::max<long long>(1, viewer.current->vertex_count / 100) : 1;
    if (ImGui::IsKeyPressed(GLFW_KEY_KP_ADD) || (ImGui::IsKeyPressed(GLFW_KEY_EQUAL) && shift)) viewer.step_level(1);
    if (ImGui::IsKeyPressed(GLFW_KEY_MINUS) || ImGui::IsKeyPressed(GLFW_KEY_KP_SUBTRACT)) viewer.step_level(-1);
    if (ImGui::IsKeyPressed(GLFW_KEY_PAGE_DOWN)) viewer.step_level(one_percent);
    if (ImGui::IsKeyPressed(GLFW_KEY_PAGE_UP)) viewer.step_level(-one_percent);
    if (ImGui::IsKeyPressed(GLFW_KEY_END)) viewer.step_level(1LL << 40);
    if (ImGui::IsKeyPressed(GLFW_KEY_HOME)) viewer.step_level(-(1LL << 40));
    if (ImGui::IsKeyPressed(GLFW_KEY_F1) || (ImGui::IsKeyPressed(GLFW_KEY_SLASH) && shift)) ui.help = !ui.help;
}

// ===========================================================================================
// Update: what changes between frames without input
// ===========================================================================================

// The 3D view: the area right of the panel when the panel sits on the left.
struct ViewArea {
    int x0 = 0, width = 1, height = 1;
    float aspect() const { return float(width) / float(std::max(height, 1)); }
};

ViewArea view_area(const UiState& ui, int w, int h) {
    ViewArea a;
    const auto& panel = ui.panel;
    if (panel[2] > 0 && panel[0] < 0.5f * float(w) && panel[0] + panel[2] < 0.75f * float(w))
        a.x0 = std::max(0, int(panel[0] + panel[2]) + 4);
    a.width = std::max(1, w - a.x0);
    a.height = h;
    return a;
}

void update(Viewer& viewer, const ViewArea& area, ViewerMode* last_mode) {
    UiState& ui = viewer.ui;
    if (viewer.title_stale) {
        viewer.title = "lodview - " + viewer.scene.source.substr(viewer.scene.source.find_last_of('/') + 1);
        viewer.title_stale = false;
    }
    ui.camera.z_up = ui.field_camera.z_up = ui.up_axis == 1;
    if (ui.fit_request) {
        ui.fit_request = false;
        ui.camera.target = glm::vec3(0.0f);
        ui.camera.distance = ui.camera.fit_distance(area.aspect());
    }
    if (ui.mode != *last_mode) {
        if (ui.mode == ViewerMode::Single && viewer.current) viewer.select(viewer.entries[size_t(ui.method)].method);
        *last_mode = ui.mode;
    }
    if (ui.animate && viewer.current && !viewer.showing_placeholder()) {
        // from full resolution to the coarsest level and back, half a percent a frame
        double last = 100.0 * double(viewer.current->collapse_count()) / double(viewer.current->vertex_count);
        ui.percent += ui.animate_step;
        if (ui.percent >= last || ui.percent <= 0) {
            ui.percent = float(std::max(0.0, std::min(last, double(ui.percent))));
            ui.animate_step = -ui.animate_step;
        }
        viewer.apply_level();
    }
}

// ===========================================================================================
// Draw the scene
// ===========================================================================================

DrawStyle draw_style(const UiState& ui) {
    DrawStyle style;
    style.shading = Shading(ui.shading);
    style.smooth = ui.smooth;
    style.base_normals = ui.base_normals;
    style.normal_map = ui.normal_map;
    style.wireframe = ui.wireframe;
    style.show_classes = ui.classes;
    style.error_map = ui.error_map && ui.mode != ViewerMode::Field;
    style.error_scale = ui.error_scale / 100.0f;
    return style;
}

// A view drawn this frame: where, and with which camera (a double click picks in it).
struct DrawnView {
    int x, y, width, height;
    Camera camera;
};

const glm::vec3 kOverlayColour(0.35f, 0.75f, 1.0f);

void draw_compare(Viewer& viewer, const ViewArea& area, const Camera& cam, const DrawStyle& style,
                  std::vector<DrawnView>* drawn) {
    // side by side: one method per viewport, cameras locked, same percentage
    int n = viewer.ui.compare_count, h = area.height;
    viewer.sync_compare();
    viewer.refresh_error_maps();
    const GpuMesh* original = viewer.overlay_mesh();
    int cols = n <= 2 ? n : (n <= 4 ? 2 : 4), rows = (n + cols - 1) / cols;
    int tw = area.width / cols, th = h / rows;
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    viewer.ui.tile_labels.clear();
    // each tile fits the model as the whole free area would
    Camera tile_cam = cam;
    float tile_aspect = float(tw) / float(std::max(th, 1));
    tile_cam.distance *= cam.fit_distance(tile_aspect) / cam.fit_distance(area.aspect());
    const lod::LodError source = lod::LodError(viewer.ui.lod_error);
    for (int i = 0; i < n; ++i) {
        int cx = area.x0 + (i % cols) * tw, cy = h - (i / cols + 1) * th;
        viewer.renderer.begin_frame(cx + 1, cy + 1, tw - 2, th - 2);
        viewer.renderer.draw(*viewer.meshes[size_t(i)], tile_cam, tile_aspect, style);
        if (original) viewer.renderer.draw_edges(*original, tile_cam, tile_aspect, kOverlayColour);
        drawn->push_back({cx + 1, cy + 1, tw - 2, th - 2, tile_cam});
        const GpuMesh& gm = *viewer.meshes[size_t(i)];
        // the error that selects levels: the measured one where the sequence holds it
        const lod::ProgressiveSequence& seq = gm.sequence();
        bool measured = seq.measured() && source != lod::LodError::Estimate;
        double error = measured ? lod::lod_error_at(seq, gm.level(), source) : gm.replayer().error();
        char label[160];
        // two short lines, clipped to the tile, so that 8 tiles' labels never overlap
        std::snprintf(label, sizeof label, "%s\n%u faces  %s %.3g%s",
                      viewer.entries[size_t(viewer.shown[size_t(i)])].label.c_str(), gm.triangle_count(),
                      measured ? "err" : "bound", error,
                      i < int(viewer.shown_pending.size()) && viewer.shown_pending[size_t(i)] ? "  (building)" : "");
        ImVec4 clip(float(cx + 2), float(h - cy - th), float(cx + tw - 2), float(h - cy));
        ImGui::GetForegroundDrawList()->AddText(ImGui::GetFont(), ImGui::GetFontSize(),
                                                ImVec2(float(cx + 8), float(h - cy - th + 8)), IM_COL32_WHITE, label,
                                                nullptr, 0.0f, &clip);
        viewer.ui.tile_labels.push_back({{cx + 8, h - cy - th + 8}, label});
    }
}

void draw_field(Viewer& viewer, const DrawStyle& style, int w, int h, bool count_every_frame) {
    UiState& ui = viewer.ui;
    FieldSettings fs;
    fs.auto_lod = ui.auto_lod;
    fs.tau_pixels = ui.tau;
    fs.budget = size_t(std::max(0, ui.budget));
    fs.lod_error = lod::LodError(ui.lod_error);
    if (!fs.auto_lod && ui.bands) fs.band_percent = {0.0, 60.0, 90.0};
    fs.fixed_percent = ui.percent; // auto LOD off, no bands: the slider sets every instance
    fs.camera = &ui.field_camera;
    fs.style = style;
    fs.normal_map = viewer.normal_map;
    // a depth read-back now and then, and on every frame of a scripted capture
    fs.count_pixels = ui.field_frames++ % 15 == 0 || count_every_frame;
    fs.frame = uint64_t(ui.field_frames);
    fs.transition = Transition(ui.transition);
    fs.transition_seconds = double(ui.transition_ms) / 1000.0;
    if (ui.fixed_step) {
        ui.field_clock += 1.0 / 60.0;
    } else {
        static const auto origin = std::chrono::steady_clock::now();
        ui.field_clock = std::chrono::duration<double>(std::chrono::steady_clock::now() - origin).count();
    }
    fs.time = ui.field_clock;
    FieldStats stats = run_field_frames(viewer.renderer, viewer.scene, *viewer.current, viewer.field, fs, w, h,
                                        1); // the field fills the window: a backdrop
    ui.field_triangles = stats.triangles;
    ui.field_morphing = stats.morphing;
    if (fs.count_pixels) ui.field_pixels = stats.covered_pixels;
    ui.field_frame_ms.push_back(ui.frame_ms);
    if (ui.field_frame_ms.size() > 60) ui.field_frame_ms.erase(ui.field_frame_ms.begin());
    ui.field_histogram.assign(10, 0.0f);
    double n = double(viewer.current->vertex_count);
    ui.field_culled = stats.culled;
    for (size_t i = 0; i < stats.levels.size(); ++i) // the instances drawn: the culled ones are not shown
        if (stats.in_view[i])
            ui.field_histogram[std::min<size_t>(9, size_t(10.0 * double(stats.levels[i]) / n))] += 1.0f;
    std::vector<double> sorted = ui.field_frame_ms;
    std::sort(sorted.begin(), sorted.end());
    char line[200];
    std::snprintf(line, sizeof line,
                  "field: %zu triangles drawn, %.2f per covered pixel (%zu px), frame median %.1f ms",
                  ui.field_triangles, ui.field_pixels ? double(ui.field_triangles) / double(ui.field_pixels) : 0.0,
                  ui.field_pixels, sorted.empty() ? 0.0 : sorted[sorted.size() / 2]);
    ui.field_stats = line;
    // a sequence without readings (a .lodseq built with --measure-samples 0) is chosen by the
    // estimate: say so rather than let "measured" mislead
    if (fs.auto_lod && fs.lod_error != lod::LodError::Estimate && !viewer.current->measured())
        ui.field_stats += "; LOD by the estimate: this sequence holds no measured error";
}

std::vector<DrawnView> draw_scene(Viewer& viewer, const ViewArea& area, int w, int h, bool scripted_capture) {
    std::vector<DrawnView> drawn;
    UiState& ui = viewer.ui;
    const Camera& cam = ui.mode == ViewerMode::Field ? ui.field_camera : ui.camera;
    DrawStyle style = draw_style(ui);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glClearColor(0.16f, 0.17f, 0.2f, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (!viewer.placeholder) return drawn; // the first file is still being read
    viewer.update_pose();
    if (ui.mode == ViewerMode::Single && !viewer.meshes.empty()) {
        viewer.refresh_error_maps();
        viewer.renderer.begin_frame(area.x0, 0, area.width, area.height);
        viewer.renderer.draw(*viewer.meshes[0], cam, area.aspect(), style);
        if (const GpuMesh* original = viewer.overlay_mesh())
            viewer.renderer.draw_edges(*original, cam, area.aspect(), kOverlayColour);
        drawn.push_back({area.x0, 0, area.width, area.height, cam});
    } else if (ui.mode == ViewerMode::Compare) {
        draw_compare(viewer, area, cam, style, &drawn);
    } else if (ui.mode == ViewerMode::Field && viewer.current) {
        draw_field(viewer, style, w, h, scripted_capture);
        drawn.push_back({0, 0, w, h, cam});
    }
    return drawn;
}

// A double click (UiState::pick): the surface point under the cursor, read back from the depth
// buffer just drawn, becomes the camera's pivot; the camera moves with it, so the view turns
// about that point from then on. A click on the background changes nothing.
void pick_pivot(Viewer& viewer, const std::vector<DrawnView>& drawn, int h) {
    UiState& ui = viewer.ui;
    if (!ui.pick_request) return;
    ui.pick_request = false;
    ImVec2 scale = ImGui::GetIO().DisplayFramebufferScale;
    int px = int(ui.pick[0] * scale.x), py = h - 1 - int(ui.pick[1] * scale.y); // GL's rows run upwards
    for (const DrawnView& v : drawn) {
        if (px < v.x || px >= v.x + v.width || py < v.y || py >= v.y + v.height) continue;
        float depth = 1.0f;
        glReadPixels(px, py, 1, 1, GL_DEPTH_COMPONENT, GL_FLOAT, &depth);
        if (depth >= 1.0f) {
            ui.status = "no surface under the cursor: double click on the model to turn about a point of it";
            return;
        }
        float aspect = float(v.width) / float(std::max(v.height, 1));
        glm::vec3 p = glm::unProject(glm::vec3(float(px) + 0.5f, float(py) + 0.5f, depth), v.camera.view(),
                                     v.camera.projection(aspect), glm::vec4(v.x, v.y, v.width, v.height));
        Camera& cam = ui.mode == ViewerMode::Field ? ui.field_camera : ui.camera;
        cam.target = p; // the eye moves by as much: same direction and distance
        char line[160];
        std::snprintf(line, sizeof line, "pivot at (%.3f, %.3f, %.3f)", double(p.x), double(p.y), double(p.z));
        ui.status = line;
        return;
    }
}

// ===========================================================================================
// Files the user asks for: numbered screenshots, the level on screen as a mesh
// ===========================================================================================

// The first of STEM_0001.EXT, STEM_0002.EXT, ... in the working directory that does not exist.
std::string numbered_file(const std::string& stem, const std::string& extension) {
    for (int i = 1; i < 100000; ++i) {
        char name[256];
        std::snprintf(name, sizeof name, "%s_%04d.%s", stem.c_str(), i, extension.c_str());
        if (FILE* f = std::fopen(name, "rb"))
            std::fclose(f);
        else
            return name;
    }
    throw std::runtime_error("no free name for " + stem + "_NNNN." + extension);
}

void write_screenshot(Viewer& viewer, int w, int h) {
    // the 3D view without the panel; in compare mode each tile labelled with its method, faces
    // and error, as the headless grid is
    Image shot = read_framebuffer(w, h);
    if (viewer.ui.mode == ViewerMode::Compare)
        for (auto& [at, text] : viewer.ui.tile_labels)
            shot.text(at[0], at[1], text, 2);
    std::string name = numbered_file("lodview", "png");
    write_png(name, shot);
    viewer.ui.status = "wrote " + name;
}

void save_level(Viewer& viewer) {
    if (viewer.meshes.empty()) return;
    const GpuMesh& m = *viewer.meshes[0];
    const std::string& source = viewer.scene.source;
    std::string stem = source.substr(source.find_last_of('/') + 1);
    stem = stem.substr(0, stem.find_last_of('.'));
    int e = viewer.ui.mode == ViewerMode::Compare && !viewer.shown.empty() ? viewer.shown[0] : viewer.ui.method;
    std::string method = viewer.entries[size_t(e)].label;
    for (char& c : method)
        if (!std::isalnum((unsigned char)c)) c = '_';
    std::string name = numbered_file(stem + "_" + method + "_" + std::to_string(m.triangle_count()),
                                     lod::mesh_formats()[size_t(viewer.ui.save_format)].extension);
    std::vector<std::string> warnings = lod::write_mesh(name, m.replayer().mesh());
    viewer.ui.status = "wrote " + name + " (" + std::to_string(m.triangle_count()) + " faces)";
    for (const std::string& w : warnings)
        viewer.ui.status += "; " + w;
}

} // namespace

// ===========================================================================================
// The loop: poll, build results, input, UI, update, draw the scene, draw the UI, swap
// ===========================================================================================

int run_window(const Options& options) {
    InputQueue input;
    if (!options.events.empty()) input.load_script(options.events); // a bad script: before any window
    bool display = std::getenv("DISPLAY") || std::getenv("WAYLAND_DISPLAY");
    glfwSetErrorCallback([](int code, const char* text) { std::fprintf(stderr, "GLFW error %d: %s\n", code, text); });
    if (!display || !glfwInit()) {
        // A scripted session needs the window it scripts: refuse rather than run something else.
        if (!options.events.empty())
            throw UsageError("--events drives a window, and there is no display (run it under xvfb-run, or use "
                             "--headless)");
        // No window system: do what the window would show first, as a headless screenshot.
        Options h = options;
        h.headless = true;
        if (h.out.empty()) h.out = "lodview.png";
        std::fprintf(stderr, "lodview: no display; writing a headless screenshot to %s\n", h.out.c_str());
        return run_capture(h);
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    GLFWwindow* window = glfwCreateWindow(1280, 800, "lodview", nullptr, nullptr);
    if (!window) {
        glfwTerminate();
        throw std::runtime_error("cannot open an OpenGL 3.3 core window");
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(1);
    if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(glfwGetProcAddress))) throw std::runtime_error("cannot load OpenGL");
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    // ImGui keeps window positions in the user's config directory, never in the working
    // directory (which may be the source tree); with no home at all it keeps none.
    const std::string ini_path = imgui_settings_path();
    ImGui::GetIO().IniFilename = ini_path.empty() ? nullptr : ini_path.c_str();
    // The backend's callbacks are not installed: InputQueue takes GLFW's and hands every event
    // to the backend in order.
    ImGui_ImplGlfw_InitForOpenGL(window, false);
    input.install(window);
    ImGui_ImplOpenGL3_Init("#version 330 core");
    {
        Viewer viewer; // destroyed (its builds cancelled and joined) before GLFW ends
        input.user = &viewer;
        // a build that hands out a sequence, or stops, wakes the event loop at once: a blend
        // appears when it is built, not at the next quarter-second redraw
        viewer.builds.notify = [] { glfwPostEmptyEvent(); };
        viewer.renderer.create();
        apply_options(viewer, options);
        viewer.open(options.mesh);
        glfwSetDropCallback(window, on_drop);
        glfwSetWindowCloseCallback(window, on_close);
        ViewerMode last_mode = viewer.ui.mode;
        int frame = 0;
        long long frames_while_building = 0, frames_while_reading = 0, script_frame = 0, frames_scripted = 0;
        Cursor cursor;
        std::string title_shown;
        while (!glfwWindowShouldClose(window)) {
            // Poll. Nothing moves on its own unless sequences build, a script runs, the level
            // animates or a capture is due: then the window waits for input (while building,
            // 50 ms at a time, so that the builds get the processor rather than the drawing).
            bool building = viewer.builds.busy() || viewer.loading();
            bool scripted = !input.script_done() || !input.empty();
            // A script and a scripted capture count frames only once the builds are over: until
            // then they wait as a user's window does, so that a capture times what a user sees.
            bool flat_out = (!building && (scripted || options.screenshot_after > 0)) || !input.empty();
            const bool morphing = viewer.ui.mode == ViewerMode::Field && viewer.ui.field_morphing > 0;
            if (flat_out || viewer.ui.animate || viewer.playing() || morphing)
                glfwPollEvents();
            else
                glfwWaitEventsTimeout(building ? 0.25 : 0.5);
            auto frame_start = std::chrono::steady_clock::now(); // the wait is not frame time
            // Build results: the file read, the sequences built.
            if (viewer.loading()) ++frames_while_reading;
            viewer.poll_open();
            viewer.poll_builds();
            if (building) ++frames_while_building;
            // Input: a script's frames count once the builds are over, so that it acts on the
            // sequences.
            if (!building) input.feed_script(script_frame++);
            input.drain(ImGui::GetIO().WantTextInput);
            if (scripted) frames_scripted = script_frame; // the frames a script's events took to pass
            ImGui_ImplOpenGL3_NewFrame();
            ImGui_ImplGlfw_NewFrame();
            input.hold_buttons();
            ImGui::NewFrame();
            // UI.
            draw_panel(viewer);
            draw_help(&viewer.ui.help);
            draw_quit_confirm(viewer, window);
            int w, h;
            glfwGetFramebufferSize(window, &w, &h);
            ViewArea area = view_area(viewer.ui, w, h);
            Camera& cam = viewer.ui.mode == ViewerMode::Field ? viewer.ui.field_camera : viewer.ui.camera;
            {
                // the 3D view in window coordinates (the mouse's)
                ImVec2 scale = ImGui::GetIO().DisplayFramebufferScale;
                std::array<float, 4> view = {float(area.x0) / scale.x, 0, float(area.width) / scale.x,
                                             float(area.height) / scale.y};
                if (viewer.ui.mode == ViewerMode::Field) view = {0, 0, float(w) / scale.x, float(h) / scale.y};
                handle_mouse(viewer.ui, cam, cursor, view);
            }
            handle_keys(viewer, window, cam);
            // Update.
            update(viewer, area, &last_mode);
            if (viewer.title != title_shown) {
                glfwSetWindowTitle(window, viewer.title.c_str());
                title_shown = viewer.title;
            }
            // Draw the scene, then the UI over it.
            std::vector<DrawnView> drawn = draw_scene(viewer, area, w, h, options.screenshot_after > 0);
            pick_pivot(viewer, drawn, h);
            ImGui::Render(); // after the 3D views: compare mode adds its labels to the foreground list
            try {
                if (viewer.ui.screenshot) write_screenshot(viewer, w, h);
                if (viewer.ui.save_level) save_level(viewer);
            } catch (const std::exception& e) {
                viewer.ui.status = e.what();
            }
            viewer.ui.screenshot = viewer.ui.save_level = false;
            ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
            // Scripted capture: the whole window, panel and labels included, and what each
            // viewport shows; the frames count once every background build is over.
            if (options.screenshot_after > 0 && !building && !viewer.builds.busy() && !viewer.loading() && !scripted &&
                ++frame >= options.screenshot_after) {
                write_window_capture(options.out.empty() ? "lodview_window.png" : options.out, viewer, options, w, h,
                                     {area.x0, area.width, area.height}, frames_while_building, frames_while_reading,
                                     frames_scripted);
                glfwSetWindowShouldClose(window, GLFW_TRUE);
            }
            // Swap.
            glfwSwapBuffers(window);
            viewer.ui.frame_ms =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - frame_start).count();
            viewer.ui.frame_history.push_back(float(viewer.ui.frame_ms));
            if (viewer.ui.frame_history.size() > 120) viewer.ui.frame_history.erase(viewer.ui.frame_history.begin());
        }
        input.user = nullptr;
    }
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window);
    glfwTerminate();
    return 0;
}

} // namespace lodview
