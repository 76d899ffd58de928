// lodview renderer: a progressive mesh on the GPU, its shader, cameras and offscreen targets.
// OpenGL 3.3 core through glad; the core library never sees any of this.
#pragma once

#include "boundary_tracker.h"
#include "lodlab/animation.h"
#include "lodlab/closest_point.h"
#include "lodlab/normal_map.h"
#include "lodlab/sequence.h"
#include "lodlab/simplify.h"

#include <glad/gl.h>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <memory>
#include <string>
#include <vector>

namespace lodview {

// ===========================================================================================
// Cameras
// ===========================================================================================

/// The four views of the paper's Fig. 14, then the six views along the axes (from +x, -x, +y,
/// -y, +z, -z towards the model's centre), which the appearance error renders.
enum class View { AngledRight, Right, Left, AngledLeft, PosX, NegX, PosY, NegY, PosZ, NegZ };
const char* view_name(View v);
bool parse_view(const std::string& name, View* out);

/// Camera orbiting `target`. Turntable (the default): yaw about +y and pitch, in degrees, with
/// +y kept up on screen. Trackball: a free orientation (`trackball` set), turned by Shoemake's
/// arcball (ARCBALL, Graphics Interface 1992), so the model can be rolled and turned over.
/// Distance in model units.
struct Camera {
    float yaw = 35.0f;
    float pitch = 15.0f;
    bool trackball = false;
    /// Trackball only: camera-to-world rotation (the eye sits at target + orientation * (0, 0, distance)).
    glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};
    float distance = 1.6f;
    glm::vec3 target{0.0f};
    float fov_y = 35.0f;
    /// The model's up axis is +z (scans such as bunny_holes), not +y: the view turns it upright.
    bool z_up = false;
    /// Orthographic projection: the view volume of the perspective one at `distance`, without
    /// foreshortening.
    bool orthographic = false;
    glm::vec3 eye() const;
    /// Camera-to-world rotation of either mode.
    glm::quat rotation() const;
    /// Switches between turntable and trackball, keeping the view (a trackball view that has
    /// rolled comes back upright, with its direction of view kept).
    void set_trackball(bool on);
    /// Arcball turn for a drag from `from` to `to`, both in the view's normalised coordinates
    /// (x right, y up, the unit circle inscribed in the view).
    void arcball(glm::vec2 from, glm::vec2 to);
    /// The turn applied to every model before its offset (identity unless z_up).
    glm::mat4 upright() const;
    /// Distance at which a model of unit diagonal (a sphere of radius 0.5) fits a viewport of
    /// this aspect ratio, both ways (fit-to-view).
    float fit_distance(float aspect) const;
    glm::mat4 view() const;
    glm::mat4 projection(float aspect) const;
    /// Pixels per model unit at `depth` for a viewport `height` pixels high.
    float pixels_per_unit(float depth, int height) const;
};

/// Fig. 14's views of a model normalised to a unit bounding-box diagonal.
Camera camera_for_view(View v);
/// A camera reset (R, 1-4, the panel's view buttons): `fresh`, keeping the projection and the
/// kind of rotation the user chose on `cam`.
void reset_camera(Camera& cam, Camera fresh);

// ===========================================================================================
// Meshes on the GPU
// ===========================================================================================

/// What the surface shows (docs/viewer.md, shading). Appearance and the two attribute views need
/// a mesh with attributes; without, they draw as Plain.
enum class Shading : uint8_t {
    Appearance, ///< the file's look: base-colour textures, vertex colours, material colours, its normals
    Plain,      ///< one colour, flat or smooth (the geometry alone)
    Normals,    ///< the file's normals as colours (n * 0.5 + 0.5)
    UvChecker,  ///< a checker over the texture coordinates: stretch and seams show
};
const char* shading_name(Shading s);
bool parse_shading(const std::string& name, Shading* out);

