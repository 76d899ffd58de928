// lodlab core: the mesh format registry. Every front end (lodlab, lodview's file browser, the
// help texts and the error messages) asks this table which formats there are.
//
// Every reader checks what it is given before it trusts it: header counts are compared with the
// bytes that are really there before anything is allocated, every index is range-checked and
// every coordinate must be finite. Errors are one line, "FILE: problem".
#include "io/formats.h"

namespace lod {

namespace {

struct FormatEntry {
    MeshFormat info;
    RawMesh (*parse)(std::string_view bytes, const std::string& name, const detail::ReadContext& context);
    std::vector<detail::OutputFile> (*encode)(const Mesh& mesh, const std::string& path);
    bool keeps_attributes; ///< false: the writer drops normals, UVs, colours and materials
};

const FormatEntry kFormats[] = {
    {{"obj", "Wavefront OBJ"}, detail::parse_obj, detail::encode_obj, true},
    {{"off", "Object File Format"}, detail::parse_off, detail::encode_off, false},
    {{"ply", "Stanford PLY (ASCII and binary)"}, detail::parse_ply, detail::encode_ply, true},
    {{"gltf", "glTF 2.0"}, detail::parse_gltf, detail::encode_gltf, true},
    {{"glb", "glTF 2.0 binary"}, detail::parse_gltf, detail::encode_gltf, true},
};

const FormatEntry* find_format(const std::string& extension) {
    for (const FormatEntry& f : kFormats)
        if (extension == f.info.extension) return &f;
    return nullptr;
}

} // namespace

const std::vector<MeshFormat>& mesh_formats() {
    static const std::vector<MeshFormat> formats = [] {
        std::vector<MeshFormat> v;
        for (const FormatEntry& f : kFormats)
            v.push_back(f.info);
        return v;
    }();
    return formats;
}

bool is_mesh_extension(const std::string& extension) { return find_format(extension) != nullptr; }

std::string mesh_extension_list(const char* last_separator) {
    std::string out;
    const size_t n = sizeof kFormats / sizeof kFormats[0];
    for (size_t i = 0; i < n; ++i) {
        if (i > 0) out += i + 1 == n ? last_separator : ", ";
        out += std::string(".") + kFormats[i].info.extension;
    }
    return out;
}

RawMesh parse_raw_mesh(const std::string& bytes, const std::string& format, const std::string& name) {
    const FormatEntry* f = find_format(format);
    if (!f) throw InputError(name, "unknown mesh format '" + format + "' (expected " + mesh_extension_list() + ")");
    return f->parse(bytes, name, detail::ReadContext{});
}

RawMesh read_raw_mesh(const std::string& path) {
    const FormatEntry* f = find_format(file_extension(path));
    if (!f) throw InputError(path, "unknown mesh format (expected " + mesh_extension_list() + ")");
    detail::ReadContext context;
    context.read_companions = true;
    detail::FileBuffer bytes(path);
    return f->parse(bytes.view(), path, context);
}

Mesh read_mesh(const std::string& path, FilterReport* report, const FilterOptions& options) {
    return filter_mesh(read_raw_mesh(path), path, report, options);
}

namespace detail {

void write_output_files(const std::vector<detail::OutputFile>& files, std::vector<std::string>* warnings) {
    for (const detail::OutputFile& file : files) {
        if (file.warning) {
            warnings->push_back(file.bytes);
            continue;
        }
        if (file.copy_from.empty()) {
            write_file_atomic(file.path, file.bytes);
            continue;
        }
        std::string bytes;
        if (file.copy_from == file.path) continue; // already there
        if (!detail::read_regular_file(file.copy_from, size_t(1) << 30, &bytes)) {
            warnings->push_back("texture " + file.copy_from + " cannot be read: not copied to " + file.path);
            continue;
        }
        write_file_atomic(file.path, bytes);
    }
}

} // namespace detail

std::vector<std::string> write_lod_chain(const std::string& path, const LodChain& chain) {
    std::string ext = file_extension(path);
    if (ext != "gltf" && ext != "glb")
        throw InputError(path, "a LOD chain in one file is glTF (MSFT_lod): give .gltf or .glb, or write one file "
                               "per level");
    if (chain.levels.empty()) throw InputError(path, "no level to write");
    if (!chain.screen_coverage.empty() && chain.screen_coverage.size() != chain.levels.size())
        throw InputError(path, "screen coverage needs one value per level");
    std::vector<const Mesh*> levels;
    for (const Mesh& m : chain.levels) {
        if (chain.shared_vertices &&
            (m.positions != chain.levels[0].positions || m.wedges.count() != chain.levels[0].wedges.count()))
            throw InputError(path, "levels said to share vertices do not");
        levels.push_back(&m);
    }
    std::vector<std::string> warnings;
    detail::write_output_files(detail::encode_gltf_lods(levels, chain.shared_vertices, chain.screen_coverage, path),
                               &warnings);
    return warnings;
}

std::vector<std::string> write_mesh(const std::string& path, const Mesh& mesh) {
    const FormatEntry* f = find_format(file_extension(path));
    if (!f) throw InputError(path, "unknown output format (expected " + mesh_extension_list() + ")");
    std::vector<std::string> warnings;
    if (!f->keeps_attributes && (mesh.has_attributes() || mesh.materials.size() > 1))
        warnings.push_back(std::string(".") + f->info.extension +
                           " holds positions only: the normals, texture coordinates, colours and materials are "
                           "not written");
    if (f->keeps_attributes && std::string(f->info.extension) == "ply" && !mesh.materials.empty())
        warnings.push_back(".ply holds no materials: the vertices' attributes are written, the materials and "
                           "textures are not");
    detail::write_output_files(f->encode(mesh, path), &warnings);
    return warnings;
}

} // namespace lod
