// lodlab core: the OBJ reader (through tinyobjloader) and writer.
#include "io/formats.h"
#include "io/text_scan.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <map>
#include <sstream>

namespace lod {
namespace detail {

// ===========================================================================================
// OBJ, through tinyobjloader (Debian's libtinyobjloader-dev, 2.0 rc10)
//
// tinyobjloader parses; this wrapper holds lodlab's promises on what it returns. The file is
// read through the library's callback interface (LoadObjWithCallback): each vertex, normal,
// texture coordinate, face and `usemtl` comes to us as it is parsed, with the face's indices
// as written. That skips the per-face records and shapes LoadObj builds (half its time on a
// large file), and it lets the wrapper check what LoadObj accepts silently:
//   - coordinates must be finite (its own number parser turns 1e999 into inf);
//   - every corner index must name a vertex, relative ones resolved against the vertices read so
//     far; index 0 is refused;
//   - faces with fewer than 3 corners, `l` and `p` elements are counted as noise (paper §3);
//   - a face keeps every corner it has (LoadObj stores the count in an unsigned char).
// The callback interface has no vertex colours, so a file whose `v` lines carry them (x y z r g
// b) is also read by LoadObj for its vertices and colours (the same number parser).
// What it cannot tell us at all (docs/formats.md, OBJ): a coordinate it cannot parse (`nan`,
// `abc`) or one that is missing (`v 1 2`) becomes 0, and an index beyond the range of int wraps
// inside its atoi() before we see it.
// ===========================================================================================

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

// A name after `usemtl` or `mtllib`: the rest of the line, without a comment or the white space
// around it.
std::string rest_of_line(std::string_view line) {
    size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    while (!line.empty() && is_space(line.front()))
        line.remove_prefix(1);
    while (!line.empty() && is_space(line.back()))
        line.remove_suffix(1);
    return std::string(line);
}

// What the reader needs to know before tinyobjloader runs: the `mtllib` files, the `usemtl`
// names, whether any `v` line carries a colour (x y z r g b), which the callback interface
// cannot give, and the `l` and `p` elements it skips.
struct ObjPrescan {
    std::vector<std::string> mtllibs;
    std::vector<std::string> usemtl;
    bool vertex_colors = false;
    size_t line_elements = 0;                                    // `l` lines
    size_t point_vertices = 0;                                   // the vertices `p` lines name
    size_t v_lines = 0, vn_lines = 0, vt_lines = 0, f_lines = 0; // for reserving
};

// The white-space separated tokens of a line up to a comment, counting at most `limit`.
size_t count_tokens(std::string_view line, size_t limit) {
    size_t n = 0, i = 0;
    while (i < line.size() && n < limit) {
        while (i < line.size() && is_space(line[i]))
            ++i;
        if (i >= line.size() || line[i] == '#') break;
        ++n;
        while (i < line.size() && !is_space(line[i]))
            ++i;
    }
    return n;
}

// Calls f(line, line number) for every line of the file, as tinyobjloader splits them ('\n',
// "\r\n" or a lone '\r' ends one), without its leading blanks; f returns false to stop.
template <typename F> void for_each_line(std::string_view bytes, F f) {
    const char* p = bytes.data();
    const char* end = p + bytes.size();
    size_t line_number = 0;
    while (p < end) {
        const char* eol = p;
        while (eol < end && *eol != '\n' && *eol != '\r')
            ++eol;
        std::string_view line(p, size_t(eol - p));
        p = eol < end && *eol == '\r' && eol + 1 < end && eol[1] == '\n' ? eol + 2 : eol + 1;
        while (!line.empty() && (line.front() == ' ' || line.front() == '\t'))
            line.remove_prefix(1);
        if (!f(line, ++line_number)) return;
    }
}

ObjPrescan prescan(std::string_view bytes) {
    ObjPrescan out;
    for_each_line(bytes, [&](std::string_view line, size_t) {
        if (line.size() < 2) return true;
        const char c = line[0];
        const bool spaced = line[1] == ' ' || line[1] == '\t';
        if (c == 'v' && spaced) {
            ++out.v_lines;
            // the first three tokens are the position; three more are a colour
            if (!out.vertex_colors) out.vertex_colors = count_tokens(line.substr(2), 6) >= 6;
        } else if (c == 'f' && spaced) {
            ++out.f_lines;
        } else if (c == 'v' && line[1] == 'n') {
            ++out.vn_lines;
        } else if (c == 'v' && line[1] == 't') {
            ++out.vt_lines;
        } else if (c == 'l' && spaced) {
            ++out.line_elements;
        } else if (c == 'p' && spaced) {
            out.point_vertices += count_tokens(line.substr(2), SIZE_MAX);
        } else if (c == 'm' && line.size() >= 7 && line.compare(0, 6, "mtllib") == 0 && is_space(line[6])) {
            std::string r = rest_of_line(line.substr(7));
            if (!r.empty()) out.mtllibs.push_back(r);
        } else if (c == 'u' && line.size() >= 7 && line.compare(0, 6, "usemtl") == 0 && is_space(line[6])) {
            std::string r = rest_of_line(line.substr(7));
            if (std::find(out.usemtl.begin(), out.usemtl.end(), r) == out.usemtl.end()) out.usemtl.push_back(r);
        }
        return true;
    });
    return out;
}

// The line of the file that holds face `face` (counted from 1 as the faces are, over every `f`
// line with at least one corner), for a message about it; 0 if there is none.
size_t line_of_face(std::string_view bytes, size_t face) {
    size_t found = 0, seen = 0;
    for_each_line(bytes, [&](std::string_view line, size_t number) {
        if (line.size() >= 2 && line[0] == 'f' && (line[1] == ' ' || line[1] == '\t') &&
            count_tokens(line.substr(2), 1) > 0 && ++seen == face)
            found = number;
        return found == 0;
    });
    return found;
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
    explicit ViewBuffer(std::string_view bytes) {
        char* p = const_cast<char*>(bytes.data()); // never written: a get area only
        setg(p, p, p + bytes.size());
    }
};

// What the callbacks gather. The first problem found is kept and reported after parsing (an
// exception thrown through the library's frames would be safe, but it is not ours to unwind).
struct ObjSink {
    RawMesh* raw = nullptr;
    bool positions = true; // false: LoadObj gives the positions (a file with vertex colours)
    size_t vertices = 0, normals = 0, uvs = 0;
    // per corner, only when the file has `vn` (`vt`) lines at all: a corner that names one in a
    // file without any is refused as it comes
    bool track_normals = true, track_uvs = true;
    std::vector<uint32_t> normal_idx, uv_idx;
    std::vector<int> face_material;
    const std::map<std::string, int>* material_ids = nullptr;
    int material = -1;
    size_t faces = 0, short_faces = 0;
    std::vector<size_t> short_at; // per face of fewer than 3 corners: the faces kept before it
    std::string problem;          // the first, and the face it is in
    size_t problem_face = 0;
};

void fail_once(ObjSink& s, size_t face, const std::string& problem) {
    if (!s.problem.empty()) return;
    s.problem = problem;
    s.problem_face = face;
}

void on_vertex(void* user, tinyobj::real_t x, tinyobj::real_t y, tinyobj::real_t z, tinyobj::real_t) {
    ObjSink& s = *static_cast<ObjSink*>(user);
    if (s.positions) {
        std::vector<float>& p = s.raw->positions;
        p.push_back(x);
        p.push_back(y);
        p.push_back(z);
    }
    ++s.vertices;
}

void on_normal(void* user, tinyobj::real_t x, tinyobj::real_t y, tinyobj::real_t z) {
    ObjSink& s = *static_cast<ObjSink*>(user);
    std::vector<float>& n = s.raw->normals;
    n.push_back(x);
    n.push_back(y);
    n.push_back(z);
    ++s.normals;
}

void on_uv(void* user, tinyobj::real_t u, tinyobj::real_t v, tinyobj::real_t) {
    ObjSink& s = *static_cast<ObjSink*>(user);
    // lodlab keeps texture coordinates as glTF does (v = 0 at the image's first row); OBJ's v
    // runs up from the last row
    s.raw->uvs.push_back(u);
    s.raw->uvs.push_back(1.0f - v);
    ++s.uvs;
}

void on_usemtl(void* user, const char* name, int) {
    ObjSink& s = *static_cast<ObjSink*>(user);
    auto it = s.material_ids->find(rest_of_line(name));
    s.material = it == s.material_ids->end() ? -1 : it->second;
}

void on_face(void* user, tinyobj::index_t* corners, int count) {
    ObjSink& s = *static_cast<ObjSink*>(user);
    if (count < 3) { // a point or an edge: noise
        ++s.short_faces;
        s.short_at.push_back(s.faces);
        return;
    }
    RawMesh& raw = *s.raw;
    const size_t face = s.faces + s.short_faces + 1; // as numbered in the file
    for (int k = 0; k < count; ++k) {
        const tinyobj::index_t& ix = corners[k];
        // OBJ counts from 1; a negative index counts back from the last one read so far
        long long v = ix.vertex_index;
        if (v == 0) {
            fail_once(s, face, "face " + std::to_string(face) + " has vertex index 0 (OBJ counts from 1)");
            v = 1;
        }
        if (v < 0) {
            v += (long long)s.vertices;
            if (v < 0) {
                fail_once(s, face,
                          "face " + std::to_string(face) +
                              " has a relative index that reaches before the first vertex");
                v = 0;
            }
        } else {
            v -= 1; // against every vertex of the file, checked once all are read
        }
        raw.face_indices.push_back(uint32_t(std::min<long long>(v, UINT32_MAX)));
        // 0 for a corner without vt / vn; one outside the pool is refused
        auto attribute = [&](int i, size_t so_far, const char* what) -> uint32_t {
            if (i == 0) return RawMesh::kNone;
            long long a = i < 0 ? (long long)so_far + i : (long long)i - 1;
            if (a < 0) {
                fail_once(s, face,
                          "face " + std::to_string(face) + " has a relative " + what +
                              " index that reaches before the first one");
                return RawMesh::kNone;
            }
            return uint32_t(std::min<long long>(a, UINT32_MAX - 1));
        };
        auto untracked = [&](int i, const char* what) {
            if (i != 0)
                fail_once(s, face,
                          "face " + std::to_string(face) + " refers to " + what + " " + std::to_string(i) +
                              ", but the file has none");
        };
        if (s.track_normals)
            s.normal_idx.push_back(attribute(ix.normal_index, s.normals, "normal"));
        else
            untracked(ix.normal_index, "normal");
        if (s.track_uvs)
            s.uv_idx.push_back(attribute(ix.texcoord_index, s.uvs, "texture coordinate"));
        else
            untracked(ix.texcoord_index, "texture coordinate");
    }
    if (raw.face_indices.size() > UINT32_MAX) fail_once(s, face, "too many face corners");
    raw.face_offsets.push_back(uint32_t(std::min<size_t>(raw.face_indices.size(), UINT32_MAX)));
    s.face_material.push_back(s.material);
    ++s.faces;
}

} // namespace

RawMesh parse_obj(std::string_view bytes, const std::string& name, const ReadContext& context) {
    if (bytes.empty()) throw InputError(name, "empty file");
    require_text(bytes, 0, name); // tinyobjloader would read UTF-16 or binary garbage as "no data"
    ObjPrescan pre = prescan(bytes);
    RawMesh raw;
    std::string mtl_directory;
    std::string mtl = load_mtl(pre, name, context, &raw.warnings, &mtl_directory);
    // The materials, read once from the libraries' text (and the plain entries for names no
    // library defines); `usemtl` names are looked up here, not by the library.
    std::map<std::string, int> material_ids;
    std::vector<tinyobj::material_t> materials;
    if (!mtl.empty()) {
        std::stringbuf mtl_buf(mtl);
        std::istream mtl_in(&mtl_buf);
        std::string mtl_warning, mtl_error;
        tinyobj::LoadMtl(&material_ids, &materials, &mtl_in, &mtl_warning, &mtl_error);
    }
    ObjSink sink;
    sink.raw = &raw;
    sink.material_ids = &material_ids;
    // triangles are the common case; a polygon grows the corner arrays as it must
    if (!pre.vertex_colors) raw.positions.reserve(3 * pre.v_lines);
    raw.normals.reserve(3 * pre.vn_lines);
    raw.uvs.reserve(2 * pre.vt_lines);
    raw.face_offsets.reserve(pre.f_lines + 1);
    raw.face_indices.reserve(3 * pre.f_lines);
    sink.track_normals = pre.vn_lines > 0;
    sink.track_uvs = pre.vt_lines > 0;
    if (sink.track_normals) sink.normal_idx.reserve(3 * pre.f_lines);
    if (sink.track_uvs) sink.uv_idx.reserve(3 * pre.f_lines);
    sink.face_material.reserve(pre.f_lines);
    raw.face_offsets.push_back(0);
    std::vector<float> colors; // x y z r g b files: from LoadObj
    if (pre.vertex_colors) {
        ViewBuffer buf(bytes);
        std::istream in(&buf);
        tinyobj::attrib_t attrib;
        std::vector<tinyobj::shape_t> shapes;
        std::vector<tinyobj::material_t> unused;
        std::string warning, error;
        if (!tinyobj::LoadObj(&attrib, &shapes, &unused, &warning, &error, &in, nullptr, false, true)) {
            std::string err = one_line(error);
            throw InputError(name, err.empty() ? "cannot parse OBJ" : err);
        }
        raw.positions.assign(attrib.vertices.begin(), attrib.vertices.end());
        colors.assign(attrib.colors.begin(), attrib.colors.end());
        sink.positions = false;
    }
    {
        // tinyobjloader's ParseFromString copies the file into a string buffer first; reading the
        // bytes in place saves a copy of the whole file (the largest single block at that moment).
        ViewBuffer obj_buf(bytes);
        std::istream obj_in(&obj_buf);
        tinyobj::callback_t callbacks;
        callbacks.vertex_cb = on_vertex;
        callbacks.normal_cb = on_normal;
        callbacks.texcoord_cb = on_uv;
        callbacks.index_cb = on_face;
        callbacks.usemtl_cb = on_usemtl;
        std::string warning, error;
        if (!tinyobj::LoadObjWithCallback(obj_in, callbacks, &sink, nullptr, &warning, &error)) {
            std::string err = one_line(error);
            throw InputError(name, err.empty() ? "cannot parse OBJ" : err);
        }
    }
    // a face's problem names its line too (the library gives no line for what it accepts)
    auto face_error = [&](size_t face, const std::string& problem) {
        size_t line = line_of_face(bytes, face);
        return InputError(name, line > 0 ? "line " + std::to_string(line) + ": " + problem : problem);
    };
    if (!sink.problem.empty()) throw face_error(sink.problem_face, sink.problem);
    const size_t vertex_count = raw.positions.size() / 3;
    if (vertex_count != sink.vertices) throw InputError(name, "cannot parse OBJ: the vertex counts disagree");
    for (size_t i = 0; i < vertex_count * 3; ++i)
        check_finite(raw.positions[i], i / 3, name);
    for (size_t i = 0; i < raw.normals.size(); ++i)
        if (!std::isfinite(raw.normals[i]))
            throw InputError(name, "normal " + std::to_string(i / 3 + 1) + " is not finite");
    for (size_t i = 0; i < raw.uvs.size(); ++i)
        if (!std::isfinite(raw.uvs[i]))
            throw InputError(name, "texture coordinate " + std::to_string(i / 2 + 1) + " is not finite");
    // indices against what the whole file defines (a face may name a vertex written after it)
    {
        size_t corner = 0, shorter = 0;
        for (size_t f = 0; f + 1 < raw.face_offsets.size(); ++f) {
            while (shorter < sink.short_at.size() && sink.short_at[shorter] <= f)
                ++shorter;
            const size_t face = f + 1 + shorter; // as numbered in the file
            for (; corner < raw.face_offsets[f + 1]; ++corner) {
                if (raw.face_indices[corner] >= vertex_count)
                    throw face_error(face, "face " + std::to_string(face) + " refers to vertex " +
                                               std::to_string(uint64_t(raw.face_indices[corner]) + 1) +
                                               ", outside 1.." + std::to_string(vertex_count));
                auto check = [&](uint32_t i, size_t count, const char* what) {
                    if (i != RawMesh::kNone && i >= count)
                        throw face_error(face, "face " + std::to_string(face) + " refers to " + what + " " +
                                                   std::to_string(uint64_t(i) + 1) + ", outside 1.." +
                                                   std::to_string(count));
                };
                if (sink.track_normals) check(sink.normal_idx[corner], sink.normals, "normal");
                if (sink.track_uvs) check(sink.uv_idx[corner], sink.uvs, "texture coordinate");
            }
        }
    }
    bool colored = pre.vertex_colors && colors.size() == vertex_count * 3;
    if (colored) {
        raw.colors.resize(vertex_count * 4);
        for (size_t i = 0; i < vertex_count; ++i) {
            for (int k = 0; k < 3; ++k)
                raw.colors[4 * i + k] = std::isfinite(colors[3 * i + k]) ? float(colors[3 * i + k]) : 1.0f;
            raw.colors[4 * i + 3] = 1.0f;
        }
    }
    // groups by material where the file names a library (a `usemtl` alone names nothing to draw)
    bool use_materials = !pre.usemtl.empty() && !pre.mtllibs.empty() && !materials.empty();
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
        raw.face_materials.reserve(sink.face_material.size());
        uint32_t fallback = UINT32_MAX;
        for (int m : sink.face_material) {
            if (m < 0 || size_t(m) >= materials.size()) {
                // faces before the first usemtl: a default material of their own
                if (fallback == UINT32_MAX) {
                    fallback = uint32_t(raw.materials.size());
                    raw.materials.emplace_back();
                    raw.materials.back().name = "lodlab_default";
                }
                m = int(fallback);
            }
            raw.face_materials.push_back(uint32_t(m));
        }
        // a nameless material no face uses (an MTL's entries before its first newmtl) is dropped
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
    raw.line_count = sink.short_faces + pre.line_elements;
    raw.point_count = pre.point_vertices;
    const bool any_normal =
        std::any_of(sink.normal_idx.begin(), sink.normal_idx.end(), [](uint32_t i) { return i != RawMesh::kNone; });
    const bool any_uv =
        std::any_of(sink.uv_idx.begin(), sink.uv_idx.end(), [](uint32_t i) { return i != RawMesh::kNone; });
    if (any_normal) raw.face_normal_indices = std::move(sink.normal_idx);
    if (any_uv) raw.face_uv_indices = std::move(sink.uv_idx);
    if (colored) raw.face_color_indices = raw.face_indices;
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