struct DrawStyle {
    Shading shading = Shading::Appearance;
    bool smooth = false; ///< smooth (vertex normals) or flat (face normals)
    /// Smooth shading with the full-resolution mesh's vertex normals at every level (the
    /// progressive-mesh practice of keeping the original's attributes, Hoppe 1996), instead of
    /// normals recomputed from the level's own faces.
    bool base_normals = false;
    bool wireframe = false;    ///< overlay the edges
    bool show_classes = false; ///< colour by vertex class
    /// Colour by the per-vertex deviation from the original (GpuMesh::update_deviation), blue at
    /// 0 through green and yellow to red at `error_scale` (a fraction of the bounding-box
    /// diagonal) and beyond.
    bool error_map = false;
    float error_scale = 0.01f;
    /// The appearance shaded by the full-resolution surface's normals baked over its texture
    /// coordinates (lod::bake_normal_map; GpuMesh::set_normal_map), where the mesh has one.
    bool normal_map = false;
    glm::vec3 colour{0.85f, 0.82f, 0.76f};
};

/// A baked normal map on the GPU (lod::NormalMap): one 2D array texture, a layer a material,
/// mipmapped; shared by every mesh drawn over the same base (the field's instances).
class NormalMapTexture {
public:
    explicit NormalMapTexture(const lod::NormalMap& map);
    NormalMapTexture(const NormalMapTexture&) = delete;
    NormalMapTexture& operator=(const NormalMapTexture&) = delete;
    ~NormalMapTexture();
    GLuint texture() const { return texture_; }
    /// Per material, its layer or -1 (lod::NormalMap::layer_of_material).
    const std::vector<int>& layer_of_material() const { return layer_of_material_; }
    /// The share of the covered texels that two charts hold (left off the map).
    double overlap() const { return overlap_; }

private:
    GLuint texture_ = 0;
    std::vector<int> layer_of_material_;
    double overlap_ = 0;
};

/// The baked normal map of `base` (lod::bake_normal_map at `size` texels a side) on the GPU, or
/// null with a line in `warnings` when the mesh has no texture coordinates; a line too when
/// charts overlap on more than 1 % of the covered texels (left off the map, those pixels keep
/// the level's own normals).
std::shared_ptr<const NormalMapTexture> bake_normal_map_texture(const lod::Mesh& base, int size,
                                                                std::vector<std::string>* warnings);

/// One progressive sequence replayed on the GPU: moving the level uploads only the index range
/// (and, for QEM, the vertex range) that changed.
class GpuMesh {
public:
    GpuMesh() = default;
    GpuMesh(const GpuMesh&) = delete;
    GpuMesh& operator=(const GpuMesh&) = delete;
    ~GpuMesh();

