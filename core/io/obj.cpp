// lodlab core: the OBJ reader (through tinyobjloader) and writer.
#include "io/formats.h"
#include "io/text_scan.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <sstream>

namespace lod {
namespace detail {

namespace {

// ===========================================================================================
// OBJ, through tinyobjloader (Debian's libtinyobjloader-dev, 2.0 rc10)
//
// tinyobjloader parses; this wrapper holds lodlab's promises on what it returns. What the
// library accepts silently is caught here, after parsing or from its warning text:
//   - coordinates must be finite (its own number parser turns 1e999 into inf);
//   - every corner index must name a vertex (it resolves relative indices but never checks the
//     range, and only warns once, with the last line of the file);
//   - faces with fewer than 3 corners are dropped with a "Degenerated face" warning: counted
//     here as noise (paper §3), like `l` and `p` elements;
//   - it stores each face's corner count in an unsigned char, so a face of more than 255
//     corners would come back with its count modulo 256: the counts no longer add up to the
//     corners, and the file is refused rather than read wrong.
// What it cannot tell us at all (docs/formats.md, OBJ): a coordinate it
// cannot parse (`nan`, `abc`) or one that is missing (`v 1 2`) becomes 0, and an index beyond
// the range of int wraps inside its atoi() before we see it.
// ===========================================================================================

size_t count_occurrences(const std::string& text, const std::string& what) {
    size_t n = 0;
    for (size_t pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + what.size()))
        ++n;
    return n;
}

} // namespace

namespace {

// A path as written in an OBJ or MTL file, resolved against the directory of that file.
// Windows exporters (MilkShape: "map_Kd .\wal67ar_small.jpg") write backslashes.
std::string resolve_path(std::string written, const std::string& directory) {
    for (char& c : written)
        if (c == '\\') c = '/';
    while (written.compare(0, 2, "./") == 0)
        written.erase(0, 2);
    if (written.empty() || written[0] == '/') return written;
    return directory + written;
}

// What the reader needs to know before tinyobjloader runs: the `mtllib` files, the `usemtl`
// names, and whether any `v` line carries a colour (x y z r g b), which tinyobjloader cannot say.
struct ObjPrescan {
    std::vector<std::string> mtllibs;
    std::vector<std::string> usemtl;
    bool vertex_colors = false;
};

ObjPrescan prescan(const std::string& bytes) {
    ObjPrescan out;
    size_t pos = 0;
    while (pos < bytes.size()) {
        size_t end = bytes.find_first_of("\r\n", pos);
        if (end == std::string::npos) end = bytes.size();
        std::string_view line(bytes.data() + pos, end - pos);
        pos = end + 1;
        while (!line.empty() && (line.front() == ' ' || line.front() == '\t'))
            line.remove_prefix(1);
        auto rest = [&](size_t n) {
            std::string r(line.substr(n));
            size_t hash = r.find('#');
            if (hash != std::string::npos) r.erase(hash);
            while (!r.empty() && std::isspace((unsigned char)r.front()))
                r.erase(0, 1);
            while (!r.empty() && std::isspace((unsigned char)r.back()))
                r.pop_back();
            return r;
        };
        if (line.compare(0, 7, "mtllib ") == 0 || line.compare(0, 7, "mtllib\t") == 0) {
            std::string r = rest(7);
            if (!r.empty()) out.mtllibs.push_back(r);
        } else if (line.compare(0, 7, "usemtl ") == 0 || line.compare(0, 7, "usemtl\t") == 0) {
            std::string r = rest(7);
            if (std::find(out.usemtl.begin(), out.usemtl.end(), r) == out.usemtl.end()) out.usemtl.push_back(r);
        } else if (!out.vertex_colors && line.size() > 2 && line[0] == 'v' && (line[1] == ' ' || line[1] == '\t')) {
            std::string r = rest(2);
            std::istringstream ss(r);
            std::string tok;
            int n = 0;
            while (ss >> tok)
                ++n;
            out.vertex_colors = n >= 6;
        }
    }
    return out;
}

// The text of the MTL files the OBJ names, read from beside it; names used by `usemtl` that no
// file defines get a plain entry, so each group still becomes its own primitive.
std::string load_mtl(const ObjPrescan& pre, const std::string& name, const ReadContext& context,
                     std::vector<std::string>* warnings, std::string* mtl_directory) {
    std::string text;
    std::string dir = directory_of(name);
    *mtl_directory = dir;
    for (const std::string& lib : pre.mtllibs) {
        std::string path = resolve_path(lib, dir);
        if (!context.read_companions) continue;
        std::string bytes;
        if (!read_regular_file(path, size_t(64) << 20, &bytes)) {
            warnings->push_back("material library " + path + " cannot be read: its materials are drawn white");
            continue;
        }
        *mtl_directory = directory_of(path);
        text += bytes;
        text += "\n";
    }
    for (const std::string& m : pre.usemtl) {
        // tinyobjloader's MTL parser takes the rest of the line as the name
        bool defined = false;
        size_t p = 0;
        while ((p = text.find("newmtl", p)) != std::string::npos) {
            size_t e = text.find_first_of("\r\n", p);
            std::string line = text.substr(p + 6, e == std::string::npos ? std::string::npos : e - p - 6);
            while (!line.empty() && std::isspace((unsigned char)line.front()))
                line.erase(0, 1);
            while (!line.empty() && std::isspace((unsigned char)line.back()))
                line.pop_back();
            if (line == m) {
                defined = true;
                break;
            }
            p += 6;
        }
        if (!defined) text += "newmtl " + m + "\nKd 1 1 1\n"; // white, as a material the file lacks is drawn
    }
    return text;
}

// A read-only stream buffer over bytes that outlive it (no copy).
class ViewBuffer : public std::streambuf {
public:
    explicit ViewBuffer(const std::string& bytes) {
        char* p = const_cast<char*>(bytes.data()); // never written: a get area only
        setg(p, p, p + bytes.size());
    }
};

} // namespace

RawMesh parse_obj(const std::string& bytes, const std::string& name, const ReadContext& context) {
    if (bytes.empty()) throw InputError(name, "empty file");
    require_text(bytes, 0, name); // tinyobjloader would read UTF-16 or binary garbage as "no data"
    ObjPrescan pre = prescan(bytes);
    RawMesh raw;
    std::string mtl_directory;
    std::string mtl = load_mtl(pre, name, context, &raw.warnings, &mtl_directory);
    // tinyobjloader's ParseFromString copies the file into a string buffer first; reading the
    // bytes in place saves a copy of the whole file (the largest single block at that moment).
    ViewBuffer obj_buf(bytes);
    std::istream obj_in(&obj_buf);
    std::stringbuf mtl_buf(mtl);
    std::istream mtl_in(&mtl_buf);
    tinyobj::MaterialStreamReader mtl_reader(mtl_in);
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warning, error;
    // polygons stay polygons (triangulate off): every format is triangulated alike
    if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warning, &error, &obj_in, &mtl_reader, false,
                          pre.vertex_colors)) {
        std::string err = one_line(error);
        throw InputError(name, err.empty() ? "cannot parse OBJ" : err);
    }
    const size_t vertex_count = attrib.vertices.size() / 3;
    raw.positions.resize(vertex_count * 3);
    for (size_t i = 0; i < vertex_count * 3; ++i) {
        check_finite(attrib.vertices[i], i / 3, name);
        raw.positions[i] = float(attrib.vertices[i]);
    }
    const size_t normal_count = attrib.normals.size() / 3, uv_count = attrib.texcoords.size() / 2;
    for (size_t i = 0; i < normal_count * 3; ++i)
        if (!std::isfinite(attrib.normals[i]))
            throw InputError(name, "normal " + std::to_string(i / 3 + 1) + " is not finite");
    for (size_t i = 0; i < uv_count * 2; ++i)
        if (!std::isfinite(attrib.texcoords[i]))
            throw InputError(name, "texture coordinate " + std::to_string(i / 2 + 1) + " is not finite");
    raw.normals.assign(attrib.normals.begin(), attrib.normals.end());
    // lodlab keeps texture coordinates as glTF does (v = 0 at the image's first row); OBJ's v
    // runs up from the last row
    raw.uvs.resize(attrib.texcoords.size());
    for (size_t i = 0; i < attrib.texcoords.size(); ++i)
        raw.uvs[i] = i % 2 ? 1.0f - float(attrib.texcoords[i]) : float(attrib.texcoords[i]);
    bool colors = pre.vertex_colors && attrib.colors.size() == vertex_count * 3;
    if (colors) {
        raw.colors.resize(vertex_count * 4);
        for (size_t i = 0; i < vertex_count; ++i) {
            for (int k = 0; k < 3; ++k)
                raw.colors[4 * i + k] =
                    std::isfinite(attrib.colors[3 * i + k]) ? float(attrib.colors[3 * i + k]) : 1.0f;
            raw.colors[4 * i + 3] = 1.0f;
        }
    }
    bool use_materials = !pre.usemtl.empty() && !materials.empty();
    if (use_materials) {
        for (const tinyobj::material_t& m : materials) {
            Material out;
            out.name = m.name;
            for (int k = 0; k < 3; ++k)
                out.base_color[k] =
                    std::isfinite(m.diffuse[k]) ? std::max(0.0f, std::min(1.0f, float(m.diffuse[k]))) : 1.0f;
            out.base_color[3] = std::isfinite(m.dissolve) ? std::max(0.0f, std::min(1.0f, float(m.dissolve))) : 1.0f;
            if (out.base_color[3] < 1) out.alpha_mode = AlphaMode::Blend;
            if (!m.diffuse_texname.empty()) out.base_color_texture = resolve_path(m.diffuse_texname, mtl_directory);
            // MTL's PBR extension: `norm` a normal texture, `map_Ke` and `Ke` the emission
            if (!m.normal_texname.empty()) out.normal.path = resolve_path(m.normal_texname, mtl_directory);
            if (!m.emissive_texname.empty()) out.emissive.path = resolve_path(m.emissive_texname, mtl_directory);
            for (int k = 0; k < 3; ++k)
                out.emissive_factor[k] =
                    std::isfinite(m.emission[k]) ? std::max(0.0f, std::min(1.0f, float(m.emission[k]))) : 0.0f;
            raw.materials.push_back(out);
        }
    }
    raw.line_count = count_occurrences(warning, "Degenerated face found");
    bool any_normal = false, any_uv = false;
    std::vector<uint32_t> normal_idx, uv_idx;
    {
        size_t corners = 0, faces = 0;
        for (const tinyobj::shape_t& shape : shapes) {
            corners += shape.mesh.indices.size();
            faces += shape.mesh.num_face_vertices.size();
        }
        raw.face_indices.reserve(corners);
        normal_idx.reserve(corners);
        uv_idx.reserve(corners);
        raw.face_offsets.reserve(faces + 1);
    }
    raw.face_offsets.push_back(0);
    size_t face = 0;
    for (const tinyobj::shape_t& shape : shapes) {
        const tinyobj::mesh_t& mesh = shape.mesh;
        size_t corner_sum = 0;
        for (unsigned char n : mesh.num_face_vertices)
            corner_sum += n;
        if (corner_sum != mesh.indices.size())
            throw InputError(name, "a face has more than 255 corners, which tinyobjloader cannot represent "
                                   "(convert the file to OFF or PLY)");
        size_t corner = 0;
        for (size_t fi = 0; fi < mesh.num_face_vertices.size(); ++fi) {
            unsigned char n = mesh.num_face_vertices[fi];
            for (unsigned k = 0; k < n; ++k) {
                const tinyobj::index_t& ix = mesh.indices[corner + k];
                int index = ix.vertex_index; // 0-based, relative ones resolved
                if (index < 0)
                    throw InputError(name, "face " + std::to_string(face + 1) +
                                               " has a relative index that reaches before the first vertex");
                if (size_t(index) >= vertex_count)
                    throw InputError(name, "face " + std::to_string(face + 1) + " refers to vertex " +
                                               std::to_string(index + 1) + ", outside 1.." +
                                               std::to_string(vertex_count));
                raw.face_indices.push_back(uint32_t(index));
                // tinyobjloader leaves -1 for a corner without vt / vn; one outside the pool is refused
                auto attribute = [&](int i, size_t count, const char* what, bool* any) -> uint32_t {
                    if (i < 0) return RawMesh::kNone;
                    if (size_t(i) >= count)
                        throw InputError(name, "face " + std::to_string(face + 1) + " refers to " + what + " " +
                                                   std::to_string(i + 1) + ", outside 1.." + std::to_string(count));
                    *any = true;
                    return uint32_t(i);
                };
                normal_idx.push_back(attribute(ix.normal_index, normal_count, "normal", &any_normal));
                uv_idx.push_back(attribute(ix.texcoord_index, uv_count, "texture coordinate", &any_uv));
            }
            corner += n;
            if (raw.face_indices.size() > UINT32_MAX) throw InputError(name, "too many face corners");
            raw.face_offsets.push_back(uint32_t(raw.face_indices.size()));
            if (use_materials) {
                int m = fi < mesh.material_ids.size() ? mesh.material_ids[fi] : -1;
                if (m < 0 || size_t(m) >= raw.materials.size()) {
                    // faces before the first usemtl: a default material of their own
                    auto it = std::find_if(raw.materials.begin(), raw.materials.end(),
                                           [](const Material& x) { return x.name == "lodlab_default"; });
                    if (it == raw.materials.end()) {
                        raw.materials.emplace_back();
                        raw.materials.back().name = "lodlab_default";
                        it = raw.materials.end() - 1;
                    }
                    m = int(it - raw.materials.begin());
                }
                raw.face_materials.push_back(uint32_t(m));
            }
            ++face;
        }
        raw.line_count += shape.lines.num_line_vertices.size();
        raw.point_count += shape.points.indices.size();
    }
    if (use_materials) {
        // tinyobjloader adds a nameless entry when it reads the library text more than once (one
        // per mtllib line): drop nameless materials no face uses, and renumber
        std::vector<uint8_t> used(raw.materials.size(), 0);
        for (uint32_t m : raw.face_materials)
            used[m] = 1;
        std::vector<uint32_t> renumber(raw.materials.size());
        std::vector<Material> kept;
        for (size_t i = 0; i < raw.materials.size(); ++i) {
            renumber[i] = uint32_t(kept.size());
            if (used[i] || !raw.materials[i].name.empty()) kept.push_back(raw.materials[i]);
        }
        for (uint32_t& m : raw.face_materials)
            m = renumber[m];
        raw.materials = std::move(kept);
    }
    if (any_normal) raw.face_normal_indices = std::move(normal_idx);
    if (any_uv) raw.face_uv_indices = std::move(uv_idx);
    if (colors) raw.face_color_indices = raw.face_indices;
    if (!any_normal) raw.normals.clear();
    if (!any_uv) raw.uvs.clear();
    if (use_materials && context.read_companions)
        for (const Material& m : raw.materials) {
            if (!m.base_color_texture.empty() && !is_regular_file(m.base_color_texture))
                raw.warnings.push_back(missing_texture_warning(m));
            for (const MaterialTexture* t : {&m.normal, &m.emissive})
                if (!t->path.empty() && !is_regular_file(t->path))
                    raw.warnings.push_back(missing_texture_warning(t->path, m.name));
        }
    return raw;
}

