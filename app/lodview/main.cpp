// lodview: the real-time level-of-detail viewer (docs/viewer.md). This file is the command line
// only: it parses the options and runs the window or a headless mode.
#include "cli_main.h"
#include "cli_support.h"
#include "lodlab/io.h"
#include "lodlab/measures.h"
#include "lodview/capture.h"
#include "lodview/field.h"
#include "lodview/options.h"
#include "lodview/window.h"

#include <CLI/CLI.hpp>

#include <cstdio>

#if defined(__SANITIZE_ADDRESS__)
// Sanitizer build (LODLAB_SANITIZE): Mesa's llvmpipe leaks a few small blocks per GL context
// from its JIT-compiled code, where LeakSanitizer can neither unwind nor suppress them by
// library name. Leak checking is therefore off for lodview only; every other AddressSanitizer
// check and UBSan stay on, and lodlab and the tests keep leak checking.
extern "C" const char* __asan_default_options() { return "detect_leaks=0"; }
#endif

namespace {

// The bundled cow, from the build tree or the installed prefix.
std::string default_mesh() {
    std::string path = lodapp::find_data_file("assets/cow.off");
    if (path.empty())
        throw lodapp::UsageError(
            "no mesh given, and the bundled cow is not beside this lodview (share/lodlab/assets/cow.off)");
    return path;
}

} // namespace

int main(int argc, char** argv) {
    using namespace lodview;
    CLI::App app{"lodview: real-time level-of-detail viewer (window, or headless capture with --headless)"};
    lodapp::add_version_flag(app, "lodview");
    Options o;
    app.add_option("file", o.mesh, "Mesh (" + lod::mesh_extension_list(", ") + ") or .lodseq; default the bundled cow");
    app.add_flag("--headless", o.headless, "Render offscreen (EGL surfaceless, OSMesa fallback); no window");
    app.add_option("--mesh", o.mesh, "Mesh or .lodseq (same as the positional argument)");
    app.add_option("--method", o.method,
                   lod::measure_names() +
                       " fastest (default: qem for a mesh with normals, texture coordinates or colours, " +
                       lod::measure_info(lod::kDefaultMeasure).name + " for bare geometry)");
    app.add_option("--blend", o.blend, "Blend, e.g. pvlod=95,vollod=60,tclod=20,dclod=45");
    app.add_option("--ratios", o.ratios, "paper or auto")->check(CLI::IsMember({"paper", "auto"}));
    app.add_option("--percent", o.percent, "Percentage of vertices removed")->check(CLI::Range(0.0, 100.0));
    app.add_option("--faces", o.faces, "Coarsest level with at most this many triangles");
    app.add_option("--view", o.view, "angled-right, right, left, angled-left, +x, -x, +y, -y, +z or -z");
    app.add_option("--views", o.views,
                   "With --compare (default all: the paper's four) or --reference-mesh (default axes: +x, -x, +y, "
                   "-y, +z, -z): all, axes or a comma list of views");
    app.add_option("--reference-mesh", o.reference_mesh,
                   "Headless: draw this mesh (the original) and the mesh (as it is, or at --percent or --faces) with "
                   "one camera in the original's frame from each view, and report the RMSE of their pixels (0..1) "
                   "over the pixels either covers (the appearance error; --out writes the grid)")
        ->check(CLI::ExistingFile);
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
                   "default), mean (its mean distance), estimate (the engine's accumulated estimate) or appearance "
                   "(the measured distance, texture deviation and normal deviation as a shading difference)")
        ->check(CLI::IsMember({"measured", "mean", "estimate", "appearance"}));
    app.add_option("--supersample", o.supersample,
                   "Field scene and --reference-mesh: render at N x N samples a pixel and average them (1..4; levels "
                   "are still chosen for the display's pixels), so that comparisons see filtered frames, not aliasing")
        ->check(CLI::Range(1, 4));
    app.add_option("--transition", o.transition,
                   "Field, automatic LOD: what a level change does: none (at once, the default), geomorph (each "
                   "vertex slides to the new level over --transition-ms; Hoppe 1996) or crossfade (both levels "
                   "drawn, dithered)")
        ->check(CLI::IsMember({"none", "geomorph", "crossfade"}));
    app.add_option("--transition-ms", o.transition_ms, "How long a level transition takes (default 250)")
        ->check(CLI::Range(0.0, 10000.0));
    app.add_option("--path", o.path,
                   "Field scene, headless: fly forward through the field over N frames at 60 frames a second; with "
                   "--reference, per frame the pixels that differ from full resolution and the popping (pixels that "
                   "change from the frame before beyond what full resolution changes)")
        ->check(CLI::Range(0, 100000));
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
    app.add_option("--shading", o.shading,
                   "The surface: appearance (the file's textures, colours and normals; the default), plain (one "
                   "colour), normals (the file's, as colours) or uv (a checker over the texture coordinates)")
        ->check(CLI::IsMember({"appearance", "plain", "normals", "uv"}));
    app.add_option("--fold-budget", o.fold_budget,
                   "Sequences built here keep the folded share of the surface under this many percent (default 1; "
                   "off: the paper's plain reading)");
    app.add_option("--normals", o.normals,
                   "Smooth shading's vertex normals: level (recomputed from each level's faces, the default) or "
                   "base (the full-resolution mesh's, kept at every level)")
        ->check(CLI::IsMember({"level", "base"}));
    app.add_flag("--normal-map", o.normal_map,
                 "Shade the appearance with the full-resolution surface's normals, baked into an object-space "
                 "map over the texture coordinates (one map serves every level)");
    app.add_option("--normal-map-size", o.normal_map_size, "The baked normal map's texels a side (default 1024)")
        ->check(CLI::Range(16, 4096));
    app.add_flag("--wireframe", o.wireframe, "Wireframe overlay");
    app.add_flag("--classes", o.classes, "Colour vertex classes, draw boundary edges");
    app.add_flag("--json", o.json, "Print one JSON object");
    app.add_option("--animation", o.animation,
                   "glTF animation: auto (the window plays the first clip; a capture is at rest), none, rest "
                   "(the file's pose, skinned), or a clip's name or number");
    app.add_option("--time", o.time, "Seconds into the --animation clip (the window starts there)")
        ->check(CLI::Range(-1e6, 1e6));
    int exit_code = 0;
    if (!lodapp::parse_command_line(app, argc, argv, &exit_code)) return exit_code;
    return lodapp::run_reporting_errors("lodview", [&] {
        if (o.mesh.empty()) o.mesh = default_mesh();
        if (!o.headless) return run_window(o);
        if (!o.reference_mesh.empty()) return run_appearance(o);
        if (!o.compare.empty()) return run_compare(o);
        if (o.scene == "field") return run_field(o);
        if (o.out.empty()) throw UsageError("--headless needs --out FILE.png (or --scene field)");
        return run_capture(o);
    });
}