    /// `base` and `seq` must outlive this object. `animation`, when given and not empty, is bound
    /// to `base` (lod::SceneAnimation::bind): its joints and weights go to the GPU beside the
    /// positions, and the mesh is drawn posed by the renderer's palette (Renderer::set_palette).
    void create(const lod::Mesh& base, const lod::ProgressiveSequence& seq,
                const lod::SceneAnimation* animation = nullptr);
    /// The mesh carries joints and weights (create was given an animation).
    bool skinned() const { return skinned_; }
    /// The mesh carries morph targets' deltas (lod::SceneAnimation::morph_deltas), weighed by the
    /// renderer's target weights when they are target_slots() many (Renderer::set_pose).
    bool has_targets() const { return target_deltas_texture_ != 0; }
    size_t target_slots() const { return target_slots_; }
    GLuint target_deltas_texture() const { return target_deltas_texture_; }
    /// Returns the replay time in microseconds (CPU replay plus buffer upload calls). Ends a
    /// geomorph in progress.
    double set_level(size_t level);
    /// Geomorph (Hoppe 1996, section 4.2; docs/viewer.md, transitions): the mesh shows level
    /// `from` turning into level `to`. The finer of the two is replayed, and each of its vertices
    /// and wedges gets a second position, normal, texture coordinate and colour: its ancestor's at
    /// the coarser level (lod::level_ancestors), as that level has them (a QEM target's moved
    /// position, the attribute quadric's values). The shader slides between the two by
    /// set_morph's progress, so no triangle pops. `start`: when it began, on the caller's clock.
    /// Returns the time taken in microseconds.
    /// `crossfade`: instead of sliding, both ends are drawn, each over its share of the pixels
    /// in a screen-space dither (Renderer::draw), the coarser end as the finer level at its
    /// ancestors' positions.
    double begin_morph(size_t from, size_t to, double start, bool crossfade = false);
    bool crossfading() const { return morphing_ && crossfade_; }
    /// Progress 0 (level `from`) to 1 (level `to`).
    void set_morph(float progress);
    /// Replays level `to` and draws it as it is.
    void end_morph() { set_level(morph_to_); }
    bool morphing() const { return morphing_; }
    /// The level a morph goes to, else the level shown.
    size_t destination() const { return morphing_ ? morph_to_ : level(); }
    double morph_start() const { return morph_start_; }
    /// The shader's weight of the coarser end (0 when not morphing).
    float morph_weight() const { return morphing_ ? morph_weight_ : 0.0f; }
    /// The caller's frame counter when the mesh was last drawn (0: never): a level change of a
    /// mesh not on screen a frame before is not seen, and needs no transition.
    uint64_t drawn_frame() const { return drawn_frame_; }
    void set_drawn_frame(uint64_t frame) { drawn_frame_ = frame; }
    /// `base_normals`: see DrawStyle::base_normals.
    void set_smooth(bool smooth, bool base_normals = false);
    void draw() const;
    void draw_boundary() const;
    /// The mesh has attributes (lod::Mesh::wedges): draw_appearance() draws them.
    bool has_appearance() const { return appearance_vao_ != 0; }
    bool has_file_normals() const { return has_file_normals_; }
    bool has_uv() const { return has_uv_; }
    /// Some material is glTF alphaMode BLEND: Renderer::draw draws those fragments in a second,
    /// blended pass.
    bool has_blend() const { return has_blend_; }
    /// Draws the level over its wedges (index-only replay, as draw()), with the textures bound
    /// (and the normal map, `with_normal_map`, where the mesh has one).
    void draw_appearance(bool with_normal_map = false) const;
    /// Shades the appearance with `map` (baked from this mesh's base) where DrawStyle::normal_map
    /// asks: each wedge gets its material's layer (attribute 15). Null: none.
    void set_normal_map(std::shared_ptr<const NormalMapTexture> map);
    bool has_normal_map() const { return normal_map_ != nullptr; }
    /// Textures that could not be loaded, one line each ("texture X of material 'M' ...").
    const std::vector<std::string>& texture_warnings() const { return texture_warnings_; }
    /// The error map's values for the level on screen (lod::vertex_deviation against `original`
    /// and its tree), computed again only when the level has changed since the last call.
    /// Returns the time taken in milliseconds (0 when nothing was computed).
    double update_deviation(const lod::Mesh& original, const lod::ClosestPointTree& tree);
    /// The largest value of the last update, as a fraction of the bounding-box diagonal.
    float max_deviation() const { return max_deviation_; }

