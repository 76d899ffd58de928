// lodview: shared declarations of the window and headless modes.
#pragma once

#include "cli_main.h"
#include "lodlab/level_error.h"
#include "lodlab/lod_select.h"
#include "renderer.h"
#include "lodlab/sequence.h"

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace lodview {

using lodapp::UsageError;

struct Options {
    std::string mesh, method = "pvlod", blend, ratios = "paper";
    double percent = 0;
    long long faces = -1;
    std::string view = "angled-right", views = "all", size = "640x480", out, compare, scene = "single", auto_lod = "on";
    std::string backend = "auto";
    std::string cull = "on";            ///< field scene: frustum culling
    std::string lod_error = "measured"; ///< automatic LOD: measured, mean or estimate
    long long budget = 0;               ///< field scene: triangle budget per frame (0: off)
    bool reference = false;             ///< field scene: compare with a full-resolution frame
    std::string mode = "single";        ///< window: start in single, compare or field mode
    std::string up = "y";               ///< the model's up axis: y, or z for scans such as bunny_holes
    std::string bands; ///< field scene with --auto-lod off: "P0,P1,P2" percentages for 3 distance bands
    double tau = 1.0;
    int grid = 10;
    int frames = 60;
    int supersample = 1;           ///< field scene: samples per pixel along each axis (1..4)
    std::string normals = "level"; ///< smooth shading's normals: level (recomputed) or base (full resolution's)
    bool headless = false, smooth = false, wireframe = false, classes = false, json = false;
    /// Window: write --out (PNG + JSON sidecar) after this many frames and exit 0 (0: never).
    int screenshot_after = 0;
    /// Window: scripted input (app/input_queue.h); its frames count once the builds are over.
    std::string events;
};

/// The base mesh and the sequences built (or read from a .lodseq) so far.
struct Scene {
    std::string source;
    lod::Mesh base;
    lod::Classification classes;
    std::vector<std::unique_ptr<lod::ProgressiveSequence>> sequences;
    /// Measure each sequence built here (level_error.h) for automatic LOD. Sequences read from a
    /// .lodseq keep what the file holds.
    bool measure = false;
    /// Throws lod::InputError.
    void load(const std::string& path);
    /// The sequence of `method` if it is there, else nullptr.
    const lod::ProgressiveSequence* find(const lod::MethodDescriptor& method) const;
    /// The sequence of `method`, built now if it is not there yet.
    const lod::ProgressiveSequence& sequence_for(const lod::MethodDescriptor& method,
                                                 const std::function<bool(double)>& progress = {});
    /// Builds the missing sequences of `methods` concurrently (lod::parallel_for, one thread per
    /// method; 0 threads: the hardware's). The results are what sequence_for would build.
    void prebuild(const std::vector<lod::MethodDescriptor>& methods, unsigned threads = 0);
};

struct Image {
    int width = 0, height = 0;
    std::vector<unsigned char> rgb; ///< top row first
    void fill_rect(int x0, int y0, int x1, int y1, unsigned char r, unsigned char g, unsigned char b);
    void text(int x, int y, const std::string& s, int scale);
    void blit(const Image& tile, int x, int y);
};

void write_png(const std::string& path, const Image& image);
Image render_tile(Renderer& renderer, OffscreenTarget& target, const GpuMesh& mesh, const Camera& camera,
                  const DrawStyle& style);
lod::MethodDescriptor parse_method_or_blend(const std::string& method, const std::string& blend,
                                            const std::string& ratios);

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
};
/// Where the field scene looks from unless told otherwise: low over the first row.
Camera field_camera();
struct FieldStats {
    std::vector<double> frame_ms;
    std::vector<size_t> levels;
    size_t triangles = 0;
    size_t covered_pixels = 0; ///< pixels the instances cover (count_pixels only)
    size_t culled = 0;         ///< instances outside the view frustum, not drawn
    double tau_used = 0;       ///< budget mode: the tau the budget came to (pixels)
};
FieldStats run_field_frames(Renderer& renderer, const Scene& scene, const lod::ProgressiveSequence& seq,
                            std::vector<std::unique_ptr<GpuMesh>>& instances, const FieldSettings& settings, int width,
                            int height, int frames);

/// Headless single capture: PNG plus JSON sidecar. Returns the process exit code.
int run_capture(const Options& options);

/// The interactive window (GLFW + Dear ImGui). With no display it falls back to a headless
/// screenshot of the same scene. Returns the process exit code.
int run_window(const Options& options);

} // namespace lodview
