// lodview's window: what it shows (Viewer: the scene, its sequences, the meshes on the GPU)
// and the panel's state (UiState). window.cpp runs the loop, panels.cpp draws the panels.
#pragma once

#include "build_queue.h"
#include "lodview/field.h"
#include "lodview/options.h"
#include "lodview/renderer.h"
#include "lodview/scene.h"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <memory>
#include <string>
#include <vector>

namespace lodview {

/// The window's three modes.
enum class ViewerMode : int { Single = 0, Compare = 1, Field = 2 };

/// $XDG_CONFIG_HOME/lodlab/NAME, else ~/.config/lodlab/NAME (the directory created), else "".
std::string config_file(const char* name);
/// Recently opened files: one path a line in the config directory beside imgui.ini.
std::vector<std::string> load_recent();
/// Puts `opened` first in `recent` (at most 8) and saves the list.
void remember(std::vector<std::string>& recent, const std::string& opened);

// What the method combos offer: every measure and reading, "fastest", then each blend built in
// this session ("blend 1", ...), so a blend stays selectable after another method is picked.
struct MethodEntry {
    lod::MethodDescriptor method;
    std::string label;   // short: it heads a compare viewport
    std::string tooltip; // the full descriptor (a blend's weights and ratio mode)
};

std::vector<MethodEntry> base_entries();

struct UiState {
    int method = int(lod::kDefaultMeasure); // index into Viewer::entries
    float weights[lod::kMeasureCount] = {45, 20, 60, 95, 0, 0, 0, 0};
    int ratio_mode = 0;
    float percent = 0;
    int vertex_target = 0;
    bool smooth = false, wireframe = false, classes = false;
    bool base_normals = false; // smooth shading with the full-resolution normals at every level
    bool normal_map = false;   // the appearance shaded by the baked normal map (Viewer::normal_map)
    int normal_map_size = 1024;
    int shading = 0;   // Shading: appearance, plain, normals, uv checker
    int lod_error = 0; // field: 0 measured, 1 mean, 2 estimate, 3 appearance (lod::LodError's order)
    ViewerMode mode = ViewerMode::Single;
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
    size_t field_triangles = 0, field_pixels = 0, field_culled = 0;
    long long field_frames = 0;
    int transition = 0;           // field: a level change is 0 at once, 1 a geomorph, 2 a crossfade (Transition)
    float transition_ms = 250.0f; // ... over this long
    // the field's clock, seconds: the wall clock, or 1/60 s a frame in a scripted run (--events,
    // --screenshot-after), so that a capture shows the same moment of a transition every time
    double field_clock = 0;
    bool fixed_step = false;
    size_t field_morphing = 0;                                           // instances mid-transition in the last frame
    std::vector<std::pair<std::array<int, 2>, std::string>> tile_labels; // compare: top-left corner, text
    bool screenshot = false;   // write the 3D view (without the panel) after this frame
    bool save_level = false;   // write the level on screen as a mesh after this frame
    int save_format = 0;       // index into lod::mesh_formats()
    bool animate = false;      // the level sweeps from full resolution to the coarsest and back
    float animate_step = 0.5f; // percent of the vertices a frame, signed
    bool quit_confirm = false; // the "quit with work in flight?" question is open
    // a left double click in the 3D view: the window pixel, to become the pivot once drawn
    std::array<float, 2> pick{0, 0};
    bool pick_request = false;
    bool error_map = false;   // colour by the deviation from the original (single and compare)
    float error_scale = 1.0f; // ... red at this percentage of the bounding-box diagonal
    double deviation_ms = 0;  // the last error map's computation, all viewports
    bool overlay = false;     // the original's edges over the level
    // a glTF's animation (Scene::animation): -1 none (the mesh as simplified), a clip, or
    // clip_count() for the rest pose; playing advances clip_time by the wall clock
    int clip = -1;
    bool playing = true;
    double clip_time = 0;
    std::string animation_option = "auto"; // --animation, applied to each file opened
    std::chrono::steady_clock::time_point clip_clock{};
    Camera camera = camera_for_view(View::AngledRight);
};

struct Viewer {
    Scene scene;
    /// The fold budget of every sequence built in the window (--fold-budget; 0: off).
    double fold_budget_percent = lod::kDefaultFoldBudgetPercent;
    /// The user named the method (--method, --blend, or a pick in the panel): a .lodseq opened
    /// later opens on it, not on its first sequence.
    bool method_named = false;
    Renderer renderer;
    std::vector<std::unique_ptr<GpuMesh>> meshes; // one per viewport (compare) or one (single)
    const lod::ProgressiveSequence* current = nullptr;
    std::vector<std::unique_ptr<GpuMesh>> field;
    // The base's baked normal map (lod::bake_normal_map), baked when first asked for and given
    // to every mesh made after; null when the mesh has none to bake.
    std::shared_ptr<const NormalMapTexture> normal_map;
    bool normal_map_baked = false;
    void bake_normal_map_once() {
        if (normal_map_baked || !ui.normal_map) return;
        normal_map_baked = true;
        std::vector<std::string> warnings;
        normal_map = bake_normal_map_texture(scene.base, ui.normal_map_size, &warnings);
        for (const std::string& w : warnings)
            scene.warnings.push_back(w);
        if (!warnings.empty()) ui.status = warnings.back();
        for (auto& m : meshes)
            m->set_normal_map(normal_map);
        field.clear(); // made again, with the map
    }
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