    const lod::ProgressiveSequence& sequence() const { return *seq_; }
    const lod::Replayer& replayer() const { return *replayer_; }
    size_t level() const { return replayer_->level(); }
    uint32_t triangle_count() const { return replayer_->triangle_count(); }
    /// Model matrix that maps the mesh onto a unit bounding-box diagonal around the origin.
    const glm::mat4& model() const { return model_; }
    float diagonal() const { return diagonal_; }
    /// Frames the mesh as `other` is framed (by its box, not this mesh's own), so that two
    /// meshes drawn with one camera are drawn in one frame.
    void use_frame_of(const GpuMesh& other) {
        model_ = other.model_;
        diagonal_ = other.diagonal_;
    }

private:
    void update_normals();
    void update_boundary() const; // only when the boundary is drawn, from the slots that changed
    // The animation's element (lod::SceneAnimation: a wedge of a mesh with attributes, else a
    // vertex) of each vertex of the vertex path (a vertex's first wedge) or of the wedge path.
    std::vector<uint32_t> animation_elements(bool wedge_path) const;
    // the skin: per element of the vertex path and of the wedge path, four palette entries and
    // four weights (attributes 8 and 9)
    void create_skin(const lod::SceneAnimation& animation);
    bool skinned_ = false;
    GLuint joints_ = 0, weights_ = 0, wedge_joints_ = 0, wedge_weights_ = 0;
    // morph targets: every delta in one texture buffer (two texels each), and per element of
    // the vertex path and of the wedge path its first delta and count (attribute 14); a mesh
    // too large for the texture buffer is left unmorphed with a line in texture_warnings()
    void create_targets(const lod::SceneAnimation& animation, std::vector<std::string>* warnings);
    GLuint target_ranges_ = 0, wedge_target_ranges_ = 0, target_deltas_ = 0, target_deltas_texture_ = 0;
    size_t target_slots_ = 0;
    const lod::Mesh* base_ = nullptr;
    const lod::ProgressiveSequence* seq_ = nullptr;
    std::unique_ptr<lod::Replayer> replayer_;
    GLuint vao_ = 0, positions_ = 0, normals_ = 0, classes_ = 0, deviation_ = 0, indices_ = 0;
    size_t deviation_level_ = SIZE_MAX; // the level the deviation buffer holds
    float max_deviation_ = 0;
    GLuint boundary_vao_ = 0, boundary_buffer_ = 0;
    mutable GLsizei boundary_count_ = 0;
    mutable bool boundary_dirty_ = true; // the level changed since the boundary was extracted
    // slots the replay changed since the boundary was last brought up to date
    mutable size_t boundary_lo_ = SIZE_MAX, boundary_hi_ = 0;
    mutable lodapp::BoundaryTracker boundary_tracker_;
    bool smooth_ = false, base_normals_ = false;
    std::vector<float> normal_data_; // what the normals buffer holds (smooth shading)
    // the geomorph: per vertex of the finer level (attributes 10, 11) and per wedge (10 to 13),
    // its ancestor's position, normal, texture coordinate and colour at the coarser level
    GLuint morph_positions_ = 0, morph_normals_ = 0, wedge_morph_positions_ = 0, wedge_morph_normals_ = 0,
           wedge_morph_uv_ = 0, wedge_morph_colour_ = 0;
    bool morphing_ = false, crossfade_ = false;
    size_t morph_from_ = 0, morph_to_ = 0;
    float morph_weight_ = 0;
    double morph_start_ = 0;
    uint64_t drawn_frame_ = 0;
    // the appearance: per wedge positions, the file's normals, uv, colour (vertex colour times the
    // material's), texture layer (-1: none); the wedge index buffer; the textures, one layer a
    // material, in one 2D array
    void create_appearance();
    GLuint appearance_vao_ = 0, wedge_positions_ = 0, wedge_normals_ = 0, wedge_uv_ = 0, wedge_colour_ = 0,
           wedge_layer_ = 0, wedge_cutoff_ = 0, wedge_indices_ = 0, textures_ = 0;
    bool has_file_normals_ = false, has_uv_ = false, has_blend_ = false;
    /// The GPU's per-wedge normals, texture coordinates and colours (times the material's
    /// factor) of wedges [begin, end) in the sequence's wedge order, at the replayer's level.
    void wedge_values(size_t begin, size_t end, std::vector<float>* normal, std::vector<float>* uv,
                      std::vector<float>* colour) const;
    std::vector<float> wedge_position_data_;
    std::vector<std::string> texture_warnings_;
    std::shared_ptr<const NormalMapTexture> normal_map_;
    GLuint wedge_normal_layer_ = 0; // attribute 15: the wedge's layer in the normal map (-1: none)
    glm::mat4 model_{1.0f};
    float diagonal_ = 1.0f;
};

// ===========================================================================================
// Shader and draw calls
// ===========================================================================================

