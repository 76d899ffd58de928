// lodview's headless captures.
#include "lodview/capture.h"

#include "cli_support.h"
#include "lodlab/io.h"
#include "lodview/scene.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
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
    lod::MethodDescriptor method = parse_method_or_blend(o.method, o.blend, o.ratios);
    Scene scene;
    scene.fold_budget_percent = fold_budget_percent(o);
    scene.load(o.mesh);
    print_warnings(o.mesh, scene.warnings);
    const lod::ProgressiveSequence& seq = scene.sequence_for(method);
    Headless gl(o.backend, w, h);
    Renderer& renderer = gl.renderer;
    OffscreenTarget& target = gl.target;
    GpuMesh mesh;
    mesh.create(scene.base, seq);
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
    lod::write_file_atomic(sidecar, j.dump() + "\n");
    if (o.json)
        std::cout << j.dump() << "\n";
    else
        std::printf("wrote %s and %s (%s, %u faces)\n", o.out.c_str(), sidecar.c_str(), method.name().c_str(),
                    mesh.triangle_count());
    return 0;
}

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
    scene.fold_budget_percent = fold_budget_percent(o);
    scene.load(o.mesh);
    print_warnings(o.mesh, scene.warnings);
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
    lodapp::JsonValue rows_json = lodapp::JsonValue::array();
    for (size_t r = 0; r < rows; ++r) {
        const lod::ProgressiveSequence& seq = scene.sequence_for(r == 0 ? methods[0] : methods[r - 1]);
        GpuMesh mesh;
        mesh.create(scene.base, seq);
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
