// lodview window mode: GLFW + glad + Dear ImGui (set-up order as in ImGui's GLFW/OpenGL3
// example: error callback, window, loader, backends; per frame poll, new frame, UI, render,
// swap; shutdown in reverse).
#include "viewer_app.h"

#include "build_queue.h"
#include "cli_support.h"
#include "headless.h"
#include "input_queue.h"
#include "lodlab/io.h"
#include "lodlab/lod_select.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cfloat>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <sys/stat.h>
#include <thread>

namespace lodview {

namespace {

// Recently opened files: one path a line in the config directory beside imgui.ini.
std::string config_file(const char* name);
std::vector<std::string> load_recent() {
    std::vector<std::string> list;
    std::string path = config_file("recent.txt");
    if (path.empty()) return list;
    std::ifstream in(path);
    for (std::string line; std::getline(in, line) && list.size() < 8;)
        if (!line.empty()) list.push_back(line);
    return list;
}
void remember(std::vector<std::string>& recent, const std::string& opened) {
    std::string absolute = opened;
    std::error_code ec;
    auto canonical = std::filesystem::weakly_canonical(opened, ec);
    if (!ec) absolute = canonical.string();
    recent.erase(std::remove(recent.begin(), recent.end(), absolute), recent.end());
    recent.insert(recent.begin(), absolute);
    if (recent.size() > 8) recent.resize(8);
    std::string path = config_file("recent.txt");
    if (path.empty()) return;
    std::string text;
    for (const std::string& r : recent)
        text += r + "\n";
    try {
        lod::write_file_atomic(path, text);
    } catch (const std::exception&) {
        // a read-only config directory: the list lives for this session only
    }
}

// What the method combos offer: every measure and reading, "fastest", then each blend built in
// this session ("blend 1", ...), so a blend stays selectable after another method is picked.
struct MethodEntry {
    lod::MethodDescriptor method;
    std::string label;   // short: it heads a compare viewport
    std::string tooltip; // the full descriptor (a blend's weights and ratio mode)
};

std::vector<MethodEntry> base_entries() {
    std::vector<MethodEntry> list;
    for (int m = 0; m < lod::kMeasureCount; ++m) {
        auto d = lod::MethodDescriptor::single(lod::Measure(m));
        list.push_back({d, lod::measure_info(lod::Measure(m)).label, lod::measure_info(lod::Measure(m)).reading});
    }
    list.push_back({lod::MethodDescriptor::fastest_pvlod(), "Fastest", "PVLOD evaluated once (Fig. 17, choice 5)"});
    return list;
}

struct UiState {
    int method = int(lod::Measure::PVLOD); // index into Viewer::entries
    float weights[lod::kMeasureCount] = {45, 20, 60, 95, 0, 0, 0, 0};
    int ratio_mode = 0;
    float percent = 0;
    int vertex_target = 0;
    bool smooth = false, wireframe = false, classes = false;
    bool base_normals = false; // smooth shading with the full-resolution normals at every level
    int lod_error = 0;         // field: 0 measured, 1 mean, 2 estimate (lod::LodError's order)
    int mode = 0;              // 0 single, 1 compare, 2 field
    int compare_count = 4;
    int compare_methods[8] = {0, 1, 2, 3, 4, 5, 6, 7}; // indices into Viewer::entries, one per viewport
    bool help = false;
    std::vector<float> frame_history;       // the last 120 frame times, ms (the frame graph)
    std::vector<std::string> recent;        // recently opened files, newest first
    bool browser = false;                   // the file browser is open
    std::string browser_dir;                // ... and shows this directory
    int budget = 0;                         // field: triangles a frame (0: tau rules)
    int up_axis = 0;                        // 0: +y up, 1: +z up
    std::array<float, 4> panel{0, 0, 0, 0}; // the panel's x, y, width, height this frame
    bool fit_request = false;               // fit the model to the free area
    bool auto_lod = true;
    bool bands = false; // classic mode: distance bands -> percentages
    float tau = 1.0f;
    char path[512] = "";
    std::string status;
    double replay_us = 0, frame_ms = 0;
    std::string field_stats; // field mode's own line: the status keeps messages and errors
    // field mode has its own camera and its own stats.
    Camera field_camera = lodview::field_camera();
    std::vector<float> field_histogram; // instances per tenth of the percentage removed
    std::vector<double> field_frame_ms; // the last 60 frames
    size_t field_triangles = 0, field_pixels = 0;
    long long field_frames = 0;
    std::vector<std::pair<std::array<int, 2>, std::string>> tile_labels; // compare: top-left corner, text
    bool screenshot = false; // write the 3D view (without the panel) after this frame
    Camera camera = camera_for_view(View::AngledRight);
};

struct Viewer {
    Scene scene;
    Renderer renderer;
    std::vector<std::unique_ptr<GpuMesh>> meshes; // one per viewport (compare) or one (single)
    const lod::ProgressiveSequence* current = nullptr;
    std::vector<std::unique_ptr<GpuMesh>> field;
    // every sequence is built in the background; until a method's sequence is
    // there, its views show the full-resolution mesh (a sequence of no collapses).
    lodapp::BuildQueue builds;
    std::unique_ptr<lod::ProgressiveSequence> placeholder;
    std::string pending_select; // a blend being built: shown once it is there
    UiState ui;
    std::vector<MethodEntry> entries = base_entries();
    int blend_count = 0;