    // Reads the file on a thread of its own, so that the window keeps drawing (the old model
    // stays on screen, and the panel says what is being read); poll_open() takes it over once
    // read. A file that cannot be read leaves the old model up and shows the error.
    void open(const std::string& path) {
        if (loading()) {
            ui.status = "still reading " + reading_path + "; open " + path + " once it is read";
            return;
        }
        reading_path = path;
        reading_since = std::chrono::steady_clock::now();
        const double fold_budget = fold_budget_percent;
        reading = std::async(std::launch::async, [path, fold_budget] {
            Opened next;
            next.scene.fold_budget_percent = fold_budget;
            next.scene.load(path);
            // the full-resolution mesh, shown until a sequence is built
            next.placeholder = std::make_unique<lod::ProgressiveSequence>(unsimplified(next.scene.base));
            return next;
        });
        ui.status = "reading " + path;
    }
    bool loading() const { return reading.valid(); }
    // Each frame: once the file is read, it replaces the model on screen and the sequences
    // start building behind it: the method on screen first, then the compare viewports', then
    // the canonical eight. This cancels the builds of the model it replaces.
    void poll_open() {
        if (!loading() || reading.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
        Opened next;
        try {
            next = reading.get();
        } catch (const std::exception& e) {
            ui.status = e.what(); // the old model stays
            return;
        }
        const std::string path = reading_path;
        builds.reset(std::make_shared<const lod::Mesh>(next.scene.base));
        scene = std::move(next.scene);
        placeholder = std::move(next.placeholder);
        meshes.clear();
        field.clear();
        shown.clear();
        pending_select.clear();
        original_tree.reset();
        original_mesh.reset();
        normal_map.reset();
        normal_map_baked = false;
        bake_normal_map_once();
        std::snprintf(ui.path, sizeof ui.path, "%s", path.c_str());
        ui.fit_request = true; // every newly opened model is framed
        try {
            size_t clip = animation_clip(ui.animation_option, scene.animation, true);
            ui.clip = clip == SIZE_MAX ? -1 : int(clip);
        } catch (const UsageError& e) { // a clip this file does not have: its first, if any
            ui.status = e.what();
            ui.clip = scene.animation.clip_count() > 0 ? 0 : -1;
        }
        ui.clip_clock = std::chrono::steady_clock::now();
        title_stale = true;
        summary_pending = true;
        // a .lodseq opens on its first sequence, a mesh on lod::default_measure's, unless a method
        // was named (on the command line, or by picking one since)
        if (!method_named) ui.method = entry_of(scene.shown_method(entries[size_t(ui.method)].method, false));
        std::vector<lod::MethodDescriptor> wanted = {entries[size_t(ui.method)].method};
        if (ui.mode == ViewerMode::Compare)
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
        char line[600];
        std::snprintf(line, sizeof line, "opened %s (read in %.1f s)", path.c_str(),
                      std::chrono::duration<double>(opened_at - reading_since).count());
        set_status_with_warnings(line);
        remember(ui.recent, path);
    }
    // The status line, with the reader's warnings of the model on screen after it: they stay in
    // view as long as the status concerns that model.
    void set_status_with_warnings(const std::string& line) {
        ui.status = line;
        for (const std::string& w : scene.warnings)
            ui.status += "; warning: " + w;
    }
    struct Opened {
        Scene scene;
        std::unique_ptr<lod::ProgressiveSequence> placeholder;
    };
    std::future<Opened> reading;
    std::string reading_path;
    std::chrono::steady_clock::time_point reading_since;
    // Each frame: takes the sequences finished since the last one and swaps them in.
    void poll_builds() {
        std::vector<std::string> errors;
        std::vector<std::unique_ptr<lod::ProgressiveSequence>> done = builds.take_finished(&errors);
        for (const std::string& e : errors)
            ui.status = e;
        for (auto& seq : done)
            if (!scene.find(seq->method)) scene.sequences.push_back(std::move(seq));
        // the measured error of sequences on screen already: automatic LOD and the labels use it
        // from the next frame
        for (auto& measured : builds.take_readings())
            for (auto& seq : scene.sequences)
                if (seq->method.name() == measured->method.name() && !seq->measured())
                    lodapp::BuildQueue::copy_readings(*measured, seq.get());
        // a blend awaited whose build failed or was cancelled (Cancel builds) is awaited no more
        // (whatever arrived is in the scene by now)
        if (!pending_select.empty() && !builds.pending_name(pending_select)) {
            bool arrived = false;
            for (auto& seq : scene.sequences)
                arrived |= seq->method.name() == pending_select;
            if (!arrived) pending_select.clear();
        }
        poll_live_blend();
        if (done.empty()) {
            report_summary();
            return;
        }
        if (!pending_select.empty()) {
            for (auto& seq : scene.sequences)
                if (seq->method.name() == pending_select) {
                    pending_select.clear();
                    select(seq->method);
                    char line[160];
                    std::snprintf(
                        line, sizeof line, "%s built in %.1f s", entries[size_t(ui.method)].label.c_str(),
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - blend_asked_at).count());
                    ui.status = line;
                    break;
                }
        }
        if (showing_placeholder() && scene.find(entries[size_t(ui.method)].method))
            select(entries[size_t(ui.method)].method);
        meshes_stale = true; // compare viewports pick up what arrived at the next sync
        report_summary();
    }
    // Once, when the builds an Open started are over: a later build (a blend) reports itself.
    void report_summary() {
        if (summary_pending && !builds.busy() && pending_select.empty()) {
            summary_pending = false;
            char line[600];
            size_t built = 0; // the rest came with a .lodseq
            for (const auto& job : builds.jobs())
                built += job->state == lodapp::BuildQueue::State::Done;
            std::snprintf(line, sizeof line,
                          "opened %s: %zu sequences, %zu built and measured in the background in %.1f s",
                          scene.source.c_str(), scene.sequences.size(), built,
                          std::chrono::duration<double>(std::chrono::steady_clock::now() - opened_at).count());
            set_status_with_warnings(line);
        }
    }
    // The blend the weight sliders ask for (panels.cpp): built as soon as they move, one build at
    // a time. A change while it builds cancels that build, and the newest weights build once it
    // has stopped; the blend is shown as soon as its collapses are done (its measured error
    // follows).
    lod::MethodDescriptor live_wanted;
    bool live_changed = false;
    std::string live_building; // the name of the slider blend being built, if any
    void want_blend(const lod::MethodDescriptor& d) {
        live_wanted = d;
        live_changed = true;
        poll_live_blend();
    }
    void poll_live_blend() {
        if (!live_changed) return;
        const lod::MethodDescriptor d = live_wanted;
        if (!live_building.empty() && live_building != d.name() && builds.pending_name(live_building)) {
            builds.cancel_job(live_building); // wait for it to stop: at most one slider build at a time
            return;
        }
        live_changed = false;
        if (d.active_count() == 0) { // every weight at 0: nothing to build
            if (pending_select == live_building) pending_select.clear();
            live_building.clear();
            return;
        }
        method_named = true; // a .lodseq opened later keeps this choice
        if (scene.find(d)) { // built earlier in this session
            pending_select.clear();
            live_building.clear();
            const bool other = entries[size_t(ui.method)].method.name() != d.name();
            if (other) select(d);
            // the status no longer says a build is on its way (one for other weights was cancelled)
            if (other || ui.status == kBuildingBlend)
                ui.status = entries[size_t(ui.method)].label + " (built earlier in this session)";
            return;
        }
        if (live_building == d.name() && builds.pending(d)) return; // already on its way
        builds.enqueue({d});
        pending_select = live_building = d.name();
        blend_asked_at = std::chrono::steady_clock::now();
        ui.status = kBuildingBlend;
    }
    static constexpr const char* kBuildingBlend = "building the blend in the background";
    bool meshes_stale = false;
    std::chrono::steady_clock::time_point opened_at, blend_asked_at;
    bool summary_pending = false;  // the "opened ...: N sequences" line is still to come
    bool title_stale = true;       // the window title does not name the file on screen yet
    std::string title = "lodview"; // "lodview - FILE"
    // The error map (UiState::error_map): the original's closest-point tree, built once a file,
    // and each viewport's deviation brought up to its level.
    std::unique_ptr<lod::ClosestPointTree> original_tree;
    void refresh_error_maps() {
        if (!ui.error_map || ui.mode == ViewerMode::Field || meshes.empty()) return;
        if (!original_tree) original_tree = std::make_unique<lod::ClosestPointTree>(scene.base);
        double ms = 0;
        for (auto& m : meshes)
            ms += m->update_deviation(scene.base, *original_tree);
        if (ms > 0) ui.deviation_ms = ms;
    }
    // The pose of this frame (UiState::clip), the clip's time advanced while it plays.
    void update_pose() {
        const lod::SceneAnimation& a = scene.animation;
        auto now = std::chrono::steady_clock::now();
        double dt = std::chrono::duration<double>(now - ui.clip_clock).count();
        ui.clip_clock = now;
        if (a.empty() || ui.clip < 0 || size_t(ui.clip) > a.clip_count()) {
            renderer.clear_pose();
            return;
        }
        if (ui.playing && size_t(ui.clip) < a.clip_count()) {
            double d = a.clip_duration(size_t(ui.clip));
            ui.clip_time = d > 0 ? std::fmod(ui.clip_time + dt, d) : 0.0;
        }
        renderer.set_pose(a, size_t(ui.clip), ui.clip_time);
    }
    bool playing() const { return ui.playing && ui.clip >= 0 && size_t(ui.clip) < scene.animation.clip_count(); }
    // The overlay (UiState::overlay): the original mesh, drawn as edges over the level.
    std::unique_ptr<GpuMesh> original_mesh;
    const GpuMesh* overlay_mesh() {
        if (!ui.overlay || !placeholder) return nullptr;
        if (!original_mesh) {
            original_mesh = std::make_unique<GpuMesh>();
            original_mesh->create(scene.base, *placeholder, &scene.animation);
        }
        return original_mesh.get();
    }
    void select(const lod::MethodDescriptor& method) {
        ui.method = entry_of(method);
        current = &sequence_or_placeholder(method);
        meshes.clear();
        meshes.push_back(std::make_unique<GpuMesh>());
        meshes.back()->create(scene.base, *current, &scene.animation);
        meshes.back()->set_normal_map(normal_map);
        for (const std::string& w : meshes.back()->texture_warnings()) // an image that would not decode
            if (std::find(scene.warnings.begin(), scene.warnings.end(), w) == scene.warnings.end())
                scene.warnings.push_back(w);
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
            mesh->create(scene.base, seq, &scene.animation);
            mesh->set_normal_map(normal_map);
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

} // namespace lodview
