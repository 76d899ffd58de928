// lodlab core, internal: one reader and one writer per mesh format; the registry in
// io/formats.cpp lists them (adding a format: a pair here and a row there).
#pragma once

#include "lodlab/io.h"

#include <string>

namespace lod {
namespace detail {

// Readers: the whole file in memory; `name` is used in errors. Throw InputError.
RawMesh parse_obj(const std::string& bytes, const std::string& name);
RawMesh parse_off(const std::string& bytes, const std::string& name);
RawMesh parse_ply(const std::string& bytes, const std::string& name);

// Writers: the file's bytes; `path` is used in errors. Throw InputError.
std::string encode_obj(const Mesh& mesh, const std::string& path);
std::string encode_off(const Mesh& mesh, const std::string& path);
std::string encode_ply(const Mesh& mesh, const std::string& path);

} // namespace detail
} // namespace lod
