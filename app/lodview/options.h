// lodview's command-line options, shared by the window and the headless modes, and the
// parsing of the values they take.
#pragma once

#include "cli_main.h"
#include "lodlab/animation.h"
#include "lodlab/measures.h"
#include "lodview/renderer.h"

#include <string>
#include <vector>

namespace lodview {

using lodapp::UsageError;

struct Options {
    std::string mesh, method, blend, ratios = "paper"; ///< method empty: lod::default_measure of the mesh
    double percent = 0;
    long long faces = -1;
    std::string view = "angled-right", views, size = "640x480", out, compare, scene = "single", auto_lod = "on";
    std::string backend = "auto";
    std::string cull = "on";            ///< field scene: frustum culling
    std::string lod_error = "measured"; ///< automatic LOD: measured, mean, estimate or appearance
    long long budget = 0;               ///< field scene: triangle budget per frame (0: off)
    bool reference = false;             ///< field scene: compare with a full-resolution frame
    /// Single capture: render this mesh (the original) beside --mesh with the same camera and
    /// frame, and report the appearance error between the two (docs/viewer.md).
    std::string reference_mesh;
    std::string mode = "single"; ///< window: start in single, compare or field mode
    std::string up = "y";        ///< the model's up axis: y, or z for scans such as bunny_holes
    std::string bands;           ///< field scene with --auto-lod off: "P0,P1,P2" percentages for 3 distance bands
    double tau = 1.0;
    int grid = 10;
    int frames = 60;
    int supersample = 1;                ///< field scene: samples per pixel along each axis (1..4)
    std::string transition = "none";    ///< automatic LOD's level changes: none or geomorph (field.h)
    double transition_ms = 250;         ///< how long a transition takes
    int path = 0;                       ///< field scene: frames of a fly-through (0: a still camera)
    std::string fold_budget = "1";      ///< sequences built here: off, or a percentage (lod::kDefaultFoldBudgetPercent)
    std::string normals = "level";      ///< smooth shading's normals: level (recomputed) or base (full resolution's)
    std::string shading = "appearance"; ///< the surface: appearance, plain, normals or uv (renderer.h, Shading)
    bool normal_map = false;            ///< shade the appearance with the baked normal map (lod::bake_normal_map)
    int normal_map_size = 1024;         ///< its texels a side
    bool headless = false, smooth = false, wireframe = false, classes = false, json = false;
    /// Window: write --out (PNG + JSON sidecar) after this many frames and exit 0 (0: never).
    int screenshot_after = 0;
    /// Window: scripted input (app/input_queue.h); its frames count once the builds are over.
    std::string events;
    /// A glTF's animation (docs/viewer.md, animation): auto (the window plays the first clip, a
    /// capture draws the mesh at rest), none, rest (the file's own pose, skinned), or a clip's
    /// name or number; drawn at --time seconds into it.
    std::string animation = "auto";
    double time = 0;
};

/// The clip --animation (`which`) names, in a window or a headless capture: lod::SceneAnimation::clip_count() for the
/// rest pose, SIZE_MAX for none (the mesh as simplified, unposed; in a window also for a file
/// without skins or animations). Throws UsageError for a clip the file does not have.
size_t animation_clip(const std::string& which, const lod::SceneAnimation& animation, bool window);

/// The shading the options ask for (--shading, --smooth, --normals, --wireframe, --classes).
DrawStyle draw_style(const Options& options);

/// --method (empty: lod::kDefaultMeasure), or --blend when given. Throws UsageError.
lod::MethodDescriptor parse_method_or_blend(const std::string& method, const std::string& blend,
                                            const std::string& ratios);
/// The user named a method or a blend (else a .lodseq opens on its first sequence).
inline bool method_named(const Options& o) { return !o.method.empty() || !o.blend.empty(); }
/// "WIDTHxHEIGHT", each 16..8192.
bool parse_size(const std::string& text, int* width, int* height);
/// --fold-budget as a percentage, 0 when off; throws a UsageError for a bad value.
double fold_budget_percent(const Options& o);
/// "all" (the paper's four views), "axes" (the six axis views) or a comma list of views. Throws
/// UsageError.
std::vector<View> parse_views(const std::string& list);

} // namespace lodview