class Renderer {
public:
    /// Compiles the shaders (sources are compiled into the binary from shaders/). Throws
    /// std::runtime_error with the driver's log on failure.
    void create();
    /// The pose skinned meshes are drawn in (lod::SceneAnimation::pose: 16 floats a matrix);
    /// empty: at rest, as the mesh's own positions.
    void set_palette(const std::vector<float>& palette);
    bool posing() const { return palette_entries_ > 0; }
    /// The weight of each morph target slot (lod::SceneAnimation::morph_weights); empty: none.
    void set_target_weights(const std::vector<float>& weights);
    /// Both, for `clip` at `time` (lod::SceneAnimation::pose and morph_weights).
    void set_pose(const lod::SceneAnimation& animation, size_t clip, double time);
    /// At rest: no palette and no morph weights.
    void clear_pose();
    ~Renderer();
    void begin_frame(int x, int y, int width, int height, glm::vec3 clear = glm::vec3(0.16f, 0.17f, 0.19f),
                     bool clear_all = true);
    void draw(const GpuMesh& mesh, const Camera& camera, float aspect, const DrawStyle& style,
              glm::vec3 offset = glm::vec3(0.0f));
    /// The mesh's edges alone, in one colour, depth-tested against what is drawn (the overlay of
    /// the original over a level: where the original lies outside the level, its edges show).
    void draw_edges(const GpuMesh& mesh, const Camera& camera, float aspect, glm::vec3 colour);

private:
    /// The program (`with_map`: the one that samples the baked normal map) and the frame's
    /// uniforms: the mesh's model, the camera, the instance offset.
    void use(const GpuMesh& mesh, const Camera& camera, float aspect, glm::vec3 offset, bool with_map = false);
    /// The mesh is drawn skinned by the palette or moved by morph target weights.
    bool posed(const GpuMesh& mesh) const;
    /// `style` asks for the baked normal map, `mesh` has one and is not posed.
    bool mapped(const GpuMesh& mesh, const DrawStyle& style) const;
    /// The uniform locations below are `program`'s.
    void locate(GLuint program);
    GLuint program_ = 0, mapped_program_ = 0, located_ = 0;
    GLint u_model_ = -1, u_view_projection_ = -1, u_offset_ = -1, u_smooth_ = -1, u_colour_mode_ = -1, u_colour_ = -1,
          u_eye_ = -1, u_error_scale_ = -1, u_textures_ = -1, u_pass_ = -1, u_skinned_ = -1, u_palette_ = -1,
          u_morph_ = -1, u_fade_ = -1, u_fade_side_ = -1, u_morph_targets_ = -1, u_target_deltas_ = -1,
          u_target_weights_ = -1, u_normal_map_ = -1, u_normal_maps_ = -1;
    /// The surface of `mesh` (its appearance, or one colour), in the passes its style asks for.
    void draw_surface(const GpuMesh& mesh, const DrawStyle& style);
    GLuint palette_buffer_ = 0, palette_texture_ = 0;
    size_t palette_entries_ = 0;
    GLuint target_weights_buffer_ = 0, target_weights_texture_ = 0;
    size_t target_weights_ = 0;
};

/// The bound framebuffer's coverage, width x height, one byte per pixel, top row first: 1 where
/// the last frame wrote depth, else 0.
std::vector<unsigned char> read_covered(int width, int height);

/// Colour + depth framebuffer for headless capture and screenshots.
class OffscreenTarget {
public:
    ~OffscreenTarget();
    void create(int width, int height);
    void bind() const;
    /// RGB8 rows, top row first.
    std::vector<unsigned char> read_rgb() const;
    /// One byte per pixel, top row first: 1 where the last frame wrote depth (covered), else 0.
    std::vector<unsigned char> read_coverage() const;
    int width() const { return width_; }
    int height() const { return height_; }

private:
    GLuint fbo_ = 0, colour_ = 0, depth_ = 0;
    int width_ = 0, height_ = 0;
};

/// Throws std::runtime_error naming `where` when glGetError() reports anything.
void check_gl(const char* where);

} // namespace lodview
