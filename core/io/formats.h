// lodlab core, internal: one reader and one writer per mesh format; the registry in
// io/formats.cpp lists them (adding a format: a pair here and a row there).
#pragma once

#include "lodlab/io.h"

#include <string>
#include <string_view>
#include <vector>

namespace lod {
namespace detail {

/// How a reader was called: from a file (whose companions, an OBJ's MTL and textures, are to be
/// read from beside it) or from memory (they are not).
struct ReadContext {
    bool read_companions = false;
};

/// One file a writer produces: `bytes`, or a copy of the file `copy_from` (a texture); or,
/// with `warning`, no file but a warning in `bytes` for write_mesh to pass on.
struct OutputFile {
    std::string path;
    std::string bytes;
    std::string copy_from;
    bool warning = false;
};

/// A whole file in memory, read in one call. A large one goes into a buffer of its own pages
/// (HugePageAllocator: huge pages where the kernel has them), which no one zero-fills first as a
/// std::string would: a tenth of a large OFF's read. Throws InputError as read_file does.
class FileBuffer {
public:
    explicit FileBuffer(const std::string& path);
    ~FileBuffer();
    FileBuffer(const FileBuffer&) = delete;
    FileBuffer& operator=(const FileBuffer&) = delete;
    std::string_view view() const { return map_ ? std::string_view(map_, size_) : std::string_view(copy_); }

private:
    char* map_ = nullptr;
    size_t size_ = 0, mapped_ = 0;
    std::string copy_; // a small file, or one that is no regular file
};

/// Writes what a writer produced, each file atomically, in order (the main one last); a copy
/// that cannot be read and a writer's warnings go to *warnings. Throws InputError.
void write_output_files(const std::vector<OutputFile>& files, std::vector<std::string>* warnings);

// Readers: the whole file in memory; `name` is used in errors (and, for a file, is its path).
// Throw InputError.
RawMesh parse_obj(std::string_view bytes, const std::string& name, const ReadContext& context);
RawMesh parse_off(std::string_view bytes, const std::string& name, const ReadContext& context);
RawMesh parse_ply(std::string_view bytes, const std::string& name, const ReadContext& context);
RawMesh parse_gltf(std::string_view bytes, const std::string& name, const ReadContext& context);

// Writers: the files to write, the one at `path` last; `path` is used in errors. Throw InputError.
std::vector<OutputFile> encode_obj(const Mesh& mesh, const std::string& path);
std::vector<OutputFile> encode_off(const Mesh& mesh, const std::string& path);
std::vector<OutputFile> encode_ply(const Mesh& mesh, const std::string& path);
std::vector<OutputFile> encode_gltf(const Mesh& mesh, const std::string& path); // .gltf and .glb
/// A LOD chain as one glTF: a node and a mesh per level, MSFT_lod on the first (see LodChain).
std::vector<OutputFile> encode_gltf_lods(const std::vector<const Mesh*>& levels, bool shared_vertices,
                                         const std::vector<double>& screen_coverage, const std::string& path);

/// File names for the textures a writer puts beside its output: one a distinct source, its own
/// base name unless another source took that name (then "name_2.png", ...). Sources are file
/// paths, or an embedded image's bytes with its extension.
class TextureNames {
public:
    /// The name for the file at `path` (the same name every time it is asked); `fresh` says
    /// whether this is its first use (the caller copies it then).
    std::string for_file(const std::string& path, bool* fresh);
    /// The name for embedded `bytes` of the given extension, `stem` + "_imageN" + ext.
    std::string for_bytes(const std::string& bytes, const std::string& stem, const std::string& ext, bool* fresh);

private:
    std::string unique(std::string name);
    std::vector<std::pair<std::string, std::string>> files_, blobs_; // source -> name
    std::vector<std::string> taken_;
};

// Paths and messages the readers and writers share.
/// "dir/" of "dir/name.ext" ("" for a bare name).
std::string directory_of(const std::string& path);
/// "name.ext" of "dir/name.ext".
std::string base_name(const std::string& path);
/// "name" of "dir/name.ext".
std::string file_stem(const std::string& path);
/// A library's message (tinyobjloader's, tinygltf's: several lines, ending in "\n" or "\n.") as one line.
std::string one_line(std::string text);
/// The file extension for an embedded image of MIME type `mime`: "jpg" for JPEG, else "png".
std::string extension_of_mime(const std::string& mime);
/// "texture PATH of material 'NAME' is missing: its colour is drawn instead".
std::string missing_texture_warning(const std::string& path, const std::string& material);
/// The same for a material's base-colour texture.
std::string missing_texture_warning(const Material& material);

/// True when `path` is a regular file (not a directory or a device).
bool is_regular_file(const std::string& path);
/// Reads `path` when it is a regular file of at most `max_bytes`; false otherwise.
bool read_regular_file(const std::string& path, size_t max_bytes, std::string* bytes);

} // namespace detail
} // namespace lod
