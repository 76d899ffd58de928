// lodlab core: the .lodseq file, a filtered base mesh and its progressive sequences (the
// byte layout is in docs/lodseq.md).
#pragma once

#include "lodlab/mesh.h"
#include "lodlab/sequence.h"

#include <string>
#include <vector>

namespace lod {

/// One mesh of a glTF scene kept whole (docs/lodseq.md, "Scenes"): GltfScene::mesh(mesh) as the
/// build saw it, in the mesh's own space, and its sequences, one per method of the file in the
/// same order.
struct ScenePart {
    uint32_t mesh = 0; ///< index into the source's glTF `meshes`
    Mesh base;
    FilterReport filter;
    std::vector<ProgressiveSequence> sequences;
};

/// A .lodseq file: the filtered base mesh and one sequence per method. Built from a glTF scene, it
/// also holds the scene's parts and names its source file with the file's size and checksum, so
/// that `lodlab extract` can write a level back into the scene (docs/lodseq.md, "Scenes").
struct LodFile {
    Mesh base;               ///< the asset as one mesh (a scene flattened into world space)
    FilterReport filter;     ///< what the filter dropped when the base mesh was read
    std::string source_name; ///< file the base mesh came from (as given to lodlab build)
    std::vector<ProgressiveSequence> sequences;
    uint64_t source_size = 0;     ///< the source file's bytes (with parts only)
    uint64_t source_checksum = 0; ///< 64-bit FNV-1a of them (with parts only)
    std::vector<ScenePart> parts; ///< every mesh some node draws, when the source is a glTF scene
};

/// The size and 64-bit FNV-1a of a file's bytes, as LodFile::source_size/source_checksum hold them.
uint64_t file_checksum(const std::string& bytes);

/// 64-bit FNV-1a of the base mesh's arrays; stored in .lodseq to tie sequences to their mesh.
uint64_t mesh_hash(const Mesh& mesh);

/// Serialises (version 9, docs/lodseq.md): magic "LODSEQ\r\n", version, then tagged sections
/// (the base mesh and its hash, one per sequence, the measured errors), and a trailing FNV-1a
/// checksum of everything before it.
std::string encode_lodseq(const LodFile& file);
/// Parses and validates every count and index; throws InputError("NAME: problem"). Reads
/// versions 5 to 9, and derives what version 9 leaves out (each collapse's corners and the wedges
/// they held). The per-level errors that automatic LOD uses are not derived here but by
/// derive_level_errors() (lodlab/level_error.h).
LodFile decode_lodseq(const std::string& bytes, const std::string& name);

void write_lodseq(const std::string& path, const LodFile& file);
LodFile read_lodseq(const std::string& path);

/// True when the file starts with the .lodseq magic.
bool is_lodseq_file(const std::string& path);

} // namespace lod
