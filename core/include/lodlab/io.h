// lodlab core: reading and writing mesh files. The formats lodlab knows are one table
// (mesh_formats()); docs/formats.md says what each reader accepts and refuses.
#pragma once

#include "lodlab/mesh.h"

#include <string>
#include <vector>

namespace lod {

/// One format of the registry.
struct MeshFormat {
    const char* extension;   ///< lower case, no dot ("obj")
    const char* description; ///< for help texts ("Wavefront OBJ")
};

/// Every format lodlab reads and writes, in the order help texts list them.
const std::vector<MeshFormat>& mesh_formats();
/// True when `extension` (lower case, no dot) names a format of mesh_formats().
bool is_mesh_extension(const std::string& extension);
/// ".obj, .off or .ply": the extensions for help texts and errors (`last_separator` before the
/// last one).
std::string mesh_extension_list(const char* last_separator = " or ");

/// Reads a mesh file by its extension (case-insensitive; mesh_formats()) into a RawMesh.
/// Throws InputError for a missing, unreadable, truncated or malformed file, out-of-range
/// indices and non-finite coordinates.
RawMesh read_raw_mesh(const std::string& path);

/// Parses a mesh from memory; `format` is an extension of mesh_formats() ("obj"); `name` is used in
/// errors.
RawMesh parse_raw_mesh(const std::string& bytes, const std::string& format, const std::string& name);

/// read_raw_mesh + filter_mesh.
Mesh read_mesh(const std::string& path, FilterReport* report = nullptr, const FilterOptions& options = {});

/// Writes a mesh by its extension (PLY as binary little endian), atomically: the data goes to a
/// temporary file beside `path` that is renamed over it only when complete. An OBJ with
/// materials gets its MTL beside it (named after it) and copies of its textures, written first.
/// Returns warnings, one line each without the file name: attributes a format cannot hold
/// (OFF), a texture that could not be copied. Throws InputError.
std::vector<std::string> write_mesh(const std::string& path, const Mesh& mesh);

/// The levels of one asset for an engine that switches between them (lodlab export;
/// docs/formats.md, "LOD chains").
struct LodChain {
    std::vector<Mesh> levels; ///< finest first
    /// Every level has levels[0]'s vertices and wedges (a half-edge sequence's levels are index
    /// remaps over them) and its own triangles: the file holds one vertex buffer.
    bool shared_vertices = false;
    /// Empty, or one value per level (MSFT_screencoverage): the smallest share of the screen's
    /// area at which the level is drawn; under the last value nothing is.
    std::vector<double> screen_coverage;
};

/// Writes a chain as one .gltf or .glb with MSFT_lod on its node: an engine that knows the
/// extension switches levels, any other draws the finest. Atomic as write_mesh; returns its
/// warnings. Throws InputError (also for another extension).
std::vector<std::string> write_lod_chain(const std::string& path, const LodChain& chain);

/// Lower-case extension without the dot ("obj"), or "" when there is none.
std::string file_extension(const std::string& path);

/// Writes `bytes` to `path` atomically (temporary + rename). Throws InputError on failure.
void write_file_atomic(const std::string& path, const std::string& bytes);

/// Reads a whole file. Throws InputError when it is missing or unreadable.
std::string read_file(const std::string& path);

} // namespace lod