namespace {

void append_format(std::string& out, const char* format, ...) __attribute__((format(printf, 2, 3)));
void append_format(std::string& out, const char* format, ...) {
    char buf[256];
    va_list args;
    va_start(args, format);
    int n = std::vsnprintf(buf, sizeof buf, format, args);
    va_end(args);
    if (n > 0) out.append(buf, size_t(std::min(n, int(sizeof buf) - 1)));
}

} // namespace

std::vector<OutputFile> encode_obj(const Mesh& mesh, const std::string& path) {
    std::vector<OutputFile> files;
    std::string out;
    size_t nv = mesh.vertex_count(), nt = mesh.triangle_count();
    const Wedges& w = mesh.wedges;
    const bool wedges = mesh.has_attributes();
    const bool has_uv = wedges && !w.uv.empty(), has_n = wedges && !w.normal.empty();
    const bool has_c = wedges && !w.color.empty(), has_m = wedges && !mesh.materials.empty();
    out += "# written by lodlab\n";
    if (has_m) {
        // the materials beside the OBJ, their textures copied next to it
        std::string mtl_name = file_stem(path) + ".mtl";
        std::string dir = directory_of(path);
        std::string mtl = "# written by lodlab\n";
        TextureNames names;
        for (const Material& m : mesh.materials) {
            mtl += "\nnewmtl " + m.name + "\n";
            append_format(mtl, "Kd %.6g %.6g %.6g\n", m.base_color[0], m.base_color[1], m.base_color[2]);
            // MTL's d is a blended opacity; an opaque material's alpha is ignored (glTF) and not written
            if (m.base_color[3] < 1 && m.alpha_mode != AlphaMode::Opaque)
                append_format(mtl, "d %.6g\n", m.base_color[3]);
            if (m.emissive_factor[0] != 0 || m.emissive_factor[1] != 0 || m.emissive_factor[2] != 0)
                append_format(mtl, "Ke %.6g %.6g %.6g\n", m.emissive_factor[0], m.emissive_factor[1],
                              m.emissive_factor[2]);
            // a texture: the file copied beside the MTL, or an image embedded in the input (a
            // .glb's) as a file of its own
            auto map = [&](const char* key, const std::string& source, const std::string& bytes,
                           const std::string& mime) {
                bool fresh = false;
                if (!source.empty()) {
                    std::string image = names.for_file(source, &fresh);
                    mtl += std::string(key) + " " + image + "\n";
                    if (fresh) {
                        OutputFile copy;
                        copy.path = dir + image;
                        copy.copy_from = source;
                        files.push_back(copy);
                    }
                } else if (!bytes.empty()) {
                    std::string image = names.for_bytes(bytes, file_stem(path), extension_of_mime(mime), &fresh);
                    mtl += std::string(key) + " " + image + "\n";
                    if (fresh) files.push_back({dir + image, bytes, ""});
                }
            };
            map("map_Kd", m.base_color_texture, m.base_color_image, m.base_color_image_mime);
            map("norm", m.normal.path, m.normal.image, m.normal.mime);
            map("map_Ke", m.emissive.path, m.emissive.image, m.emissive.mime);
        }
        files.push_back({dir + mtl_name, mtl, ""});
        out += "mtllib " + mtl_name + "\n";
    }
    // a vertex colour is per position in OBJ: the first wedge's colour of each vertex
    std::vector<uint32_t> first_wedge;
    if (has_c) {
        first_wedge.assign(nv, UINT32_MAX);
        for (size_t i = w.count(); i-- > 0;)
            first_wedge[w.vertex[i]] = uint32_t(i);
    }
    for (size_t i = 0; i < nv; ++i) {
        if (has_c && first_wedge[i] != UINT32_MAX) {
            const float* c = &w.color[4 * size_t(first_wedge[i])];
            append_format(out, "v %.9g %.9g %.9g %.6g %.6g %.6g\n", mesh.positions[3 * i], mesh.positions[3 * i + 1],
                          mesh.positions[3 * i + 2], c[0], c[1], c[2]);
        } else {
            append_format(out, "v %.9g %.9g %.9g\n", mesh.positions[3 * i], mesh.positions[3 * i + 1],
                          mesh.positions[3 * i + 2]);
        }
    }
    if (has_uv)
        for (size_t i = 0; i < w.count(); ++i)
            append_format(out, "vt %.9g %.9g\n", w.uv[2 * i], 1.0f - w.uv[2 * i + 1]); // OBJ's v runs up
    if (has_n)
        for (size_t i = 0; i < w.count(); ++i)
            append_format(out, "vn %.9g %.9g %.9g\n", w.normal[3 * i], w.normal[3 * i + 1], w.normal[3 * i + 2]);
    // triangles grouped by material, in the order of the materials
    std::vector<uint32_t> order(nt);
    for (size_t t = 0; t < nt; ++t)
        order[t] = uint32_t(t);
    if (has_m)
        std::stable_sort(order.begin(), order.end(),
                         [&](uint32_t a, uint32_t b) { return mesh.triangle_material(a) < mesh.triangle_material(b); });
    uint32_t current = UINT32_MAX;
    for (uint32_t t : order) {
        if (has_m && mesh.triangle_material(t) != current) {
            current = mesh.triangle_material(t);
            out += "usemtl " + mesh.materials[current].name + "\n";
        }
        out += "f";
        for (int c = 0; c < 3; ++c) {
            uint32_t v = mesh.indices[3 * size_t(t) + c] + 1;
            if (!wedges || (!has_uv && !has_n)) {
                append_format(out, " %u", v);
                continue;
            }
            uint32_t wi = w.corner[3 * size_t(t) + c] + 1;
            if (has_uv && has_n)
                append_format(out, " %u/%u/%u", v, wi, wi);
            else if (has_uv)
                append_format(out, " %u/%u", v, wi);
            else
                append_format(out, " %u//%u", v, wi);
        }
        out += "\n";
    }
    files.push_back({path, std::move(out), ""});
    return files;
}

} // namespace detail
} // namespace lod
