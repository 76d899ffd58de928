// lodview: the real-time viewer (docs/viewer.md). This file holds the scene set-up shared by the
// window and headless modes, and the headless modes: a single capture (PNG + JSON sidecar),
// the Fig. 14 comparison grid, and the "field" scene for automatic LOD by distance.
#include "headless.h"
#include "lodlab/io.h"
#include "lodlab/lod_select.h"
#include "renderer.h"
#include "viewer_app.h"

#include "cli_main.h"
#include "cli_support.h"
#include "lodlab/mesh.h"
#include "lodlab/parallel.h"
#include "lodlab/lodseq.h"
#include "lodlab/sequence.h"

#include <CLI/CLI.hpp>
#include <glm/gtc/matrix_access.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <stb_easy_font.h>
#include <stb_image_write.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>

using lodapp::Json;

namespace lodview {

// ===========================================================================================
// Scene: a base mesh and the sequences of the methods asked for
// ===========================================================================================

lod::MethodDescriptor parse_method_or_blend(const std::string& method, const std::string& blend,
                                            const std::string& ratios) {
    // lodview's --method has a default (pvlod), so a --blend simply takes its place
    lod::MethodDescriptor d;
    std::string error;
    if (!lod::parse_method(blend.empty() ? method : "", blend, ratios, &d, &error)) throw UsageError(error);
    return d;
}

void Scene::load(const std::string& path) {
    source = path;
    sequences.clear();
    if (lod::is_lodseq_file(path)) {
        lod::LodFile file = lod::read_lodseq(path);
        lod::derive_level_errors(&file); // automatic LOD reads the measured error per level
        base = std::move(file.base);
        for (auto& s : file.sequences)
            sequences.push_back(std::make_unique<lod::ProgressiveSequence>(std::move(s)));
    } else {
        base = lod::read_mesh(path);
    }
    classes = lod::classify_vertices(base);
}

const lod::ProgressiveSequence& Scene::sequence_for(const lod::MethodDescriptor& method,
                                                    const std::function<bool(double)>& progress) {
    if (const lod::ProgressiveSequence* have = find(method)) return *have;
    lod::SimplifyOptions o;
    o.method = method;
    o.progress = progress;
    sequences.push_back(std::make_unique<lod::ProgressiveSequence>(lod::build_sequence(base, o)));
    if (measure) lod::measure_levels(lod::LevelErrorMeter(base), base, sequences.back().get());
    return *sequences.back();
}

const lod::ProgressiveSequence* Scene::find(const lod::MethodDescriptor& method) const {
    for (auto& s : sequences)
        if (s->method.name() == method.name()) return s.get();
    return nullptr;
}

void Scene::prebuild(const std::vector<lod::MethodDescriptor>& methods, unsigned threads) {
    std::vector<lod::MethodDescriptor> missing;
    for (const lod::MethodDescriptor& m : methods) {
        bool queued = false;
        for (auto& q : missing)
            queued |= q.name() == m.name();
        if (!queued && !find(m)) missing.push_back(m);
    }
    std::vector<std::unique_ptr<lod::ProgressiveSequence>> built(missing.size());
    std::unique_ptr<lod::LevelErrorMeter> meter;
    if (measure && !missing.empty()) meter = std::make_unique<lod::LevelErrorMeter>(base);
    lod::parallel_for(missing.size(), threads, [&](size_t i) {
        lod::SimplifyOptions o;
        o.method = missing[i];
        built[i] = std::make_unique<lod::ProgressiveSequence>(lod::build_sequence(base, o));
        if (meter) lod::measure_levels(*meter, base, built[i].get());
    });
    for (auto& b : built)
        sequences.push_back(std::move(b));
}

// ===========================================================================================
// Images
// ===========================================================================================

void Image::fill_rect(int x0, int y0, int x1, int y1, unsigned char r, unsigned char g, unsigned char b) {
    for (int y = std::max(0, y0); y < std::min(height, y1); ++y)
        for (int x = std::max(0, x0); x < std::min(width, x1); ++x) {
            unsigned char* p = &rgb[(size_t(y) * width + x) * 3];
            p[0] = r;
            p[1] = g;
            p[2] = b;
        }
}

void Image::text(int x, int y, const std::string& s, int scale) {
    // stb_easy_font emits axis-aligned quads; rasterise them (with a dark shadow).
    static char buffer[60000];
    std::vector<char> copy(s.begin(), s.end());
    copy.push_back(0);
    int quads = stb_easy_font_print(0, 0, copy.data(), nullptr, buffer, sizeof buffer);
    struct V {
        float x, y, z;
        unsigned char c[4];
    };
    const V* v = reinterpret_cast<const V*>(buffer);
    for (int pass = 0; pass < 2; ++pass)
        for (int q = 0; q < quads; ++q) {
            const float fs = float(scale);
            int ax = x + int(v[4 * q].x * fs) + (pass == 0 ? 1 : 0), ay = y + int(v[4 * q].y * fs) + (pass == 0 ? 1 : 0);
            int bx = x + int(v[4 * q + 2].x * fs) + (pass == 0 ? 1 : 0),
                by = y + int(v[4 * q + 2].y * fs) + (pass == 0 ? 1 : 0);
            if (pass == 0)
                fill_rect(ax, ay, bx, by, 0, 0, 0);
            else
                fill_rect(ax, ay, bx, by, 255, 255, 255);
        }
}

void Image::blit(const Image& tile, int at_x, int at_y) {
    for (int y = 0; y < tile.height && at_y + y < height; ++y)
        std::copy(&tile.rgb[size_t(y) * tile.width * 3], &tile.rgb[size_t(y) * tile.width * 3] + tile.width * 3,
                  &rgb[(size_t(at_y + y) * width + at_x) * 3]);
}

void write_png(const std::string& path, const Image& image) {
    std::string bytes;
    stbi_write_png_to_func(
        [](void* context, void* data, int size) {
            static_cast<std::string*>(context)->append(static_cast<const char*>(data), size_t(size));
        },
        &bytes, image.width, image.height, 3, image.rgb.data(), image.width * 3);
    if (bytes.empty()) throw lod::InputError(path, "PNG encoding failed");
    lod::write_file_atomic(path, bytes);
}

Image render_tile(Renderer& renderer, OffscreenTarget& target, const GpuMesh& mesh, const Camera& camera,
                  const DrawStyle& style) {
    target.bind();
    renderer.begin_frame(0, 0, target.width(), target.height());
    renderer.draw(mesh, camera, float(target.width()) / float(target.height()), style);
    glFinish();
    check_gl("frame");
    Image img;
    img.width = target.width();
    img.height = target.height();
    img.rgb = target.read_rgb();
    return img;
}

namespace {

// ===========================================================================================
// Headless modes
// ===========================================================================================

// The GL context, shader and offscreen target every headless mode needs; the context is
// declared first so that it is destroyed last.
struct Headless {
    std::unique_ptr<HeadlessContext> context;
    Renderer renderer;
    OffscreenTarget target;
    Headless(const std::string& backend, int width, int height) : context(HeadlessContext::create(backend)) {
        renderer.create();
        target.create(width, height);
    }
};

bool parse_size(const std::string& s, int* w, int* h) {
    return std::sscanf(s.c_str(), "%dx%d", w, h) == 2 && *w >= 16 && *h >= 16 && *w <= 8192 && *h <= 8192;
}

std::vector<View> parse_views(const std::string& list) {
    std::vector<View> views;
    if (list == "all") return {View::AngledRight, View::Right, View::Left, View::AngledLeft};
    std::stringstream ss(list);
    std::string item;
    while (std::getline(ss, item, ',')) {
        View v;
        if (!parse_view(item, &v))
            throw UsageError("unknown view '" + item + "' (angled-right, right, left, angled-left, all)");
        views.push_back(v);
    }
    if (views.empty()) throw UsageError("no view given");
    return views;
}

std::string weights_json(const lod::MethodDescriptor& d) {
    auto p = d.normalized_weights();
    Json j;
    for (int m = 0; m < lod::kMeasureCount; ++m)
        if (p[m] > 0) j.num(lod::measure_info(lod::Measure(m)).name, p[m]);
    return j.dump();
}

std::string camera_json(const Camera& c) {
    Json j;
    j.num("yaw", c.yaw).num("pitch", c.pitch).num("distance", c.distance).num("fov_y", c.fov_y);
    return j.dump();
}

} // namespace

int run_capture(const Options& o) {
    int w, h;
    if (!parse_size(o.size, &w, &h)) throw UsageError("--size must be WIDTHxHEIGHT (16..8192)");
    if (lod::file_extension(o.out) != "png") throw UsageError("--out must end in .png");
    View view;
    if (!parse_view(o.view, &view)) throw UsageError("unknown view '" + o.view + "'");
    lod::MethodDescriptor method = parse_method_or_blend(o.method, o.blend, o.ratios);
    Scene scene;
    scene.load(o.mesh);
    const lod::ProgressiveSequence& seq = scene.sequence_for(method);
    Headless gl(o.backend, w, h);
    Renderer& renderer = gl.renderer;
    OffscreenTarget& target = gl.target;
    GpuMesh mesh;
    mesh.create(scene.base, seq);
    size_t level = o.faces >= 0 ? seq.level_for_faces(size_t(o.faces)) : seq.level_for_percent(o.percent);
    mesh.set_level(level);
    mesh.set_smooth(o.smooth, o.normals == "base");
    DrawStyle style;
    style.smooth = o.smooth;
    style.base_normals = o.normals == "base";
    style.wireframe = o.wireframe;
    style.show_classes = o.classes;
    Camera camera = camera_for_view(view);
    camera.z_up = o.up == "z";
    Image img = render_tile(renderer, target, mesh, camera, style);
    write_png(o.out, img);
    std::string sidecar = o.out.substr(0, o.out.size() - 4) + ".json";
    Json j;
    j.str("mesh", o.mesh)
        .str("method", method.name())
        .raw("blend", weights_json(method))
        .str("ratio_mode", method.ratio_mode == lod::RatioMode::Paper ? "paper" : "auto")
        .num("percent", 100.0 * double(level) / double(seq.vertex_count))
        .integer("level", (long long)level)
        .integer("vertices", mesh.replayer().vertex_count())
        .integer("faces", mesh.triangle_count())
        .num("error", seq.level_error(level))
        .str("view", view_name(view))
        .raw("camera", camera_json(camera))
        .integer("width", w)
        .integer("height", h)
        .str("backend", gl.context->description());
    lod::write_file_atomic(sidecar, j.dump() + "\n");
    if (o.json)
        std::cout << j.dump() << "\n";
    else
        std::printf("wrote %s and %s (%s, %u faces)\n", o.out.c_str(), sidecar.c_str(), method.name().c_str(),
                    mesh.triangle_count());
    return 0;
}

namespace {

int run_compare(const Options& o) {
    int w, h;
    if (!parse_size(o.size, &w, &h)) throw UsageError("--size must be WIDTHxHEIGHT (16..8192)");
    if (lod::file_extension(o.out) != "png") throw UsageError("--out must end in .png");
    std::vector<View> views = parse_views(o.views);
    std::vector<lod::MethodDescriptor> methods;
    std::stringstream ss(o.compare);
    std::string item;
    while (std::getline(ss, item, ','))
        methods.push_back(parse_method_or_blend(item, "", o.ratios));
    if (methods.empty() || methods.size() > 16) throw UsageError("--compare takes 1 to 16 methods");
    Scene scene;
    scene.load(o.mesh);
    scene.prebuild(methods); // all rows' sequences at once, on the thread pool
    Headless gl(o.backend, w, h);
    Renderer& renderer = gl.renderer;
    OffscreenTarget& target = gl.target;
    // Rows: the original, then one per method (Fig. 14); columns: the views.
    size_t rows = methods.size() + 1;
    Image grid;
    grid.width = int(views.size()) * w;
    grid.height = int(rows) * h;
    grid.rgb.assign(size_t(grid.width) * grid.height * 3, 0);
    std::string rows_json = "[";
    for (size_t r = 0; r < rows; ++r) {
        const lod::ProgressiveSequence& seq = scene.sequence_for(r == 0 ? methods[0] : methods[r - 1]);
        GpuMesh mesh;
        mesh.create(scene.base, seq);
        size_t level =
            r == 0 ? 0 : (o.faces >= 0 ? seq.level_for_faces(size_t(o.faces)) : seq.level_for_percent(o.percent));
        mesh.set_level(level);
        mesh.set_smooth(o.smooth, o.normals == "base");
        DrawStyle style;
        style.smooth = o.smooth;
        style.base_normals = o.normals == "base";
        style.wireframe = o.wireframe;
        std::string label =
            r == 0
                ? std::string("original")
                : (methods[r - 1].is_single() || methods[r - 1].fastest ? std::string(methods[r - 1].name()) : "blend");
        char counts[96];
        std::snprintf(counts, sizeof counts, "Vn %u  Tn %u", mesh.replayer().vertex_count(), mesh.triangle_count());
        for (size_t c = 0; c < views.size(); ++c) {
            Camera camera = camera_for_view(views[c]);
            camera.z_up = o.up == "z";
            Image tile = render_tile(renderer, target, mesh, camera, style);
            tile.text(6, 6, label, 2);
            tile.text(6, h - 22, counts, 2);
            if (r == 0) tile.text(6, 26, view_name(views[c]), 1);
            grid.blit(tile, int(c) * w, int(r) * h);
        }
        Json j;
        j.str("method", r == 0 ? "original" : seq.method.name())
            .integer("vertices", mesh.replayer().vertex_count())
            .integer("faces", mesh.triangle_count())
            .num("error", seq.level_error(level));
        rows_json += (r ? ", " : "") + j.dump();
    }
    rows_json += "]";
    write_png(o.out, grid);
    std::string views_json = "[";
    for (size_t c = 0; c < views.size(); ++c)
        views_json += std::string(c ? ", " : "") + "\"" + view_name(views[c]) + "\"";
    views_json += "]";
    Json j;
    j.str("mesh", o.mesh)
        .num("percent", o.percent)
        .raw("rows", rows_json)
        .raw("views", views_json)
        .integer("tile_width", w)
        .integer("tile_height", h)
        .integer("width", grid.width)
        .integer("height", grid.height)
        .str("backend", gl.context->description());
    lod::write_file_atomic(o.out.substr(0, o.out.size() - 4) + ".json", j.dump() + "\n");
    if (o.json)
        std::cout << j.dump() << "\n";
    else
        std::printf("wrote %s (%zu rows x %zu views)\n", o.out.c_str(), rows, views.size());
    return 0;
}

} // namespace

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
            // covered pixels: depth written, from the frame just drawn
            std::vector<float> depth(size_t(width) * height);
            glPixelStorei(GL_PACK_ALIGNMENT, 4);
            glReadPixels(0, 0, width, height, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
            // a display pixel is covered when any of its ss x ss samples is
            size_t covered = 0;
            for (int y = 0; y + ss <= height; y += ss)
                for (int x = 0; x + ss <= width; x += ss) {
                    bool any = false;
                    for (int dy = 0; dy < ss && !any; ++dy)
                        for (int dx = 0; dx < ss && !any; ++dx)
                            any = depth[size_t(y + dy) * size_t(width) + size_t(x + dx)] < 1.0f;
                    covered += any;
                }
            stats.covered_pixels = covered;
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

int run_field(const Options& o) {
    int w, h;
    if (!parse_size(o.size, &w, &h)) throw UsageError("--size must be WIDTHxHEIGHT (16..8192)");
    if (o.frames < 1 || o.frames > 100000) throw UsageError("--frames must be 1..100000");
    lod::MethodDescriptor method = parse_method_or_blend(o.method, o.blend, o.ratios);
    lod::LodError lod_error;
    if (!lod::parse_lod_error(o.lod_error, &lod_error))
        throw UsageError("--lod-error must be measured, mean or estimate");
    Scene scene;
    scene.measure = settings_need_measure(o, lod_error);
    scene.load(o.mesh);
    const lod::ProgressiveSequence& seq = scene.sequence_for(method);
    if (o.supersample < 1 || o.supersample > 4) throw UsageError("--supersample must be 1..4");
    const int ss = o.supersample;
    Headless gl(o.backend, w * ss, h * ss);
    Renderer& renderer = gl.renderer;
    OffscreenTarget& target = gl.target;
    target.bind();
    // ss x ss samples averaged into one display pixel (a box filter)
    auto read_display = [&]() {
        std::vector<unsigned char> big = target.read_rgb();
        if (ss == 1) return big;
        std::vector<unsigned char> out(size_t(w) * size_t(h) * 3);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int c = 0; c < 3; ++c) {
                    int sum = 0;
                    for (int dy = 0; dy < ss; ++dy)
                        for (int dx = 0; dx < ss; ++dx)
                            sum += big[(size_t(y * ss + dy) * size_t(w * ss) + size_t(x * ss + dx)) * 3 + size_t(c)];
                    out[(size_t(y) * size_t(w) + size_t(x)) * 3 + size_t(c)] =
                        (unsigned char)((sum + ss * ss / 2) / (ss * ss));
                }
        return out;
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
    settings.style.smooth = o.smooth;
    settings.style.base_normals = o.normals == "base";
    settings.style.wireframe = o.wireframe;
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
                diff.rgb[i + c] = differs ? (c == 0 ? 255 : 0) : (unsigned char)(reference[i + c] / 3);
        }
        differing = covered ? double(differ) / double(covered) : 0.0;
        if (!o.out.empty()) write_png(o.out.substr(0, o.out.size() - 4) + ".diff.png", diff);
    }
    std::vector<double> sorted = stats.frame_ms;
    std::sort(sorted.begin(), sorted.end());
    std::string levels = "[";
    for (size_t i = 0; i < stats.levels.size(); ++i)
        levels += (i ? ", " : "") + std::to_string(stats.levels[i]);
    levels += "]";
    std::string frames = "[";
    for (size_t i = 0; i < stats.frame_ms.size(); ++i) {
        char b[32];
        std::snprintf(b, sizeof b, "%s%.3f", i ? ", " : "", stats.frame_ms[i]);
        frames += b;
    }
    frames += "]";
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
        .raw("levels", levels)
        .raw("frame_ms", frames)
        .str("backend", gl.context->description());
    if (o.json)
        std::cout << j.dump() << "\n";
    else
        std::printf("field %dx%d, auto LOD %s: median frame %.2f ms, %zu triangles drawn (of %zu)\n", settings.grid,
                    settings.grid, settings.auto_lod ? "on" : "off", sorted[sorted.size() / 2], stats.triangles,
                    stats.levels.size() * size_t(seq.triangle_count));
    return 0;
}

} // namespace

} // namespace lodview