    int add_blend(const lod::MethodDescriptor& d) {
        for (size_t i = 0; i < entries.size(); ++i)
            if (entries[i].method.name() == d.name()) return int(i);
        entries.push_back({d, "blend " + std::to_string(++blend_count), d.name()});
        return int(entries.size() - 1);
    }
    int entry_of(const lod::MethodDescriptor& d) {
        for (size_t i = 0; i < entries.size(); ++i)
            if (entries[i].method.name() == d.name()) return int(i);
        return add_blend(d);
    }
    // step the level by whole collapses (+/-) or by percent (PageUp/PageDown).
    void step_level(long long collapses) {
        if (!current) return;
        long long n = (long long)current->vertex_count;
        long long level = (long long)current->level_for_percent(ui.percent) + collapses;
        level = std::max(0LL, std::min(level, (long long)current->collapse_count()));
        ui.percent = float(std::min(99.999, (double(level) + 0.5) * 100.0 / double(n)));
        apply_level();
    }

    // The sequence of `method` if built, else the placeholder, with the build queued.
    const lod::ProgressiveSequence& sequence_or_placeholder(const lod::MethodDescriptor& method) {
        if (const lod::ProgressiveSequence* have = scene.find(method)) return *have;
        if (!builds.pending(method)) builds.enqueue({method});
        return *placeholder;
    }
    bool showing_placeholder() const { return current == placeholder.get(); }

