// lodlab core: the .lodseq file, a filtered base mesh and its progressive sequences (the
// byte layout is in docs/lodseq.md).
#pragma once

#include "lodlab/mesh.h"
#include "lodlab/sequence.h"

#include <string>
#include <vector>

namespace lod {

/// A .lodseq file: the filtered base mesh and one sequence per method.
struct LodFile {
    Mesh base;
    FilterReport filter;     ///< what the filter dropped when the base mesh was read
    std::string source_name; ///< file the base mesh came from (informative)
    std::vector<ProgressiveSequence> sequences;
};

/// 64-bit FNV-1a of the base mesh's arrays; stored in .lodseq to tie sequences to their mesh.
uint64_t mesh_hash(const Mesh& mesh);

/// Serialises (version 6, docs/lodseq.md): magic "LODSEQ\r\n", version, then tagged sections
/// (the base mesh and its hash, one per sequence, the measured errors), and a trailing FNV-1a
/// checksum of everything before it.
std::string encode_lodseq(const LodFile& file);
/// Parses and validates every count and index; throws InputError("NAME: problem"). Reads
/// versions 5 and 6. Returns the stored data only: the per-level errors that automatic LOD uses
/// are derived from it by derive_level_errors() (lodlab/level_error.h).
LodFile decode_lodseq(const std::string& bytes, const std::string& name);

void write_lodseq(const std::string& path, const LodFile& file);
LodFile read_lodseq(const std::string& path);

/// True when the file starts with the .lodseq magic.
bool is_lodseq_file(const std::string& path);

} // namespace lod