#if defined(__SANITIZE_ADDRESS__)
// Sanitizer build (LODLAB_SANITIZE): Mesa's llvmpipe leaks a few small blocks per GL context
// from its JIT-compiled code, where LeakSanitizer can neither unwind nor suppress them by
// library name. Leak checking is therefore off for lodview only; every other AddressSanitizer
// check and UBSan stay on, and lodlab and the tests keep leak checking.
extern "C" const char* __asan_default_options() { return "detect_leaks=0"; }
#endif

// The bundled cow, from the build tree or the installed prefix.
std::string default_mesh() {
    std::string path = lodapp::find_data_file("assets/cow.off");
    if (path.empty())
        throw lodapp::UsageError("no mesh given, and the bundled cow is not beside this lodview (share/lodlab/assets/cow.off)");
    return path;
}

int main(int argc, char** argv) {
    using namespace lodview;
    CLI::App app{"lodview: real-time level-of-detail viewer (window, or headless capture with --headless)"};
    lodapp::add_version_flag(app, "lodview");
    Options o;
    app.add_option("file", o.mesh, "Mesh (" + lod::mesh_extension_list(", ") + ") or .lodseq; default the bundled cow");
    app.add_flag("--headless", o.headless, "Render offscreen (EGL surfaceless, OSMesa fallback); no window");
    app.add_option("--mesh", o.mesh, "Mesh or .lodseq (same as the positional argument)");
    app.add_option("--method", o.method, lod::measure_names() + " fastest");
    app.add_option("--blend", o.blend, "Blend, e.g. pvlod=95,vollod=60,tclod=20,dclod=45");
    app.add_option("--ratios", o.ratios, "paper or auto")->check(CLI::IsMember({"paper", "auto"}));
    app.add_option("--percent", o.percent, "Percentage of vertices removed")->check(CLI::Range(0.0, 100.0));
    app.add_option("--faces", o.faces, "Coarsest level with at most this many triangles");
    app.add_option("--view", o.view, "angled-right, right, left, angled-left");
    app.add_option("--views", o.views, "With --compare: all or a comma list of views");
    app.add_option("--size", o.size, "WIDTHxHEIGHT of the picture (of each tile with --compare)");
    app.add_option("--out", o.out, "Output PNG (a JSON sidecar is written beside it)");
    app.add_option("--compare", o.compare,
                   "Comma list of methods: headless, writes the Fig. 14 grid; window: one viewport each");
    app.add_option("--scene", o.scene, "field: a grid of instances receding into the distance")
        ->check(CLI::IsMember({"single", "field"}));
    app.add_option("--auto-lod", o.auto_lod, "on or off (field scene)")->check(CLI::IsMember({"on", "off"}));
    app.add_flag("--reference", o.reference,
                 "Field scene: also render every instance at full resolution and report the share of covered "
                 "pixels that differ by more than 8/255 (differing_pixels_fraction)");
    app.add_option("--budget", o.budget,
                   "Field scene, automatic LOD: at most this many triangles a frame, the smallest tau that fits "
                   "(0, the default: tau decides)");
    app.add_option("--lod-error", o.lod_error,
                   "Automatic LOD's per-level error: measured (Metro's Hausdorff distance at a few levels, the "
                   "default), mean (its mean distance) or estimate (the engine's accumulated estimate)")
        ->check(CLI::IsMember({"measured", "mean", "estimate"}));
    app.add_option("--supersample", o.supersample,
                   "Field scene: render at N x N samples a pixel and average them (1..4; levels are still chosen "
                   "for the display's pixels), so that --reference compares filtered frames, not aliasing")
        ->check(CLI::Range(1, 4));
    app.add_option("--cull", o.cull, "Field scene: frustum culling on (default) or off")
        ->check(CLI::IsMember({"on", "off"}));
    app.add_option("--tau", o.tau, "Automatic LOD: largest projected error in pixels")->check(CLI::Range(0.01, 1000.0));
    app.add_option("--grid", o.grid, "Field scene: instances per side")->check(CLI::Range(1, 32));
    app.add_option("--frames", o.frames, "Field scene: frames to render");
    app.add_option("--screenshot-after", o.screenshot_after,
                   "Window: after this many frames write --out (PNG and JSON sidecar) and exit")
        ->check(CLI::Range(1, 100000));
    app.add_option("--events", o.events,
                   "Window: a scripted event file (FRAME key NAME press|release|tap, FRAME char C, FRAME button "
                   "left press, FRAME scroll DY), fed through the same input queue as GLFW's callbacks")
        ->check(CLI::ExistingFile);
    app.add_option("--up", o.up, "The model's up axis: y (default) or z (scans such as bunny_holes)")
        ->check(CLI::IsMember({"y", "z"}));
    app.add_option("--mode", o.mode, "Window: start in single, compare or field mode")
        ->check(CLI::IsMember({"single", "compare", "field"}));
    app.add_option("--bands", o.bands,
                   "Field scene, classic LOD: percentages for distance bands <4, <8, beyond (e.g. 0,60,90)");
    app.add_option("--backend", o.backend, "Headless backend: auto, egl, osmesa")
        ->check(CLI::IsMember({"auto", "egl", "osmesa"}));
    app.add_flag("--smooth", o.smooth, "Smooth shading (default flat)");
    app.add_option("--normals", o.normals,
                   "Smooth shading's vertex normals: level (recomputed from each level's faces, the default) or "
                   "base (the full-resolution mesh's, kept at every level)")
        ->check(CLI::IsMember({"level", "base"}));
    app.add_flag("--wireframe", o.wireframe, "Wireframe overlay");
    app.add_flag("--classes", o.classes, "Colour vertex classes, draw boundary edges");
    app.add_flag("--json", o.json, "Print one JSON object");
    int exit_code = 0;
    if (!lodapp::parse_command_line(app, argc, argv, &exit_code)) return exit_code;
    return lodapp::run_reporting_errors("lodview", [&] {
        if (o.mesh.empty()) o.mesh = default_mesh();
        if (!o.headless) return run_window(o);
        if (!o.compare.empty()) return run_compare(o);
        if (o.scene == "field") return run_field(o);
        if (o.out.empty()) throw UsageError("--headless needs --out FILE.png (or --scene field)");
        return run_capture(o);
    });
}
