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
        size_t triangles = 0, culled = 0;
        for (int i = 0; i < n * n; ++i) {
            glm::vec3 offset = offsets[size_t(i)];
            GpuMesh& m = *instances[size_t(i)];
            size_t level = 0;
            if (settings.auto_lod && settings.budget > 0) {
                level = budget_levels[size_t(i)];
            } else if (settings.auto_lod) {
                level = lod::select_level(seq, pixels[size_t(i)], settings.tau_pixels, m.level(), settings.lod_error);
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
            if (level != m.level()) m.set_level(level);
            renderer.draw(m, camera, float(width) / float(height), settings.style, offset);
            triangles += m.triangle_count();
        }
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

namespace {

// Measuring costs about as much as building again; only automatic LOD needs it.
bool settings_need_measure(const Options& o, lod::LodError source) {
    return o.auto_lod == "on" && source != lod::LodError::Estimate;
}

} // namespace

int run_field(const Options& o) {
    int w, h;
    if (!parse_size(o.size, &w, &h)) throw UsageError("--size must be WIDTHxHEIGHT (16..8192)");
    if (o.frames < 1 || o.frames > 100000) throw UsageError("--frames must be 1..100000");
    const lod::MethodDescriptor named = parse_method_or_blend(o.method, o.blend, o.ratios);
    lod::LodError lod_error;
    if (!lod::parse_lod_error(o.lod_error, &lod_error))
        throw UsageError("--lod-error must be measured, mean or estimate");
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
    if (!o.bands.empty()) {
        std::stringstream bs(o.bands);
        std::string item;
        while (std::getline(bs, item, ','))
            settings.band_percent.push_back(std::atof(item.c_str()));
        if (settings.band_percent.size() != 3 || settings.auto_lod)
            throw UsageError("--bands takes three percentages (near, middle, far) and needs --auto-lod off");
    }
    std::vector<std::unique_ptr<GpuMesh>> instances;
    FieldStats stats = run_field_frames(renderer, scene, seq, instances, settings, w * ss, h * ss, o.frames);
    std::vector<unsigned char> frame = read_display();
    if (!o.out.empty()) {
        Image img;
        img.width = w;
        img.height = h;
        img.rgb = frame;
        write_png(o.out, img);
    }
    // --reference: the same camera with every instance at full resolution; the share
    // of the covered pixels (covered in either frame) that differ by more than 8/255 in a channel
    double differing = -1;
    if (o.reference) {
        FieldSettings full = settings;
        full.auto_lod = false;
        full.band_percent.clear();
        full.fixed_percent = 0;
        std::vector<std::unique_ptr<GpuMesh>> reference_instances;
        run_field_frames(renderer, scene, seq, reference_instances, full, w * ss, h * ss, 1);
        std::vector<unsigned char> reference = read_display();
        const unsigned char* bg = &reference[0]; // the top-left pixel: background
        // and where they differ: the reference dimmed, the differing pixels red (F.diff.png)
        Image diff;
        diff.width = w;
        diff.height = h;
        diff.rgb.resize(reference.size());
        size_t covered = 0, differ = 0;
        for (size_t i = 0; i + 2 < frame.size(); i += 3) {
            auto is_bg = [&](const std::vector<unsigned char>& f) {
                return std::abs(f[i] - bg[0]) + std::abs(f[i + 1] - bg[1]) + std::abs(f[i + 2] - bg[2]) == 0;
            };
            bool differs = false;
            for (int c = 0; c < 3; ++c)
                differs |= std::abs(int(frame[i + c]) - int(reference[i + c])) > 8;
            covered += !(is_bg(frame) && is_bg(reference));
            differ += differs;
            for (int c = 0; c < 3; ++c)
                diff.rgb[i + c] = (unsigned char)(differs ? (c == 0 ? 255 : 0) : reference[i + c] / 3);
        }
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
