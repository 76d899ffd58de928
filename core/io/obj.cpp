// lodlab core: the OBJ reader (through tinyobjloader) and writer.
#include "io/formats.h"
#include "io/text_scan.h"

#include <tiny_obj_loader.h>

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

// tinyobjloader's messages end in "\n" or "\n." and may hold several lines: one line here.
std::string one_line(std::string text) {
    for (char& c : text)
        if (c == '\n' || c == '\r') c = ' ';
    while (!text.empty() && (text.back() == ' ' || text.back() == '.'))
        text.pop_back();
    return text;
}

size_t count_occurrences(const std::string& text, const std::string& what) {
    size_t n = 0;
    for (size_t pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + what.size()))
        ++n;
    return n;
}

} // namespace

RawMesh parse_obj(const std::string& bytes, const std::string& name) {
    if (bytes.empty()) throw InputError(name, "empty file");
    require_text(bytes, 0, name); // tinyobjloader would read UTF-16 or binary garbage as "no data"
    tinyobj::ObjReaderConfig config;
    config.triangulate = false; // polygons stay polygons: every format is triangulated alike
    config.vertex_color = false;
    tinyobj::ObjReader reader;
    if (!reader.ParseFromString(bytes, "", config)) {
        std::string err = one_line(reader.Error());
        throw InputError(name, err.empty() ? "cannot parse OBJ" : err);
    }
    const tinyobj::attrib_t& attrib = reader.GetAttrib();
    RawMesh raw;
    const size_t vertex_count = attrib.vertices.size() / 3;
    raw.positions.resize(vertex_count * 3);
    for (size_t i = 0; i < vertex_count * 3; ++i) {
        check_finite(attrib.vertices[i], i / 3, name);
        raw.positions[i] = float(attrib.vertices[i]);
    }
    raw.line_count = count_occurrences(reader.Warning(), "Degenerated face found");
    raw.face_offsets.push_back(0);
    size_t face = 0;
    for (const tinyobj::shape_t& shape : reader.GetShapes()) {
        const tinyobj::mesh_t& mesh = shape.mesh;
        size_t corner_sum = 0;
        for (unsigned char n : mesh.num_face_vertices)
            corner_sum += n;
        if (corner_sum != mesh.indices.size())
            throw InputError(name, "a face has more than 255 corners, which tinyobjloader cannot represent "
                                   "(convert the file to OFF or PLY)");
        size_t corner = 0;
        for (unsigned char n : mesh.num_face_vertices) {
            for (unsigned k = 0; k < n; ++k) {
                int index = mesh.indices[corner + k].vertex_index; // 0-based, relative ones resolved
                if (index < 0)
                    throw InputError(name, "face " + std::to_string(face + 1) +
                                               " has a relative index that reaches before the first vertex");
                if (size_t(index) >= vertex_count)
                    throw InputError(name, "face " + std::to_string(face + 1) + " refers to vertex " +
                                               std::to_string(index + 1) + ", outside 1.." +
                                               std::to_string(vertex_count));
                raw.face_indices.push_back(uint32_t(index));
            }
            corner += n;
            if (raw.face_indices.size() > UINT32_MAX) throw InputError(name, "too many face corners");
            raw.face_offsets.push_back(uint32_t(raw.face_indices.size()));
            ++face;
        }
        raw.line_count += shape.lines.num_line_vertices.size();
        raw.point_count += shape.points.indices.size();
    }
    return raw;
}

std::string encode_obj(const Mesh& mesh, const std::string& /*path*/) {
    std::string out;
    char buf[128];
    size_t nv = mesh.vertex_count(), nt = mesh.triangle_count();
    out += "# written by lodlab\n";
    for (size_t i = 0; i < nv; ++i) {
        int n = std::snprintf(buf, sizeof buf, "v %.9g %.9g %.9g\n", mesh.positions[3 * i], mesh.positions[3 * i + 1],
                              mesh.positions[3 * i + 2]);
        out.append(buf, size_t(n));
    }
    for (size_t t = 0; t < nt; ++t) {
        int n = std::snprintf(buf, sizeof buf, "f %u %u %u\n", mesh.indices[3 * t] + 1, mesh.indices[3 * t + 1] + 1,
                              mesh.indices[3 * t + 2] + 1);
        out.append(buf, size_t(n));
    }
    return out;
}

} // namespace detail
} // namespace lod
