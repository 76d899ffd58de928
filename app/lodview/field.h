// lodview's field scene: a grid of instances receding into the distance, with automatic LOD
// by projected error (lodlab/lod_select.h), frustum culling and a triangle budget.
#pragma once

#include "lodlab/lod_select.h"
#include "lodview/options.h"
#include "lodview/renderer.h"
#include "lodview/scene.h"

#include <memory>
#include <vector>

namespace lodview {

/// What an instance does when automatic LOD changes its level (docs/viewer.md, transitions).
enum class Transition : uint8_t {
    None,      ///< the new level at once
    Geomorph,  ///< each vertex slides to where the new level has it (GpuMesh::begin_morph)
    Crossfade, ///< both levels drawn, each over its share of the pixels in a dither
};
const char* transition_name(Transition t);
bool parse_transition(const std::string& name, Transition* out);

/// The field scene: grid x grid instances receding into the distance.
struct FieldSettings {
    bool auto_lod = true;
    double tau_pixels = 1.0;
    int grid = 10;
    float spacing = 1.2f;
    std::vector<double> band_percent; ///< classic mode (auto_lod off): 3 bands
    float band_distance[2] = {4.0f, 8.0f};
    double fixed_percent = 0;       ///< auto_lod off, no bands: every instance at this percentage
    const Camera* camera = nullptr; ///< the field's own camera (null: field_camera())
    DrawStyle style;
    bool count_pixels = false; ///< FieldStats::covered_pixels from the last frame's depth buffer
    bool cull = true;          ///< skip instances outside the view frustum
    size_t budget = 0;         ///< auto LOD: at most this many triangles a frame (0: tau rules)
    lod::LodError lod_error = lod::LodError::Measured; ///< auto LOD: which per-level error
    /// Samples per pixel along each axis: the frame is width x height at supersample times the
    /// display's resolution, while levels are chosen and pixels counted at the display's.
    int supersample = 1;
    Transition transition = Transition::None;
    double transition_seconds = 0.25;
    /// The field's clock at the first frame of a call, in seconds, and its step from one frame
    /// of the call to the next; `frame` counts frames across calls (GpuMesh::drawn_frame), from 1.
    double time = 0;
    double frame_seconds = 1.0 / 60.0;
    uint64_t frame = 1;
    /// Draw every instance as the frame before left it (its level, its morph), choosing nothing:
    /// the frame the camera would see if no level changed (the popping metric's reference).
    bool hold_levels = false;
    /// The base's baked normal map, given to every instance (DrawStyle::normal_map draws it).
    std::shared_ptr<const NormalMapTexture> normal_map;
};
/// Where the field scene looks from unless told otherwise: low over the first row.
Camera field_camera();
struct FieldStats {
    std::vector<double> frame_ms;
    std::vector<size_t> levels; ///< per instance, the level chosen
    std::vector<char> in_view;  ///< per instance: inside the view frustum (drawn)
    size_t triangles = 0;
    size_t covered_pixels = 0; ///< pixels the instances cover (count_pixels only)
    size_t culled = 0;         ///< instances outside the view frustum, not drawn
    double tau_used = 0;       ///< budget mode: the tau the budget came to (pixels)
    size_t morphing = 0;       ///< instances drawn mid-transition in the last frame
};
FieldStats run_field_frames(Renderer& renderer, const Scene& scene, const lod::ProgressiveSequence& seq,
                            std::vector<std::unique_ptr<GpuMesh>>& instances, const FieldSettings& settings, int width,
                            int height, int frames);

/// Frame k of the fly-through of `frames` frames (--path): from the field's camera forward over
/// half the field's depth, swaying 8 degrees either side.
Camera field_path_camera(const FieldSettings& settings, int k, int frames);

/// Headless field scene (--scene field): frame times, triangles, and with --reference the share of
/// covered pixels that differ from full resolution. Returns the process exit code.
int run_field(const Options& options);

} // namespace lodview
