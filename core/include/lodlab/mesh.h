// lodlab core: triangle meshes and the noise filter of Ng & Wong §3 step (1).
//
// Everything that enters lodlab passes through filter_mesh() (lodlab/io.h reads the files): it
// triangulates polygons and drops the "noise" the paper's first step talks about. Errors a user
// can act on are thrown as lod::InputError whose what() is one line: "FILE: problem".
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace lod {

/// A material as OBJ's MTL and glTF's metallic-roughness model share it: what lodlab needs to
/// keep a primitive's look and to write it back. Texture paths are as the reader resolved them
/// (relative to the current directory, or absolute); writers copy the files beside their output.
/// How a material's alpha (base colour factor times texture times vertex colour) is read, as
/// glTF 2.0's alphaMode: ignored, a cutoff below which nothing is drawn, or blended.
enum class AlphaMode : uint8_t { Opaque, Mask, Blend };

/// An image one of a material's other slots uses: a file, or bytes embedded in the file, as
/// Material::base_color_texture and base_color_image are for the base colour.
struct MaterialTexture {
    std::string path;  ///< the image's file, "" when none or embedded
    std::string image; ///< embedded bytes, untouched
    std::string mime;  ///< their MIME type ("image/png")
    bool empty() const { return path.empty() && image.empty(); }
};

struct Material {
    std::string name;
    float base_color[4] = {1, 1, 1, 1}; ///< linear RGBA (MTL: Kd and d)
    std::string base_color_texture;     ///< path of the image, "" when none (MTL: map_Kd)
    /// An image embedded in the file (a .glb's buffer view, a data URI): its bytes, untouched,
    /// and its MIME type ("image/png"); base_color_texture is then "". Writers put it beside
    /// their output (OBJ) or embed it again (glTF).
    std::string base_color_image;
    std::string base_color_image_mime;
    bool double_sided = false;
    AlphaMode alpha_mode = AlphaMode::Opaque; ///< glTF alphaMode; an MTL's d below 1 reads as Blend
    float alpha_cutoff = 0.5f;                ///< glTF alphaCutoff (Mask): below it nothing is drawn
    /// glTF's metallic-roughness model beyond the base colour, read from glTF and written back
    /// (lodview draws the base colour only). The textures use TEXCOORD_0, the one set kept.
    float metallic = 0, roughness = 1; ///< metallicFactor, roughnessFactor (0 and 1 for an MTL)
    MaterialTexture metallic_roughness, normal, occlusion, emissive;
    float normal_scale = 1, occlusion_strength = 1;
    float emissive_factor[3] = {0, 0, 0};
    /// Any of the above differs from an MTL's plain material.
    bool has_pbr() const {
        return metallic != 0 || roughness != 1 || !metallic_roughness.empty() || !normal.empty() ||
               !occlusion.empty() || !emissive.empty() || normal_scale != 1 || occlusion_strength != 1 ||
               emissive_factor[0] != 0 || emissive_factor[1] != 0 || emissive_factor[2] != 0;
    }
};

/// Per-corner attributes (Hoppe 1998, "Efficient implementation of progressive meshes": wedges).
/// The mesh's vertices are welded by position, so the measures see one surface; a wedge is a
/// group of a vertex's corners that share every attribute and the material. A vertex with more
/// than one wedge is a seam vertex (a UV, normal or material seam). The collapse engine moves a
/// seam vertex along its seam only and maps each of its wedges onto a wedge of its target, so a
/// level uses the file's own attribute values (docs/attributes.md).
struct Wedges {
    std::vector<uint32_t> vertex;   ///< per wedge: its vertex (position)
    std::vector<uint32_t> corner;   ///< 3 per triangle: the wedge at each corner; vertex[corner[i]] == indices[i]
    std::vector<float> normal;      ///< 3 per wedge, or empty
    std::vector<float> uv;          ///< 2 per wedge (TEXCOORD_0; v = 0 at the image's first row, as
                                    ///< glTF; OBJ's and PLY's v is flipped on read and write), or empty
    std::vector<float> color;       ///< 4 per wedge, linear RGBA, or empty
    std::vector<uint32_t> material; ///< per wedge: index into Mesh::materials, or empty (one material)
    /// Per wedge: the file vertex it stands for, or empty. Set by a reader that writes its own
    /// file back (a glTF scene kept whole, lodlab/scene.h), so that a level's wedges name the
    /// vertices whose every attribute (tangents, skin weights, morph targets) is copied as it is.
    std::vector<uint32_t> source;

    size_t count() const { return vertex.size(); }
    bool empty() const { return vertex.empty(); }
};

/// An indexed triangle mesh: 3 floats per vertex, 3 indices per triangle (counter-clockwise
/// seen from outside when the file is consistently oriented), and optionally the attributes of
/// its corners (wedges) and its materials. A mesh without wedges is bare geometry, as the
/// paper's models are.
struct Mesh {
    std::vector<float> positions;  ///< x,y,z per vertex; size 3 * vertex_count()
    std::vector<uint32_t> indices; ///< 3 per triangle; every index < vertex_count()
    Wedges wedges;                 ///< empty, or the attributes of every corner
    std::vector<Material> materials;

    size_t vertex_count() const { return positions.size() / 3; }
    size_t triangle_count() const { return indices.size() / 3; }
    bool has_attributes() const { return !wedges.empty(); }
    /// The material of triangle t (0 when the mesh has one material).
    uint32_t triangle_material(size_t t) const {
        return wedges.material.empty() ? 0 : wedges.material[wedges.corner[3 * t]];
    }
};

/// A mesh as read from a file, before filtering: polygons of any size, CSR layout.
struct RawMesh {
    std::vector<float> positions;       ///< x,y,z per vertex
    std::vector<uint32_t> face_offsets; ///< size face_count + 1
    std::vector<uint32_t> face_indices; ///< vertex indices of all faces, concatenated
    /// Attributes, each optional: a pool of values and, per corner (parallel to face_indices),
    /// an index into it or kNone. Per-vertex attributes (PLY) index the pool by vertex.
    static constexpr uint32_t kNone = UINT32_MAX;
    std::vector<float> normals;                ///< 3 per entry
    std::vector<float> uvs;                    ///< 2 per entry
    std::vector<float> colors;                 ///< 4 per entry, linear RGBA
    std::vector<uint32_t> face_normal_indices; ///< per corner, or empty
    std::vector<uint32_t> face_uv_indices;     ///< per corner, or empty
    std::vector<uint32_t> face_color_indices;  ///< per corner, or empty
    std::vector<uint32_t> face_materials;      ///< per face: index into materials, or empty
    /// Per corner, or empty: an opaque id of the file vertex the corner uses (Wedges::source).
    /// Corners with different ids are different wedges even where every attribute above agrees.
    std::vector<uint32_t> face_source_ids;
    std::vector<Material> materials;
    size_t line_count = 0;  ///< OBJ `l` elements and the like (dropped as noise)
    size_t point_count = 0; ///< OBJ `p` elements (dropped as noise)
    /// What the reader accepted but a user should know ("a stray header line ... skipped"),
    /// one line each, without the file name; filter_mesh passes them on in its report.
    std::vector<std::string> warnings;

    size_t vertex_count() const { return positions.size() / 3; }
    size_t face_count() const { return face_offsets.empty() ? 0 : face_offsets.size() - 1; }
};

/// What the noise filter dropped (paper §3: "standalone vertices and edges").
struct FilterReport {
    size_t input_vertex_count = 0;
    size_t input_face_count = 0; ///< faces as written in the file (any size)
    size_t polygon_count = 0;    ///< faces with more than 3 corners, fan-triangulated
    size_t line_count = 0;       ///< lines, points and faces with fewer than 3 corners
    size_t degenerate_count = 0; ///< triangles with a repeated index or zero area
    size_t duplicate_count = 0;  ///< triangles on the same 3 vertices, wound the same way, as an earlier one
    /// Triangles on the same 3 vertices as an earlier one but wound the other way: the back of
    /// double-sided geometry. Kept (FilterOptions::keep_double_sided) as a shell of their own,
    /// on copies of their vertices, so each side simplifies as the surface it is.
    size_t double_sided_count = 0;
    size_t welded_vertex_count = 0;     ///< vertices merged into an exactly equal position
    size_t standalone_vertex_count = 0; ///< vertices referenced by no kept triangle
    size_t output_vertex_count = 0;
    size_t output_triangle_count = 0;
    /// The reader's warnings and the filter's own (back faces kept), one line each.
    std::vector<std::string> warnings;
};

struct FilterOptions {
    /// Keep a triangle wound opposite to an earlier one on the same vertices (double-sided
    /// geometry) as a separate shell; false drops it as a duplicate, the paper's noise filter as
    /// lodlab first read it (`lodlab bench` reproduces the paper so).
    bool keep_double_sided = true;
    /// Keep the file's normals, texture coordinates, colours and materials as wedges
    /// (Mesh::wedges); false reads bare geometry, as the paper's models are (`lodlab bench`).
    bool keep_attributes = true;
};

/// A problem with a file the user gave us. what() is "PATH: problem", one line.
class InputError : public std::runtime_error {
public:
    InputError(const std::string& path, const std::string& problem) : std::runtime_error(path + ": " + problem) {}
};

/// Paper §3 step (1): triangulate, drop lines / degenerate / duplicate triangles, weld exactly
/// equal positions, drop standalone vertices. A back face (FilterReport::double_sided_count)
/// is not a duplicate: it is kept after the other triangles, on vertex copies of its own. `name` is used in errors.
/// Throws InputError when no triangle is left.
Mesh filter_mesh(const RawMesh& raw, const std::string& name, FilterReport* report = nullptr,
                 const FilterOptions& options = {});

/// Vertices with more than one wedge (UV, normal or material seams); 0 without attributes.
size_t seam_vertex_count(const Mesh& mesh);

/// "normals, uv, colours, 5 materials (5 textured)": what a mesh carries besides positions, or
/// "none".
std::string attribute_summary(const Mesh& mesh);

/// Per vertex, the sum of the cross products of its triangles' edges (twice their area vectors):
/// its area-weighted normal, not normalised (3 per vertex; zero for a vertex no triangle uses).
std::vector<double> area_weighted_normals(const Mesh& mesh);
/// The same normalised: each vertex's unit smooth normal (3 per vertex; zero for a vertex whose
/// area-weighted normal is zero).
std::vector<float> smooth_vertex_normals(const Mesh& mesh);

/// Axis-aligned bounding box diagonal length of the vertices (0 for an empty mesh).
double bounding_box_diagonal(const float* positions, size_t vertex_count);

/// Every triangle's three edges as (smaller, larger) vertex pairs, sorted: an edge appears once
/// per triangle that has it.
std::vector<std::pair<uint32_t, uint32_t>> sorted_edges(const Mesh& mesh);

} // namespace lod
