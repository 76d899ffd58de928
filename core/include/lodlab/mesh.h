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

/// An indexed triangle mesh: 3 floats per vertex, 3 indices per triangle (counter-clockwise
/// seen from outside when the file is consistently oriented).
struct Mesh {
    std::vector<float> positions;  ///< x,y,z per vertex; size 3 * vertex_count()
    std::vector<uint32_t> indices; ///< 3 per triangle; every index < vertex_count()

    size_t vertex_count() const { return positions.size() / 3; }
    size_t triangle_count() const { return indices.size() / 3; }
};

/// A mesh as read from a file, before filtering: polygons of any size, CSR layout.
struct RawMesh {
    std::vector<float> positions;       ///< x,y,z per vertex
    std::vector<uint32_t> face_offsets; ///< size face_count + 1
    std::vector<uint32_t> face_indices; ///< vertex indices of all faces, concatenated
    size_t line_count = 0;              ///< OBJ `l` elements and the like (dropped as noise)
    size_t point_count = 0;             ///< OBJ `p` elements (dropped as noise)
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

/// Axis-aligned bounding box diagonal length of the vertices (0 for an empty mesh).
double bounding_box_diagonal(const float* positions, size_t vertex_count);

/// Every triangle's three edges as (smaller, larger) vertex pairs, sorted: an edge appears once
/// per triangle that has it.
std::vector<std::pair<uint32_t, uint32_t>> sorted_edges(const Mesh& mesh);

} // namespace lod