    // Shows the full-resolution mesh at once and builds the sequences behind it: the method on
    // screen first, then the compare viewports', then the canonical eight. A second Open
    // cancels the builds of the first; a file that cannot be read leaves the old mesh up.
    void open(const std::string& path) {
        try {
            Scene next;
            next.load(path);
            builds.reset(std::make_shared<const lod::Mesh>(next.base));
            scene = std::move(next);
            meshes.clear();
            field.clear();
            shown.clear();
            pending_select.clear();
            lod::SimplifyOptions none;
            none.max_collapses = 0;
            placeholder = std::make_unique<lod::ProgressiveSequence>(lod::build_sequence(scene.base, none));
            std::snprintf(ui.path, sizeof ui.path, "%s", path.c_str());
            std::vector<lod::MethodDescriptor> wanted = {entries[size_t(ui.method)].method};
            if (ui.mode == 1)
                for (int i = 0; i < ui.compare_count; ++i)
                    wanted.push_back(entries[size_t(ui.compare_methods[i])].method);
            for (int m = 0; m < lod::kCanonicalMeasureCount; ++m)
                wanted.push_back(lod::MethodDescriptor::single(lod::Measure(m)));
            std::vector<lod::MethodDescriptor> missing;
            for (const lod::MethodDescriptor& m : wanted)
                if (!scene.find(m)) missing.push_back(m);
            opened_at = std::chrono::steady_clock::now();
            builds.enqueue(missing);
            select(entries[size_t(ui.method)].method);
            ui.status = "opened " + path;
            remember(ui.recent, path);
        } catch (const std::exception& e) {
            ui.status = e.what(); // the old model stays
        }
    }
    // Each frame: takes the sequences finished since the last one and swaps them in.
    void poll_builds() {
        std::vector<std::string> errors;
        std::vector<std::unique_ptr<lod::ProgressiveSequence>> done = builds.take_finished(&errors);
        for (const std::string& e : errors)
            ui.status = e;
        if (done.empty()) return;
        for (auto& seq : done)
            if (!scene.find(seq->method)) scene.sequences.push_back(std::move(seq));
        if (!pending_select.empty()) {
            for (auto& seq : scene.sequences)
                if (seq->method.name() == pending_select) {
                    pending_select.clear();
                    select(seq->method);
                    ui.status = "blend built";
                    break;
                }
        }
        if (showing_placeholder() && scene.find(entries[size_t(ui.method)].method))
            select(entries[size_t(ui.method)].method);
        meshes_stale = true; // compare viewports pick up what arrived at the next sync
        if (!builds.busy() && pending_select.empty()) {
            char line[600];
            size_t built = 0; // the rest came with a .lodseq
            for (const auto& job : builds.jobs())
                built += job->state == lodapp::BuildQueue::State::Done;
            std::snprintf(line, sizeof line,
                          "opened %s: %zu sequences, %zu built and measured in the background in %.1f s",
                          scene.source.c_str(), scene.sequences.size(), built,
                          std::chrono::duration<double>(std::chrono::steady_clock::now() - opened_at).count());
            ui.status = line;
        }
    }
    bool meshes_stale = false;
    std::chrono::steady_clock::time_point opened_at;
    void select(const lod::MethodDescriptor& method) {
        ui.method = entry_of(method);
        current = &sequence_or_placeholder(method);
        meshes.clear();
        meshes.push_back(std::make_unique<GpuMesh>());
        meshes.back()->create(scene.base, *current);
        field.clear();
        apply_level();
    }
    void apply_level() {
        if (!current) return;
        ui.replay_us = 0;
        for (auto& m : meshes) { // each viewport's own sequence, at the same percentage
            m->set_smooth(ui.smooth, ui.base_normals);
            ui.replay_us += m->set_level(m->sequence().level_for_percent(ui.percent));
        }
        ui.vertex_target = int(current->level_vertex_count(current->level_for_percent(ui.percent)));
    }
    // Compare mode: viewport i shows entries[ui.compare_methods[i]].
    std::vector<int> shown;          // the entry each of `meshes` shows
    std::vector<char> shown_pending; // ... still as the placeholder
    void sync_compare() {
        size_t n = size_t(ui.compare_count);
        if (shown.size() != meshes.size()) shown.assign(meshes.size(), -1);
        shown_pending.resize(shown.size(), 0);
        bool stale = meshes_stale;
        meshes_stale = false;
        std::vector<lod::MethodDescriptor> missing;
        for (size_t i = 0; i < n; ++i) {
            const lod::MethodDescriptor& m = entries[size_t(ui.compare_methods[i])].method;
            if (!scene.find(m) && !builds.pending(m)) missing.push_back(m);
        }
        builds.enqueue(missing); // one batch, so they build side by side
        for (size_t i = 0; i < n; ++i) {
            int e = ui.compare_methods[i];
            if (i < meshes.size() && shown[i] == e && !(stale && shown_pending[i])) continue;
            const lod::ProgressiveSequence& seq = sequence_or_placeholder(entries[size_t(e)].method);
            auto mesh = std::make_unique<GpuMesh>();
            mesh->create(scene.base, seq);
            mesh->set_smooth(ui.smooth, ui.base_normals);
            mesh->set_level(mesh->sequence().level_for_percent(ui.percent));
            char pending = &seq == placeholder.get();
            if (i < meshes.size()) {
                meshes[i] = std::move(mesh);
                shown[i] = e;
                shown_pending[i] = pending;
            } else {
                meshes.push_back(std::move(mesh));
                shown.push_back(e);
                shown_pending.push_back(pending);
            }
        }
    }
};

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
                          long long frames_while_building) {
    write_png(path, read_framebuffer(w, h));
    std::string list = "[";
    size_t n =
        v.ui.mode == 1 ? std::min(v.meshes.size(), size_t(v.ui.compare_count)) : std::min<size_t>(1, v.meshes.size());
    for (size_t i = 0; i < n; ++i) {
        const GpuMesh& m = *v.meshes[i];
        int e = v.ui.mode == 1 ? v.shown[i] : v.ui.method;
        lodapp::Json j;
        j.str("method", v.entries[size_t(e)].method.name())
            .str("label", v.entries[size_t(e)].label)
            .integer("level", (long long)m.level())
            .integer("faces", m.triangle_count())
            .num("error", m.replayer().error());
        list += (i ? ", " : "") + j.dump();
    }
    list += "]";
    lodapp::Json j;
    j.str("mesh", o.mesh)
        .str("mode", v.ui.mode == 1   ? "compare"
                     : v.ui.mode == 2 ? "field"
                                      : "single")
        .integer("width", w)
        .integer("height", h)
        .num("percent", v.ui.percent)
        .boolean("wireframe", v.ui.wireframe)
        .boolean("classes", v.ui.classes)
        .boolean("smooth", v.ui.smooth)
        .str("normals", v.ui.base_normals ? "base" : "level")
        .str("up", v.ui.up_axis == 1 ? "z" : "y")
        .str("status", v.ui.status)
        .integer("frames_while_building", frames_while_building);
    if (v.ui.mode == 2) {
        const Camera& c = v.ui.field_camera;
        char camera[160];
        std::snprintf(camera, sizeof camera, "{\"yaw\": %.3f, \"pitch\": %.3f, \"distance\": %.4f}", c.yaw, c.pitch,
                      c.distance);
        j.integer("triangles_drawn", (long long)v.ui.field_triangles)
            .integer("covered_pixels", (long long)v.ui.field_pixels)
            .num("triangles_per_covered_pixel",
                 v.ui.field_pixels ? double(v.ui.field_triangles) / double(v.ui.field_pixels) : 0.0)
            .boolean("auto_lod", v.ui.auto_lod)
            .str("lod_error", lod::lod_error_name(lod::LodError(v.ui.lod_error)))
            .boolean("measured", v.current && v.current->measured())
            .raw("field_camera", camera);
    }
    j.raw("viewports", list);
    std::string sidecar = path.substr(0, path.size() - 4) + ".json";
    lod::write_file_atomic(sidecar, j.dump() + "\n");
}

void draw_help(bool* open) {
    if (!*open) return;
    ImGui::SetNextWindowPos(ImVec2(360, 20), ImGuiCond_FirstUseEver);
    ImGui::Begin("Keys and mouse (F1)", open, ImGuiWindowFlags_AlwaysAutoResize);
    const char* rows[][2] = {{"left drag", "orbit"},
                             {"right drag", "pan"},
                             {"wheel", "zoom"},
                             {"1 2 3 4", "the four views of Fig. 14"},
                             {"R", "reset the camera"},
                             {"W", "wireframe on/off"},
                             {"+ / -", "one collapse coarser / finer"},
                             {"PageDown / PageUp", "1 % of the vertices coarser / finer"},
                             {"End / Home", "the coarsest level / full resolution"},
                             {"F1 or ?", "this help"},
                             {"Esc", "quit"},
                             {"drop a file", "open it"}};
    for (auto& r : rows) {
        ImGui::TextUnformatted(r[0]);
        ImGui::SameLine(150);
        ImGui::TextUnformatted(r[1]);
    }
    ImGui::End();
}

Viewer* g_viewer = nullptr;

void on_drop(GLFWwindow*, int count, const char** paths) {
    if (count > 0 && g_viewer) g_viewer->open(paths[0]);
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

void draw_panel(Viewer& v) {
    UiState& ui = v.ui;
    // a wider panel at first use; it can be made wider or narrower (its corner)
    // and collapsed (its title bar), and the 3D view takes the area right of it.
    // Its height follows its content every frame (an expanded Blend section never pushes
    // Screenshot behind a scrollbar); its width is the user's, 430 px at first.
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    float width = ui.panel[2] > 0 ? ui.panel[2] : 430.0f;
    ImGui::SetNextWindowSize(ImVec2(width, 0), ImGuiCond_Always);
    ImGui::SetNextWindowSizeConstraints(ImVec2(300, 0), ImVec2(FLT_MAX, FLT_MAX));
    ImGui::Begin("lodlab");
    ImGui::PushItemWidth(-150); // room for every label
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
    if (v.builds.busy()) {
        // per-method progress of the background builds
        for (auto& job : v.builds.jobs()) {
            auto state = job->state.load();
            if (state != lodapp::BuildQueue::State::Queued && state != lodapp::BuildQueue::State::Running) continue;
            std::string label = job->method.name();
            if (label.size() > 24) label = label.substr(0, 21) + "...";
            label += state == lodapp::BuildQueue::State::Queued ? " (queued)" : "";
            ImGui::ProgressBar(float(job->progress.load()), ImVec2(-1, 0), label.c_str());
        }
        if (ImGui::Button("Cancel builds")) {
            v.builds.cancel();
            ui.status = "builds cancelled; the full-resolution mesh stays where a sequence is missing";
        }
    }
    auto method_combo = [&](const char* label, int* index) {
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
    };
    if (method_combo("method", &ui.method)) v.select(v.entries[size_t(ui.method)].method);
    if (ImGui::CollapsingHeader("Blend (paper section 6)")) {
        for (int m = 0; m < lod::kMeasureCount; ++m) {
            if (m == lod::kCanonicalMeasureCount && !ImGui::TreeNode("other readings")) break;
            ImGui::SliderFloat(lod::measure_info(lod::Measure(m)).name, &ui.weights[m], 0, 100);
            if (m == lod::kMeasureCount - 1) ImGui::TreePop();
        }
        ImGui::RadioButton("ratios: paper (Table 1)", &ui.ratio_mode, 0);
        ImGui::SameLine();
        ImGui::RadioButton("auto", &ui.ratio_mode, 1);
        if (!v.pending_select.empty()) {
            ImGui::TextDisabled("building the blend...");
        } else if (ImGui::Button("Build blend")) {
            lod::MethodDescriptor d;
            for (int m = 0; m < lod::kMeasureCount; ++m)
                d.weights[m] = ui.weights[m];
            d.ratio_mode = ui.ratio_mode ? lod::RatioMode::Auto : lod::RatioMode::Paper;
            if (d.active_count() > 0) {
                if (v.scene.find(d)) {
                    v.select(d);
                } else {
                    v.builds.enqueue({d});
                    v.pending_select = d.name();
                    ui.status = "building the blend in the background";
                }
            }
        }
    }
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
    if (ImGui::Checkbox("smooth", &ui.smooth)) v.apply_level();
    if (ui.smooth) {
        ImGui::SameLine();
        if (ImGui::Checkbox("full-res normals", &ui.base_normals)) v.apply_level();
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("Shade every level with the full-resolution mesh's vertex normals\n"
                              "(kept as attributes, as progressive meshes do) instead of the level's own");
    }
    ImGui::SameLine();
    ImGui::Checkbox("wireframe", &ui.wireframe);
    ImGui::SameLine();
    ImGui::Checkbox("classes / boundary", &ui.classes);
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
    const View views[4] = {View::AngledRight, View::Right, View::Left, View::AngledLeft};
    for (int i = 0; i < 4; ++i) {
        if (i) ImGui::SameLine();
        if (ImGui::Button(view_name(views[i]))) {
            ui.camera = camera_for_view(views[i]);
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
    ImGui::RadioButton("single", &ui.mode, 0);
    ImGui::SameLine();
    ImGui::RadioButton("compare", &ui.mode, 1);
    ImGui::SameLine();
    ImGui::RadioButton("field", &ui.mode, 2);
    if (ui.mode == 1) {
        ImGui::SliderInt("viewports", &ui.compare_count, 2, 8);
        for (int i = 0; i < ui.compare_count; ++i) {
            std::string label = "viewport " + std::to_string(i + 1);
            if (method_combo(label.c_str(), &ui.compare_methods[i])) v.meshes.clear(); // rebuilt at the next frame
        }
    }
    if (ui.mode == 2) {
        ImGui::Checkbox("automatic LOD", &ui.auto_lod);
        ImGui::SliderFloat("tau (pixels)", &ui.tau, 0.1f, 10.0f);
        const char* sources[] = {"measured (Hausdorff)", "measured mean", "estimate"};
        ImGui::Combo("LOD error", &ui.lod_error, sources, 3);
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("The per-level error tau is compared with: Metro's distance measured at a few\n"
                              "levels when the sequence was built, or the engine's accumulated estimate");
        if (ui.auto_lod) ImGui::SliderInt("triangle budget", &ui.budget, 0, 2000000, ui.budget ? "%d" : "off");
        if (!ui.auto_lod) ImGui::Checkbox("distance bands 0 / 60 / 90 %", &ui.bands);
        if (!ui.auto_lod && !ui.bands) ImGui::TextDisabled("every instance at the percentage above");
        if (ImGui::Button("reset field camera")) ui.field_camera = field_camera();
    }
    if (ImGui::Button("Screenshot")) ui.screenshot = true;
    ImGui::SameLine();
    ImGui::TextDisabled("F1: keys");
    if (ui.mode == 2 && !ui.field_stats.empty()) {
        ImGui::TextWrapped("%s", ui.field_stats.c_str());
        if (!ui.field_histogram.empty())
            ImGui::PlotHistogram("levels", ui.field_histogram.data(), int(ui.field_histogram.size()), 0,
                                 "instances by % removed, 0-100", 0.0f, FLT_MAX, ImVec2(0, 60));
    }
    ImGui::TextWrapped("%s", ui.status.c_str());
    ImGui::PopItemWidth();
    ImVec2 at = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
    ui.panel = {at.x, at.y, size.x, size.y};
    ImGui::End();
    draw_browser(v);
}

} // namespace

namespace {
// $XDG_CONFIG_HOME/lodlab/NAME, else ~/.config/lodlab/NAME (the directory created), else "".
std::string config_file(const char* name) {
    std::string base;
    if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg && *xdg)
        base = xdg;
    else if (const char* home = std::getenv("HOME"); home && *home)
        base = std::string(home) + "/.config";
    else
        return "";
    std::string dir = base + "/lodlab";
    ::mkdir(base.c_str(), 0755); // either may exist already
    ::mkdir(dir.c_str(), 0755);
    struct stat st;
    if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) return "";
    return dir + "/" + name;
}
} // namespace

static std::string imgui_settings_path() { return config_file("imgui.ini"); }

int run_window(const Options& options) {
    InputQueue input;
    if (!options.events.empty()) input.load_script(options.events); // a bad script: before any window
    bool display = std::getenv("DISPLAY") || std::getenv("WAYLAND_DISPLAY");
    glfwSetErrorCallback([](int code, const char* text) { std::fprintf(stderr, "GLFW error %d: %s\n", code, text); });
    if (!display || !glfwInit()) {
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
    // to the backend in order, one transition per key per frame.
    ImGui_ImplGlfw_InitForOpenGL(window, false);
    input.install(window);
    ImGui_ImplOpenGL3_Init("#version 330 core");
    {
        Viewer viewer;
        g_viewer = &viewer;
        viewer.renderer.create();
        // the window takes the same options as the headless modes.
        viewer.ui.method = viewer.entry_of(parse_method_or_blend(options.method, options.blend, options.ratios));
        viewer.ui.percent = float(options.percent);
        viewer.ui.mode = options.mode == "compare" ? 1 : options.mode == "field" ? 2 : 0;
        viewer.ui.smooth = options.smooth;
        viewer.ui.base_normals = options.normals == "base";
        {
            lod::LodError source;
            if (!lod::parse_lod_error(options.lod_error, &source))
                throw UsageError("--lod-error must be measured, mean or estimate");
            viewer.ui.lod_error = int(source);
        }
        viewer.ui.wireframe = options.wireframe;
        viewer.ui.classes = options.classes;
        viewer.ui.auto_lod = options.auto_lod == "on";
        viewer.ui.recent = load_recent();
        viewer.ui.tau = float(options.tau);
        viewer.ui.budget = int(std::min<long long>(options.budget, 2000000));
        View start_view;
        if (!parse_view(options.view, &start_view)) throw UsageError("unknown view '" + options.view + "'");
        viewer.ui.camera = camera_for_view(start_view);
        viewer.ui.up_axis = options.up == "z" ? 1 : 0;
        viewer.ui.fit_request = true;
        if (!options.compare.empty()) {
            std::stringstream list(options.compare);
            int n = 0;
            for (std::string item; std::getline(list, item, ',');) {
                if (n == 8) throw UsageError("--compare takes at most 8 methods in a window");
                viewer.ui.compare_methods[n++] = viewer.entry_of(parse_method_or_blend(item, "", options.ratios));
            }
            if (n < 2) throw UsageError("--compare takes 2 to 8 methods in a window");
            viewer.ui.compare_count = n;
            viewer.ui.mode = 1;
        }
        viewer.open(options.mesh);
        int last_mode = viewer.ui.mode, frame = 0;
        long long frames_while_building = 0, script_frame = 0;
        glfwSetDropCallback(window, on_drop);
        double last_x = 0, last_y = 0;
        while (!glfwWindowShouldClose(window)) {
            auto frame_start = std::chrono::steady_clock::now();
            // an idle window waits for events instead of redrawing flat out.
            bool building = viewer.builds.busy();
            bool scripted = !input.script_done() || !input.empty();
            bool animating = building || scripted || viewer.ui.mode == 2 || options.screenshot_after > 0;
            if (animating)
                glfwPollEvents();
            else
                glfwWaitEventsTimeout(0.5);
            viewer.poll_builds();
            if (building) ++frames_while_building;
            // a script's frames count once the builds are over, so that it acts on the sequences
            if (!building) input.feed_script(script_frame++);
            input.drain();
            ImGui_ImplOpenGL3_NewFrame();
            ImGui_ImplGlfw_NewFrame();
            ImGui::NewFrame();
            draw_panel(viewer);
            draw_help(&viewer.ui.help);
            ImGuiIO& io = ImGui::GetIO();
            double x, y;
            glfwGetCursorPos(window, &x, &y);
            Camera& cam = viewer.ui.mode == 2 ? viewer.ui.field_camera : viewer.ui.camera;
            if (!io.WantCaptureMouse) {
                if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) {
                    cam.yaw -= float(x - last_x) * 0.4f;
                    cam.pitch = std::max(-89.0f, std::min(89.0f, cam.pitch + float(y - last_y) * 0.4f));
                }
                if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS) {
                    glm::mat4 inv = glm::inverse(cam.view());
                    glm::vec3 right(inv[0]), up(inv[1]);
                    cam.target -= (right * float(x - last_x) - up * float(y - last_y)) * 0.002f * cam.distance;
                }
                if (io.MouseWheel != 0) cam.distance = std::max(0.05f, cam.distance * std::pow(0.9f, io.MouseWheel));
            }
            if (!io.WantCaptureKeyboard) {
                const View views[4] = {View::AngledRight, View::Right, View::Left, View::AngledLeft};
                for (int i = 0; i < 4; ++i)
                    if (ImGui::IsKeyPressed(GLFW_KEY_1 + i)) cam = camera_for_view(views[i]);
                if (ImGui::IsKeyPressed(GLFW_KEY_R))
                    cam = viewer.ui.mode == 2 ? field_camera() : camera_for_view(View::AngledRight);
                if (ImGui::IsKeyPressed(GLFW_KEY_W)) viewer.ui.wireframe = !viewer.ui.wireframe;
                // ProgViewer's keys: one collapse, 1 % of the vertices, the ends of the sequence
                bool shift = io.KeyShift;
                long long one_percent = viewer.current ? std::max<long long>(1, viewer.current->vertex_count / 100) : 1;
                if (ImGui::IsKeyPressed(GLFW_KEY_KP_ADD) || (ImGui::IsKeyPressed(GLFW_KEY_EQUAL) && shift))
                    viewer.step_level(1);
                if (ImGui::IsKeyPressed(GLFW_KEY_MINUS) || ImGui::IsKeyPressed(GLFW_KEY_KP_SUBTRACT))
                    viewer.step_level(-1);
                if (ImGui::IsKeyPressed(GLFW_KEY_PAGE_DOWN)) viewer.step_level(one_percent);
                if (ImGui::IsKeyPressed(GLFW_KEY_PAGE_UP)) viewer.step_level(-one_percent);
                if (ImGui::IsKeyPressed(GLFW_KEY_END)) viewer.step_level(1LL << 40);
                if (ImGui::IsKeyPressed(GLFW_KEY_HOME)) viewer.step_level(-(1LL << 40));
                if (ImGui::IsKeyPressed(GLFW_KEY_F1) || (ImGui::IsKeyPressed(GLFW_KEY_SLASH) && shift))
                    viewer.ui.help = !viewer.ui.help;
                if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) glfwSetWindowShouldClose(window, GLFW_TRUE);
            }
            last_x = x;
            last_y = y;
            int w, h;
            glfwGetFramebufferSize(window, &w, &h);
            glBindFramebuffer(GL_FRAMEBUFFER, 0);
            // The 3D view: the area right of the panel when the panel sits on the left.
            int x0 = 0;
            const auto& panel = viewer.ui.panel;
            if (panel[2] > 0 && panel[0] < 0.5f * float(w) && panel[0] + panel[2] < 0.75f * float(w))
                x0 = std::max(0, int(panel[0] + panel[2]) + 4);
            int vw = std::max(1, w - x0);
            viewer.ui.camera.z_up = viewer.ui.field_camera.z_up = viewer.ui.up_axis == 1;
            if (viewer.ui.fit_request) {
                viewer.ui.fit_request = false;
                viewer.ui.camera.target = glm::vec3(0.0f);
                viewer.ui.camera.distance = viewer.ui.camera.fit_distance(float(vw) / float(std::max(h, 1)));
            }
            DrawStyle style;
            style.smooth = viewer.ui.smooth;
            style.base_normals = viewer.ui.base_normals;
            style.wireframe = viewer.ui.wireframe;
            style.show_classes = viewer.ui.classes;
            if (viewer.ui.mode != last_mode) {
                if (viewer.ui.mode == 0 && viewer.current)
                    viewer.select(viewer.entries[size_t(viewer.ui.method)].method);
                last_mode = viewer.ui.mode;
            }
            glClearColor(0.16f, 0.17f, 0.2f, 1);
            glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
            if (viewer.ui.mode == 0 && !viewer.meshes.empty()) {
                viewer.renderer.begin_frame(x0, 0, vw, h);
                viewer.renderer.draw(*viewer.meshes[0], cam, float(vw) / float(std::max(h, 1)), style);
            } else if (viewer.ui.mode == 1) {
                // side by side: one method per viewport, cameras locked, same percentage
                int n = viewer.ui.compare_count;
                viewer.sync_compare();
                int cols = n <= 2 ? n : (n <= 4 ? 2 : 4), rows = (n + cols - 1) / cols;
                int tw = vw / cols, th = h / rows;
                glClearColor(0, 0, 0, 1);
                glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
                viewer.ui.tile_labels.clear();
                // each tile fits the model as the whole free area would
                Camera tile_cam = cam;
                float full_aspect = float(vw) / float(std::max(h, 1)), tile_aspect = float(tw) / float(std::max(th, 1));
                tile_cam.distance *= cam.fit_distance(tile_aspect) / cam.fit_distance(full_aspect);
                for (int i = 0; i < n; ++i) {
                    int cx = x0 + (i % cols) * tw, cy = h - (i / cols + 1) * th;
                    viewer.renderer.begin_frame(cx + 1, cy + 1, tw - 2, th - 2);
                    viewer.renderer.draw(*viewer.meshes[size_t(i)], tile_cam, tile_aspect, style);
                    const GpuMesh& gm = *viewer.meshes[size_t(i)];
                    char label[160];
                    // two short lines, clipped to the tile, so that 8 tiles' labels never overlap
                    std::snprintf(
                        label, sizeof label, "%s\n%u faces  err %.3g%s",
                        viewer.entries[size_t(viewer.shown[size_t(i)])].label.c_str(), gm.triangle_count(),
                        gm.replayer().error(),
                        i < int(viewer.shown_pending.size()) && viewer.shown_pending[size_t(i)] ? "  (building)" : "");
                    ImVec4 clip(float(cx + 2), float(h - cy - th), float(cx + tw - 2), float(h - cy));
                    ImGui::GetForegroundDrawList()->AddText(ImGui::GetFont(), ImGui::GetFontSize(),
                                                            ImVec2(float(cx + 8), float(h - cy - th + 8)),
                                                            IM_COL32_WHITE, label, nullptr, 0.0f, &clip);
                    viewer.ui.tile_labels.push_back({{cx + 8, h - cy - th + 8}, label});
                }
            } else if (viewer.ui.mode == 2 && viewer.current) {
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
                // a depth read-back now and then, and on every frame of a scripted capture
                fs.count_pixels = ui.field_frames++ % 15 == 0 || options.screenshot_after > 0;
                FieldStats stats = run_field_frames(viewer.renderer, viewer.scene, *viewer.current, viewer.field, fs, w,
                                                    h, 1); // the field fills the window: a backdrop
                ui.field_triangles = stats.triangles;
                if (fs.count_pixels) ui.field_pixels = stats.covered_pixels;
                ui.field_frame_ms.push_back(ui.frame_ms);
                if (ui.field_frame_ms.size() > 60) ui.field_frame_ms.erase(ui.field_frame_ms.begin());
                ui.field_histogram.assign(10, 0.0f);
                double n = double(viewer.current->vertex_count);
                for (size_t level : stats.levels)
                    ui.field_histogram[std::min<size_t>(9, size_t(10.0 * double(level) / n))] += 1.0f;
                std::vector<double> sorted = ui.field_frame_ms;
                std::sort(sorted.begin(), sorted.end());
                char line[200];
                std::snprintf(line, sizeof line,
                              "field: %zu triangles drawn, %.2f per covered pixel (%zu px), frame median %.1f ms",
                              ui.field_triangles,
                              ui.field_pixels ? double(ui.field_triangles) / double(ui.field_pixels) : 0.0,
                              ui.field_pixels, sorted.empty() ? 0.0 : sorted[sorted.size() / 2]);
                ui.field_stats = line;
                // a sequence without readings (a .lodseq built with --measure-samples 0) is chosen by
                // the estimate: say so rather than let "measured" mislead
                if (fs.auto_lod && fs.lod_error != lod::LodError::Estimate && !viewer.current->measured())
                    ui.field_stats += "; LOD by the estimate: this sequence holds no measured error";
            }
            ImGui::Render(); // after the 3D views: compare mode adds its labels to the foreground list
            if (viewer.ui.screenshot) {
                viewer.ui.screenshot = false;
                try {
                    // the 3D view without the panel; in compare mode each tile labelled with its
                    // method, faces and error, as the headless grid is
                    Image shot = read_framebuffer(w, h);
                    if (viewer.ui.mode == 1)
                        for (auto& [at, text] : viewer.ui.tile_labels)
                            shot.text(at[0], at[1], text, 2);
                    write_png("lodview_screenshot.png", shot);
                    viewer.ui.status = "wrote lodview_screenshot.png";
                } catch (const std::exception& e) {
                    viewer.ui.status = e.what();
                }
            }
            ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
            // Scripted capture: the whole window, panel and labels included, and what
            // each viewport shows; the frames count once every background build is over.
            if (options.screenshot_after > 0 && !building && !viewer.builds.busy() && !scripted &&
                ++frame >= options.screenshot_after) {
                write_window_capture(options.out.empty() ? "lodview_window.png" : options.out, viewer, options, w, h,
                                     frames_while_building);
                glfwSetWindowShouldClose(window, GLFW_TRUE);
            }
            glfwSwapBuffers(window);
            viewer.ui.frame_ms =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - frame_start).count();
            viewer.ui.frame_history.push_back(float(viewer.ui.frame_ms));
            if (viewer.ui.frame_history.size() > 120) viewer.ui.frame_history.erase(viewer.ui.frame_history.begin());
        }
        g_viewer = nullptr;
    }
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window);
    glfwTerminate();
    return 0;
}

} // namespace lodview
