// lodview's field scene.
#include "lodview/field.h"

#include "cli_support.h"
#include "lodlab/io.h"
#include "lodview/capture.h"
#include "lodview/image.h"

#include <glm/gtc/matrix_access.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

using lodapp::Json;

namespace lodview {

const char* transition_name(Transition t) {
    return t == Transition::Geomorph ? "geomorph" : t == Transition::Crossfade ? "crossfade" : "none";
}

bool parse_transition(const std::string& name, Transition* out) {
    for (Transition t : {Transition::None, Transition::Geomorph, Transition::Crossfade})
        if (name == transition_name(t)) {
            *out = t;
            return true;
        }
    return false;
}

Camera field_camera() {
    Camera camera;
    camera.yaw = 0;
    camera.pitch = 12;
    camera.distance = 1.8f;
    camera.target = glm::vec3(0, 0, 0);
    return camera;
}

FieldStats run_field_frames(Renderer& renderer, const Scene& scene, const lod::ProgressiveSequence& seq,
                            std::vector<std::unique_ptr<GpuMesh>>& instances, const FieldSettings& settings, int width,
                            int height, int frames) {
    FieldStats stats;
    Camera camera = settings.camera ? *settings.camera : field_camera();
    int n = settings.grid;
    if (instances.size() != size_t(n * n)) {
        instances.clear();
        for (int i = 0; i < n * n; ++i) {
            instances.push_back(std::make_unique<GpuMesh>());
            instances.back()->create(scene.base, seq);
            instances.back()->set_normal_map(settings.normal_map);
        }
    }
    stats.levels.assign(instances.size(), 0);
    stats.in_view.assign(instances.size(), 1);
    glm::vec3 eye = camera.eye();
    const int ss = std::max(1, settings.supersample);
    // Frustum culling: the planes of projection * view (Gribb & Hartmann's
    // extraction), each instance a sphere of radius 0.5 (the unit diagonal) around its offset.
    glm::mat4 vp = camera.projection(float(width) / float(height)) * camera.view();
    glm::vec4 planes[6];
    for (int k = 0; k < 3; ++k) {
        planes[2 * k] = glm::row(vp, 3) + glm::row(vp, k);
        planes[2 * k + 1] = glm::row(vp, 3) - glm::row(vp, k);
    }
    for (glm::vec4& p : planes)
        p /= glm::length(glm::vec3(p));
    auto visible = [&](glm::vec3 c) {
        for (const glm::vec4& p : planes)
            if (glm::dot(glm::vec3(p), c) + p.w < -0.5f) return false;
        return true;
    };
    // Where each instance sits, whether it is in view and how many pixels its diagonal spans: the
    // camera does not move within one call, so once for all its frames.
    std::vector<glm::vec3> offsets(size_t(n * n));
    std::vector<char> in_view(size_t(n * n));
    std::vector<double> pixels(size_t(n * n));
    for (int i = 0; i < n * n; ++i) {
        // rows recede into the distance: row r sits at z = -r * spacing
        offsets[size_t(i)] =
            glm::vec3(float(i % n - (n - 1) / 2.0) * settings.spacing, 0.0f, -float(i / n) * settings.spacing);
        in_view[size_t(i)] = !settings.cull || visible(offsets[size_t(i)]);
        // unit diagonal, in display pixels
        pixels[size_t(i)] = camera.pixels_per_unit(glm::length(offsets[size_t(i)] - eye), height / ss);
    }
    // Triangle budget: one tau for the instances in view, the smallest that fits
    std::vector<size_t> budget_levels(size_t(n * n), 0);
    if (settings.auto_lod && settings.budget > 0) {
        std::vector<double> shown;
        std::vector<size_t> which;
        for (size_t i = 0; i < in_view.size(); ++i)
            if (in_view[i]) {
                shown.push_back(pixels[i]);
                which.push_back(i);
            }
        std::vector<size_t> levels;
        stats.tau_used = lod::levels_for_budget(seq, shown, settings.budget, &levels, settings.lod_error);
        for (size_t k = 0; k < which.size(); ++k)
            budget_levels[which[k]] = levels[k];
    }
    for (int f = 0; f < frames; ++f) {
        auto start = std::chrono::steady_clock::now();
        renderer.begin_frame(0, 0, width, height);
        size_t triangles = 0, culled = 0, morphing = 0;
        const uint64_t frame = settings.frame + uint64_t(f);
        const double now = settings.time + double(f) * settings.frame_seconds;
        for (int i = 0; i < n * n; ++i) {
            glm::vec3 offset = offsets[size_t(i)];
            GpuMesh& m = *instances[size_t(i)];
            // a level change of an instance on screen the frame before is seen: it morphs; one
            // that comes into view takes its level at once (and is not held: no frame showed it)
            const bool seen = m.drawn_frame() != 0 && m.drawn_frame() + 1 == frame;
            const bool hold = settings.hold_levels && seen;
            size_t level = 0;
            if (hold) {
                level = m.destination();
            } else if (settings.auto_lod && settings.budget > 0) {
                level = budget_levels[size_t(i)];
            } else if (settings.auto_lod) {
                level =
                    lod::select_level(seq, pixels[size_t(i)], settings.tau_pixels, m.destination(), settings.lod_error);
            } else if (settings.band_percent.size() == 3) {
                // classic mode: distance bands -> percentages
                float depth = glm::length(offset - eye);
                int band = depth < settings.band_distance[0] ? 0 : depth < settings.band_distance[1] ? 1 : 2;
                level = seq.level_for_percent(settings.band_percent[size_t(band)]);
            } else {
                level = seq.level_for_percent(settings.fixed_percent);
            }
            stats.levels[size_t(i)] = level;
            stats.in_view[size_t(i)] = in_view[size_t(i)];
            if (!in_view[size_t(i)]) {
                ++culled;
                continue; // off screen: neither replayed nor drawn
            }
            m.set_smooth(settings.style.smooth, settings.style.base_normals);
            if (hold) {
                // drawn as the frame before left it
            } else if (settings.transition != Transition::None && seen && settings.transition_seconds > 0) {
                if (m.morphing()) {
                    double progress = (now - m.morph_start()) / settings.transition_seconds;
                    if (progress >= 1.0)
                        m.end_morph();
                    else
                        m.set_morph(float(progress));
                }
                // the new level's first frame still draws the old one: progress 0
                if (!m.morphing() && level != m.level())
                    m.begin_morph(m.level(), level, now, settings.transition == Transition::Crossfade);
            } else if (level != m.level() || m.morphing()) {
                m.set_level(level);
            }
            if (!settings.hold_levels) m.set_drawn_frame(frame);
            morphing += m.morphing();
            renderer.draw(m, camera, float(width) / float(height), settings.style, offset);
            triangles += m.triangle_count();
        }
        stats.morphing = morphing;
        if (settings.count_pixels && f == frames - 1) {
            // covered pixels: depth written, from the frame just drawn; a display pixel is
            // covered when any of its ss x ss samples is
            std::vector<unsigned char> covered = box_any(read_covered(width, height), width, height, ss);
            stats.covered_pixels = size_t(std::count(covered.begin(), covered.end(), 1));
        }
        glFinish();
        check_gl("frame");
        stats.frame_ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        stats.triangles = triangles;
        stats.culled = culled;
    }
    return stats;
}

Camera field_path_camera(const FieldSettings& settings, int k, int frames) {
    Camera camera = settings.camera ? *settings.camera : field_camera();
    const double s = frames > 1 ? double(k) / double(frames - 1) : 0.0;
    // forward at half a row a second (60 frames a second), turning 3 degrees either side
    camera.target.z -= float(0.5 * double(settings.spacing) * double(k) / 60.0);
    camera.yaw += float(3.0 * std::sin(6.283185307179586 * s));
    return camera;
}

namespace {

// Two frames of one size (RGB rows), pixel by pixel: a channel apart by more than this is a
// difference (8/255, as the field's comparison has always counted).
constexpr int kPixelTolerance = 8;

// The pixel at byte offset i differs between the two frames in some channel.
bool pixel_differs(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b, size_t i) {
    bool differs = false;
    for (size_t c = i; c < i + 3; ++c)
        differs |= std::abs(int(a[c]) - int(b[c])) > kPixelTolerance;
    return differs;
}

// Covered pixels (not the background `bg` in either frame) and those among them where the
// frames differ.
std::pair<size_t, size_t> compare_frames(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b,
                                         const unsigned char* bg) {
    size_t covered = 0, differ = 0;
    for (size_t i = 0; i + 2 < a.size(); i += 3) {
        auto is_bg = [&](const std::vector<unsigned char>& f) {
            return f[i] == bg[0] && f[i + 1] == bg[1] && f[i + 2] == bg[2];
        };
        covered += !(is_bg(a) && is_bg(b));
        differ += pixel_differs(a, b, i);
    }
    return {covered, differ};
}

// The same camera with every instance at full resolution (--reference).
FieldSettings full_resolution(FieldSettings settings) {
    settings.auto_lod = false;
    settings.band_percent.clear();
    settings.fixed_percent = 0;
    settings.transition = Transition::None;
    settings.style.normal_map = false; // the file's own look
    return settings;
}

// Measuring costs about as much as building again; only automatic LOD needs it.
bool settings_need_measure(const Options& o, lod::LodError source) {
    return o.auto_lod == "on" && source != lod::LodError::Estimate;
}

double mean_of(const std::vector<double>& x) {
    double sum = 0;
    for (double v : x)
        sum += v;
    return x.empty() ? 0.0 : sum / double(x.size());
}

double max_of(const std::vector<double>& x) { return x.empty() ? 0.0 : *std::max_element(x.begin(), x.end()); }

// --path: the fly-through, one frame at a time at 60 frames a second of the field's clock, each
// frame with its full-resolution twin when --reference asks.
template <typename ReadDisplay>
int run_field_path(const Options& o, Renderer& renderer, const Scene& scene, const lod::ProgressiveSequence& seq,
                   const FieldSettings& settings, int w, int h, Headless& gl, ReadDisplay read_display) {
    const int ss = settings.supersample;
    const FieldSettings full = full_resolution(settings);
    std::vector<std::unique_ptr<GpuMesh>> instances, reference_instances;
    std::vector<double> frame_ms, per_pixel, differing, popping, morphing;
    std::vector<unsigned char> frame;
    size_t triangles = 0;
    for (int k = 0; k < o.path; ++k) {
        Camera camera = field_path_camera(settings, k, o.path);
        FieldSettings at = settings;
        at.camera = &camera;
        at.frame = uint64_t(k) + 1;
        at.time = double(k) / 60.0;
        // popping: what the level changes alone change in this frame. The camera held, the
        // instances drawn as the frame before left them; the camera's own motion cancels
        // exactly, where comparing with the full-resolution frames' change would leave the
        // facets' shimmer under motion in it
        std::vector<unsigned char> held;
        if (o.reference && k > 0) {
            FieldSettings hold = at;
            hold.hold_levels = true;
            hold.count_pixels = false;
            run_field_frames(renderer, scene, seq, instances, hold, w * ss, h * ss, 1);
            held = read_display();
        }
        FieldStats stats = run_field_frames(renderer, scene, seq, instances, at, w * ss, h * ss, 1);
        frame = read_display();
        frame_ms.push_back(stats.frame_ms[0]);
        triangles = stats.triangles;
        per_pixel.push_back(stats.covered_pixels ? double(stats.triangles) / double(stats.covered_pixels) : 0.0);
        morphing.push_back(double(stats.morphing));
        if (o.reference) {
            FieldSettings f = full;
            f.camera = &camera;
            run_field_frames(renderer, scene, seq, reference_instances, f, w * ss, h * ss, 1);
            std::vector<unsigned char> reference = read_display();
            const unsigned char* bg = &reference[0];
            auto [covered, differ] = compare_frames(frame, reference, bg);
            differing.push_back(covered ? double(differ) / double(covered) : 0.0);
            if (k > 0)
                popping.push_back(covered ? double(compare_frames(held, frame, bg).second) / double(covered) : 0.0);
        }
    }
    if (!o.out.empty()) write_png(o.out, Image{w, h, frame});
    std::vector<double> sorted = frame_ms;
    std::sort(sorted.begin(), sorted.end());
    Json j;
    j.str("scene", "field")
        .str("mesh", o.mesh)
        .str("method", seq.method.name())
        .boolean("auto_lod", settings.auto_lod)
        .num("tau_pixels", settings.tau_pixels)
        .str("lod_error", lod::lod_error_name(settings.lod_error))
        .str("transition", transition_name(settings.transition))
        .num("transition_ms", settings.transition_seconds * 1000.0)
        .boolean("normal_map", settings.normal_map != nullptr && settings.style.normal_map)
        .integer("supersample", ss)
        .integer("instances", (long long)(settings.grid * settings.grid))
        .integer("path_frames", o.path)
        .num("frame_ms_median", sorted[sorted.size() / 2])
        .integer("triangles_drawn", (long long)triangles)
        .num("triangles_per_covered_pixel", mean_of(per_pixel))
        .num("triangles_per_covered_pixel_max", max_of(per_pixel))
        .num("differing_mean", o.reference ? mean_of(differing) : -1.0)
        .num("differing_max", o.reference ? max_of(differing) : -1.0)
        .num("popping_mean", o.reference ? mean_of(popping) : -1.0)
        .num("popping_max", o.reference ? max_of(popping) : -1.0)
        .num("morphing_instances_mean", mean_of(morphing))
        .value("differing", differing)
        .value("popping", popping)
        .value("morphing", morphing)
        .value("triangles_per_pixel", per_pixel)
        .value("frame_ms", frame_ms)
        .str("backend", gl.context->description());
    if (o.json)
        std::cout << j.dump() << "\n";
    else
        std::printf("field path of %d frames, transition %s: %.2f triangles per covered pixel, differing %.2f %% "
                    "(max %.2f %%), popping %.3f %% (max %.3f %%)\n",
                    o.path, transition_name(settings.transition), mean_of(per_pixel), 100 * mean_of(differing),
                    100 * max_of(differing), 100 * mean_of(popping), 100 * max_of(popping));
    return 0;
}

} // namespace

int run_field(const Options& o) {
    int w, h;
    if (!parse_size(o.size, &w, &h)) throw UsageError("--size must be WIDTHxHEIGHT (16..8192)");
    if (o.frames < 1 || o.frames > 100000) throw UsageError("--frames must be 1..100000");
    const lod::MethodDescriptor named = parse_method_or_blend(o.method, o.blend, o.ratios);
    lod::LodError lod_error;
    if (!lod::parse_lod_error(o.lod_error, &lod_error))
        throw UsageError("--lod-error must be measured, mean, estimate or appearance");
    Scene scene;
    scene.fold_budget_percent = fold_budget_percent(o);
    scene.measure = settings_need_measure(o, lod_error);
    scene.load(o.mesh);
    const lod::MethodDescriptor method = scene.shown_method(named, method_named(o));
    const lod::ProgressiveSequence& seq = scene.sequence_for(method);
    if (o.supersample < 1 || o.supersample > 4) throw UsageError("--supersample must be 1..4");
    const int ss = o.supersample;
    Headless gl(o.backend, w * ss, h * ss);
    Renderer& renderer = gl.renderer;
    OffscreenTarget& target = gl.target;
    target.bind();
    // ss x ss samples averaged into one display pixel (a box filter)
    auto read_display = [&]() {
        Image big;
        big.width = w * ss;
        big.height = h * ss;
        big.rgb = target.read_rgb();
        return box_filter(big, ss).rgb;
    };
    FieldSettings settings;
    settings.supersample = ss;
    settings.auto_lod = o.auto_lod == "on";
    settings.tau_pixels = o.tau;
    settings.grid = o.grid;
    settings.fixed_percent = o.percent; // auto LOD off, no bands: every instance at --percent
    settings.count_pixels = true;
    settings.cull = o.cull == "on";
    if (o.budget < 0) throw UsageError("--budget must be a number of triangles (0: off)");
    settings.budget = size_t(o.budget);
    settings.lod_error = lod_error;
    settings.style = draw_style(o);
    if (settings.style.normal_map) {
        std::vector<std::string> warnings;
        settings.normal_map = bake_normal_map_texture(scene.base, o.normal_map_size, &warnings);
        for (const std::string& line : warnings)
            std::fprintf(stderr, "%s: warning: %s\n", o.mesh.c_str(), line.c_str());
    }
    if (!o.bands.empty()) {
        std::stringstream bs(o.bands);
        std::string item;
        while (std::getline(bs, item, ','))
            settings.band_percent.push_back(std::atof(item.c_str()));
        if (settings.band_percent.size() != 3 || settings.auto_lod)
            throw UsageError("--bands takes three percentages (near, middle, far) and needs --auto-lod off");
    }
    if (!parse_transition(o.transition, &settings.transition))
        throw UsageError("--transition must be none, geomorph or crossfade");
    settings.transition_seconds = o.transition_ms / 1000.0;
    std::vector<std::unique_ptr<GpuMesh>> instances;
    if (o.path > 0) {
        if (!settings.auto_lod && settings.transition != Transition::None)
            throw UsageError("--transition needs --auto-lod on");
        return run_field_path(o, renderer, scene, seq, settings, w, h, gl, read_display);
    }
    FieldStats stats = run_field_frames(renderer, scene, seq, instances, settings, w * ss, h * ss, o.frames);
    std::vector<unsigned char> frame = read_display();
    if (!o.out.empty()) write_png(o.out, Image{w, h, frame});
    // --reference: the same camera with every instance at full resolution; the share
    // of the covered pixels (covered in either frame) that differ by more than 8/255 in a channel
    double differing = -1;
    if (o.reference) {
        const FieldSettings full = full_resolution(settings);
        std::vector<std::unique_ptr<GpuMesh>> reference_instances;
        run_field_frames(renderer, scene, seq, reference_instances, full, w * ss, h * ss, 1);
        std::vector<unsigned char> reference = read_display();
        const unsigned char* bg = &reference[0]; // the top-left pixel: background
        // and where they differ: the reference dimmed, the differing pixels red (F.diff.png)
        Image diff;
        diff.width = w;
        diff.height = h;
        diff.rgb.resize(reference.size());
        for (size_t i = 0; i + 2 < frame.size(); i += 3) {
            const bool differs = pixel_differs(frame, reference, i);
            for (int c = 0; c < 3; ++c)
                diff.rgb[i + c] = (unsigned char)(differs ? (c == 0 ? 255 : 0) : reference[i + c] / 3);
        }
        auto [covered, differ] = compare_frames(frame, reference, bg);
        differing = covered ? double(differ) / double(covered) : 0.0;
        if (!o.out.empty()) write_png(o.out.substr(0, o.out.size() - 4) + ".diff.png", diff);
    }
    std::vector<double> sorted = stats.frame_ms;
    std::sort(sorted.begin(), sorted.end());
    Json j;
    j.str("scene", "field")
        .str("mesh", o.mesh)
        .str("method", method.name())
        .boolean("auto_lod", settings.auto_lod)
        .str("bands", o.bands)
        .num("tau_pixels", settings.tau_pixels)
        .str("lod_error", lod::lod_error_name(settings.lod_error))
        .integer("supersample", ss)
        .boolean("normal_map", settings.normal_map != nullptr && settings.style.normal_map)
        .num("normal_map_overlap", settings.normal_map ? settings.normal_map->overlap() : 0.0)
        .boolean("measured", seq.measured())
        .integer("instances", (long long)stats.levels.size())
        .integer("frames", o.frames)
        .num("frame_ms_median", sorted[sorted.size() / 2])
        .integer("triangles_drawn", (long long)stats.triangles)
        .integer("covered_pixels", (long long)stats.covered_pixels)
        .integer("culled_instances", (long long)stats.culled)
        .integer("budget", (long long)settings.budget)
        .num("differing_pixels_fraction", differing)
        .num("tau_used", settings.budget > 0 ? stats.tau_used : settings.tau_pixels)
        .num("triangles_per_covered_pixel",
             stats.covered_pixels ? double(stats.triangles) / double(stats.covered_pixels) : 0.0)
        .integer("full_triangles", (long long)(stats.levels.size() * seq.triangle_count))
        .value("levels", stats.levels)
        .value("frame_ms", stats.frame_ms)
        .str("backend", gl.context->description());
    if (o.json)
        std::cout << j.dump() << "\n";
    else
        std::printf("field %dx%d, auto LOD %s: median frame %.2f ms, %zu triangles drawn (of %zu)\n", settings.grid,
                    settings.grid, settings.auto_lod ? "on" : "off", sorted[sorted.size() / 2], stats.triangles,
                    stats.levels.size() * size_t(seq.triangle_count));
    return 0;
}

} // namespace lodview
