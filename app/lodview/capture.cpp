// lodview's headless captures.
#include "lodview/capture.h"

#include "cli_support.h"
#include "lodlab/io.h"
#include "lodview/scene.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

using lodapp::Json;

namespace lodview {

namespace {

// The reader's warnings (a missing texture, a dropped skin), as lodlab prints them.
void print_warnings(const std::string& path, const std::vector<std::string>& warnings) {
    for (const std::string& w : warnings)
        std::fprintf(stderr, "%s: warning: %s\n", path.c_str(), w.c_str());
}

// --normal-map: the base's baked map (lod::bake_normal_map), baked once per cache, its warnings
// on stderr; given to `mesh`.
struct NormalMapCache {
    bool baked = false;
    std::shared_ptr<const NormalMapTexture> map;
};
void set_normal_map(const Options& o, const lod::Mesh& base, GpuMesh* mesh, NormalMapCache* cache = nullptr) {
    if (!o.normal_map) return;
    NormalMapCache local;
    NormalMapCache& c = cache ? *cache : local;
    if (!c.baked) {
        std::vector<std::string> warnings;
        c.map = bake_normal_map_texture(base, o.normal_map_size, &warnings);
        c.baked = true;
        print_warnings(o.mesh, warnings);
    }
    mesh->set_normal_map(c.map);
}

} // namespace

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

lodapp::JsonValue camera_json(const Camera& c) {
    Json j;
    j.num("yaw", c.yaw).num("pitch", c.pitch).num("distance", c.distance).num("fov_y", c.fov_y);
    j.boolean("orthographic", c.orthographic).boolean("trackball", c.trackball);
    // the view's axes in world space: a turntable's right axis is always level (y = 0)
    glm::mat4 inv = glm::inverse(c.view());
    glm::vec3 right(inv[0]), up(inv[1]), eye = c.eye();
    j.value("target", std::vector<double>{c.target.x, c.target.y, c.target.z})
        .value("eye", std::vector<double>{eye.x, eye.y, eye.z})
        .value("right", std::vector<double>{right.x, right.y, right.z})
        .value("up_on_screen", std::vector<double>{up.x, up.y, up.z});
    return j.json();
}

int run_capture(const Options& o) {
    int w, h;
    if (!parse_size(o.size, &w, &h)) throw UsageError("--size must be WIDTHxHEIGHT (16..8192)");
    if (lod::file_extension(o.out) != "png") throw UsageError("--out must end in .png");
    View view;
    if (!parse_view(o.view, &view)) throw UsageError("unknown view '" + o.view + "'");
    Scene scene;
    scene.fold_budget_percent = fold_budget_percent(o);
    scene.load(o.mesh);
    print_warnings(o.mesh, scene.warnings);
    lod::MethodDescriptor method =
        scene.shown_method(parse_method_or_blend(o.method, o.blend, o.ratios), method_named(o));
    const lod::ProgressiveSequence& seq = scene.sequence_for(method);
    Headless gl(o.backend, w, h);
    Renderer& renderer = gl.renderer;
    OffscreenTarget& target = gl.target;
    GpuMesh mesh;
    mesh.create(scene.base, seq, &scene.animation);
    set_normal_map(o, scene.base, &mesh);
    const size_t clip = animation_clip(o.animation, scene.animation, false);
    if (clip != SIZE_MAX) renderer.set_pose(scene.animation, clip, o.time);
    size_t level = lodapp::level_for(seq, o.percent, o.faces);
    mesh.set_level(level);
    DrawStyle style = draw_style(o);
    mesh.set_smooth(style.smooth, style.base_normals);
    Camera camera = camera_for_view(view);
    camera.z_up = o.up == "z";
    Image img = render_tile(renderer, target, mesh, camera, style);
    write_png(o.out, img);
    std::string sidecar = o.out.substr(0, o.out.size() - 4) + ".json";
    Json j;
    j.str("mesh", o.mesh)
        .str("method", method.name())
        .value("blend", lodapp::weights_json(method))
        .str("ratio_mode", method.ratio_mode == lod::RatioMode::Paper ? "paper" : "auto")
        .num("percent", 100.0 * double(level) / double(seq.vertex_count))
        .integer("level", (long long)level)
        .integer("vertices", mesh.replayer().vertex_count())
        .integer("faces", mesh.triangle_count())
        .num("error", seq.level_error(level))
        .str("view", view_name(view))
        .value("camera", camera_json(camera))
        .integer("width", w)
        .integer("height", h)
        .str("backend", gl.context->description());
    if (clip != SIZE_MAX)
        j.str("animation", clip < scene.animation.clip_count() ? scene.animation.clip_name(clip) : "rest")
            .num("time", o.time);
    lod::write_file_atomic(sidecar, j.dump() + "\n");
    if (o.json)
        std::cout << j.dump() << "\n";
    else
        std::printf("wrote %s and %s (%s, %u faces)\n", o.out.c_str(), sidecar.c_str(), method.name().c_str(),
                    mesh.triangle_count());
    return 0;
}

namespace {

// A frame at ss x ss samples a pixel, box-filtered, with its coverage: a pixel is covered when
// any of its samples is.
struct Frame {
    Image image;
    std::vector<unsigned char> covered;
};

Frame render_filtered(Renderer& renderer, OffscreenTarget& target, const GpuMesh& mesh, const Camera& camera,
                      const DrawStyle& style, int ss) {
    Image big = render_tile(renderer, target, mesh, camera, style);
    Frame f;
    f.image = box_filter(big, ss);
    f.covered = box_any(target.read_coverage(), big.width, big.height, ss);
    return f;
}

} // namespace

AppearanceDifference compare_frames(const Image& reference, const std::vector<unsigned char>& reference_covered,
                                    const Image& frame, const std::vector<unsigned char>& frame_covered) {
    AppearanceDifference d;
    const size_t n = reference_covered.size();
    if (frame_covered.size() != n || reference.rgb.size() != 3 * n || frame.rgb.size() != 3 * n)
        throw std::logic_error("compare_frames: frames of different sizes");
    for (size_t i = 0; i < n; ++i) {
        if (!reference_covered[i] && !frame_covered[i]) continue;
        ++d.covered;
        d.silhouette += reference_covered[i] != frame_covered[i];
        bool differs = false;
        for (int c = 0; c < 3; ++c) {
            double e = (double(frame.rgb[3 * i + c]) - double(reference.rgb[3 * i + c])) / 255.0;
            d.squared += e * e;
            differs |= std::abs(e) > 8.0 / 255.0;
        }
        d.differing += differs;
    }
    return d;
}

int run_appearance(const Options& o) {
    int w, h;
    if (!parse_size(o.size, &w, &h)) throw UsageError("--size must be WIDTHxHEIGHT (16..8192)");
    if (!o.out.empty() && lod::file_extension(o.out) != "png") throw UsageError("--out must end in .png");
    if (o.supersample < 1 || o.supersample > 4) throw UsageError("--supersample must be 1..4");
    const int ss = o.supersample;
    std::vector<View> views = parse_views(o.views.empty() ? "axes" : o.views);
    if (views.size() > 16) throw UsageError("--views takes at most 16 views");
    lod::FilterReport reference_report;
    lod::Mesh reference = lod::read_mesh(o.reference_mesh, &reference_report);
    print_warnings(o.reference_mesh, reference_report.warnings);
    // The level: the mesh as it is, or a level of its sequence when --percent or --faces asks
    // for one (the sequence built as lodlab builds it, without measuring).
    Scene scene;
    scene.fold_budget_percent = fold_budget_percent(o);
    scene.load(o.mesh);
    print_warnings(o.mesh, scene.warnings);
    const bool level_asked = o.percent > 0 || o.faces >= 0;
    lod::MethodDescriptor method =
        scene.shown_method(parse_method_or_blend(o.method, o.blend, o.ratios), method_named(o));
    lod::ProgressiveSequence plain;
    if (!level_asked) plain = unsimplified(scene.base);
    const lod::ProgressiveSequence& seq = level_asked ? scene.sequence_for(method) : plain;
    lod::ProgressiveSequence reference_seq = unsimplified(reference);
    Headless gl(o.backend, w * ss, h * ss);
    GpuMesh ref_mesh, mesh;
    ref_mesh.create(reference, reference_seq);
    mesh.create(scene.base, seq);
    set_normal_map(o, scene.base, &mesh);
    size_t level = level_asked ? lodapp::level_for(seq, o.percent, o.faces) : 0;
    mesh.set_level(level);
    mesh.use_frame_of(ref_mesh); // one frame for both: the reference's box
    DrawStyle style = draw_style(o);
    ref_mesh.set_smooth(style.smooth, style.base_normals);
    mesh.set_smooth(style.smooth, style.base_normals);
    for (const std::string& t : ref_mesh.texture_warnings())
        std::fprintf(stderr, "%s: warning: %s\n", o.reference_mesh.c_str(), t.c_str());
    for (const std::string& t : mesh.texture_warnings())
        std::fprintf(stderr, "%s: warning: %s\n", o.mesh.c_str(), t.c_str());
    // Rows: the reference, the mesh, where they differ; columns: the views.
    Image grid;
    grid.width = int(views.size()) * w;
    grid.height = 3 * h;
    grid.rgb.assign(size_t(grid.width) * size_t(grid.height) * 3, 0);
    AppearanceDifference total;
    lodapp::JsonValue views_json = lodapp::JsonValue::array();
    for (size_t c = 0; c < views.size(); ++c) {
        Camera camera = camera_for_view(views[c]);
        camera.z_up = o.up == "z";
        Frame a = render_filtered(gl.renderer, gl.target, ref_mesh, camera, style, ss);
        Frame b = render_filtered(gl.renderer, gl.target, mesh, camera, style, ss);
        AppearanceDifference d = compare_frames(a.image, a.covered, b.image, b.covered);
        total.covered += d.covered;
        total.differing += d.differing;
        total.silhouette += d.silhouette;
        total.squared += d.squared;
        Image diff = a.image;
        for (size_t i = 0; i < a.covered.size(); ++i) {
            int e = 0;
            for (int k = 0; k < 3; ++k)
                e = std::max(e, std::abs(int(a.image.rgb[3 * i + k]) - int(b.image.rgb[3 * i + k])));
            // the reference dimmed, the difference in red, full red at 64/255
            for (int k = 0; k < 3; ++k)
                diff.rgb[3 * i + k] = (unsigned char)(k == 0 ? std::min(255, a.image.rgb[3 * i] / 3 + 4 * e)
                                                             : a.image.rgb[3 * i + k] / 3);
        }
        a.image.text(6, 6, "reference", 2);
        a.image.text(6, 26, view_name(views[c]), 1);
        b.image.text(6, 6, "level", 2);
        grid.blit(a.image, int(c) * w, 0);
        grid.blit(b.image, int(c) * w, h);
        grid.blit(diff, int(c) * w, 2 * h);
        Json v;
        v.str("view", view_name(views[c]))
            .num("rmse", d.rmse())
            .integer("covered_pixels", (long long)d.covered)
            .num("differing_pixels_fraction", d.differing_fraction())
            .num("silhouette_fraction", d.silhouette_fraction());
        views_json.push_back(v.json());
    }
    Json j;
    j.str("mesh", o.mesh)
        .str("reference", o.reference_mesh)
        .str("method", level_asked ? method.name() : "as-is")
        .integer("level", (long long)level)
        .integer("faces", mesh.triangle_count())
        .integer("reference_faces", ref_mesh.triangle_count())
        .str("shading", shading_name(style.shading))
        .num("rmse", total.rmse())
        .integer("covered_pixels", (long long)total.covered)
        .num("differing_pixels_fraction", total.differing_fraction())
        .num("silhouette_fraction", total.silhouette_fraction())
        .value("views", views_json)
        .integer("width", w)
        .integer("height", h)
        .integer("supersample", ss)
        .str("backend", gl.context->description());
    if (!o.out.empty()) {
        write_png(o.out, grid);
        lod::write_file_atomic(o.out.substr(0, o.out.size() - 4) + ".json", j.dump() + "\n");
    }
    if (o.json)
        std::cout << j.dump() << "\n";
    else
        std::printf("appearance RMSE %.5f over %zu covered pixels in %zu views (%.2f %% differ, %.2f %% silhouette)\n",
                    total.rmse(), total.covered, views.size(), 100.0 * total.differing_fraction(),
                    100.0 * total.silhouette_fraction());
    return 0;
}

int run_compare(const Options& o) {
    int w, h;
    if (!parse_size(o.size, &w, &h)) throw UsageError("--size must be WIDTHxHEIGHT (16..8192)");
    if (lod::file_extension(o.out) != "png") throw UsageError("--out must end in .png");
    std::vector<View> views = parse_views(o.views.empty() ? "all" : o.views);
    std::vector<lod::MethodDescriptor> methods;
    std::stringstream ss(o.compare);
    std::string item;
    while (std::getline(ss, item, ','))
        methods.push_back(parse_method_or_blend(item, "", o.ratios));
    if (methods.empty() || methods.size() > 16) throw UsageError("--compare takes 1 to 16 methods");
    Scene scene;
    scene.fold_budget_percent = fold_budget_percent(o);
    scene.load(o.mesh);
    print_warnings(o.mesh, scene.warnings);
    scene.prebuild(methods); // all rows' sequences at once, on the thread pool
    Headless gl(o.backend, w, h);
    Renderer& renderer = gl.renderer;
    OffscreenTarget& target = gl.target;
    const size_t clip = animation_clip(o.animation, scene.animation, false);
    if (clip != SIZE_MAX) renderer.set_pose(scene.animation, clip, o.time);
    // Rows: the original, then one per method (Fig. 14); columns: the views.
    size_t rows = methods.size() + 1;
    Image grid;
    grid.width = int(views.size()) * w;
    grid.height = int(rows) * h;
    grid.rgb.assign(size_t(grid.width) * grid.height * 3, 0);
    lodapp::JsonValue rows_json = lodapp::JsonValue::array();
    NormalMapCache normal_map;
    for (size_t r = 0; r < rows; ++r) {
        const lod::ProgressiveSequence& seq = scene.sequence_for(r == 0 ? methods[0] : methods[r - 1]);
        GpuMesh mesh;
        mesh.create(scene.base, seq, &scene.animation);
        if (r > 0) set_normal_map(o, scene.base, &mesh, &normal_map);
        size_t level = r == 0 ? 0 : lodapp::level_for(seq, o.percent, o.faces);
        mesh.set_level(level);
        DrawStyle style = draw_style(o);
        mesh.set_smooth(style.smooth, style.base_normals);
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
        rows_json.push_back(j.json());
    }
    write_png(o.out, grid);
    lodapp::JsonValue views_json = lodapp::JsonValue::array();
    for (View view : views)
        views_json.push_back(view_name(view));
    Json j;
    j.str("mesh", o.mesh)
        .num("percent", o.percent)
        .value("rows", rows_json)
        .value("views", views_json)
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

} // namespace lodview
