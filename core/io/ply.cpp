// lodlab core: the PLY reader (ASCII, binary little and big endian, faces and triangle strips) and writer.
#include "io/formats.h"
#include "io/text_scan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace lod {
namespace detail {

namespace {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64, Invalid };

// A vertex property that is an attribute: 0-2 the normal, 3-4 the texture coordinate, 5-8 the
// colour; -1 for anything else (x, y, z, and what lodlab does not read, like a scan's confidence).
int attribute_slot(const std::string& n) {
    if (n == "nx") return 0;
    if (n == "ny") return 1;
    if (n == "nz") return 2;
    if (n == "u" || n == "s" || n == "texture_u" || n == "texture_s") return 3;
    if (n == "v" || n == "t" || n == "texture_v" || n == "texture_t") return 4;
    if (n == "red" || n == "r") return 5;
    if (n == "green" || n == "g") return 6;
    if (n == "blue" || n == "b") return 7;
    if (n == "alpha" || n == "a") return 8;
    return -1;
}

PlyType ply_type(std::string_view t) {
    if (t == "char" || t == "int8") return PlyType::Int8;
    if (t == "uchar" || t == "uint8") return PlyType::UInt8;
    if (t == "short" || t == "int16") return PlyType::Int16;
    if (t == "ushort" || t == "uint16") return PlyType::UInt16;
    if (t == "int" || t == "int32") return PlyType::Int32;
    if (t == "uint" || t == "uint32") return PlyType::UInt32;
    if (t == "float" || t == "float32") return PlyType::Float32;
    if (t == "double" || t == "float64") return PlyType::Float64;
    return PlyType::Invalid;
}

size_t ply_size(PlyType t) {
    switch (t) {
    case PlyType::Int8:
    case PlyType::UInt8:
        return 1;
    case PlyType::Int16:
    case PlyType::UInt16:
        return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32:
        return 4;
    case PlyType::Float64:
        return 8;
    default:
        return 0;
    }
}

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::Invalid;       // value type (or list item type)
    PlyType count_type = PlyType::Invalid; // list length type; Invalid when not a list
    bool is_list() const { return count_type != PlyType::Invalid; }
};

struct PlyElement {
    std::string name;
    unsigned long long count = 0;
    std::vector<PlyProperty> properties;
};

class BinaryCursor {
public:
    BinaryCursor(std::string_view s, size_t pos, bool big_endian, const std::string& name)
        : s_(s), pos_(pos), big_(big_endian), name_(name) {}

    double read(PlyType t) {
        size_t n = ply_size(t);
        if (pos_ + n > s_.size()) throw InputError(name_, "truncated binary PLY data");
        unsigned char b[8];
        std::memcpy(b, s_.data() + pos_, n);
        pos_ += n;
        if (big_) std::reverse(b, b + n);
        switch (t) {
        case PlyType::Int8: {
            int8_t v;
            std::memcpy(&v, b, 1);
            return v;
        }
        case PlyType::UInt8:
            return b[0];
        case PlyType::Int16: {
            int16_t v;
            std::memcpy(&v, b, 2);
            return v;
        }
        case PlyType::UInt16: {
            uint16_t v;
            std::memcpy(&v, b, 2);
            return v;
        }
        case PlyType::Int32: {
            int32_t v;
            std::memcpy(&v, b, 4);
            return v;
        }
        case PlyType::UInt32: {
            uint32_t v;
            std::memcpy(&v, b, 4);
            return v;
        }
        case PlyType::Float32: {
            float v;
            std::memcpy(&v, b, 4);
            return v;
        }
        case PlyType::Float64: {
            double v;
            std::memcpy(&v, b, 8);
            return v;
        }
        default:
            return 0;
        }
    }
    size_t remaining() const { return s_.size() - pos_; }

private:
    std::string_view s_;
    size_t pos_;
    bool big_;
    const std::string& name_;
};

// One strip (s0 s1 s2 ... with -1 restarts) as triangles (s_k, s_k+1, s_k+2), every other one
// reversed so that the whole strip keeps the winding of its first triangle. The triangles with
// a repeated index that strips use to turn corners are kept here: the noise filter drops them
// and counts them as degenerate (paper §3).
void append_strip_triangles(const std::vector<double>& strip, size_t vertex_count, size_t& face_number,
                            const std::string& name, RawMesh& raw) {
    size_t run = 0; // indices since the last restart
    for (size_t k = 0; k < strip.size(); ++k) {
        double v = strip[k];
        if (v == -1) {
            run = 0;
            continue;
        }
        if (v != std::floor(v))
            throw InputError(name, "strip triangle " + std::to_string(face_number) + " has a non-integer index");
        check_index((long long)std::max(-2.0, std::min(v, 9e18)), vertex_count, face_number, name);
        if (++run < 3) continue;
        uint32_t a = uint32_t(strip[k - 2]), b = uint32_t(strip[k - 1]), c = uint32_t(v);
        if (run % 2 == 0) std::swap(a, b); // odd triangle of the run
        raw.face_indices.insert(raw.face_indices.end(), {a, b, c});
        if (raw.face_indices.size() > UINT32_MAX) throw InputError(name, "too many face corners");
        raw.face_offsets.push_back(uint32_t(raw.face_indices.size()));
        ++face_number;
    }
}

} // namespace

RawMesh parse_ply(std::string_view bytes, const std::string& name, const ReadContext& /*context*/) {
    if (bytes.empty()) throw InputError(name, "empty file");
    if (bytes.compare(0, 3, "ply") != 0) throw InputError(name, "not a PLY file (missing 'ply' magic)");
    // The header is text up to "end_header\n".
    size_t header_end = bytes.find("end_header");
    if (header_end == std::string::npos || header_end > (1u << 20))
        throw InputError(name, "truncated PLY header (no end_header)");
    size_t data_begin = header_end + 10;
    if (data_begin < bytes.size() && bytes[data_begin] == '\r') ++data_begin;
    if (data_begin < bytes.size() && bytes[data_begin] == '\n') ++data_begin;
    std::string header(bytes.substr(0, header_end));
    require_text(header, 0, name);

    std::vector<PlyElement> elements;
    std::vector<std::string> stray; // warnings: header lines skipped
    std::string format;
    TextScanner hs(header, 0, name);
    std::vector<std::string_view> tok;
    hs.next_line(tok); // "ply"
    while (hs.next_line(tok)) {
        if (tok[0] == "format") {
            if (tok.size() < 2) hs.fail("bad format line");
            format = std::string(tok[1]);
        } else if (tok[0] == "comment" || tok[0] == "obj_info") {
        } else if (tok[0] == "element") {
            long long c;
            if (tok.size() < 3 || !parse_int(tok[2], &c) || c < 0) hs.fail("bad element line");
            elements.push_back({std::string(tok[1]), (unsigned long long)c, {}});
        } else if (tok[0] == "property") {
            if (elements.empty()) hs.fail("property before any element");
            PlyProperty p;
            if (tok.size() >= 5 && tok[1] == "list") {
                p.count_type = ply_type(tok[2]);
                p.type = ply_type(tok[3]);
                p.name = std::string(tok[4]);
                if (p.count_type == PlyType::Invalid || p.type == PlyType::Invalid ||
                    p.count_type == PlyType::Float32 || p.count_type == PlyType::Float64)
                    hs.fail("bad list property types");
            } else if (tok.size() >= 3) {
                p.type = ply_type(tok[1]);
                p.name = std::string(tok[2]);
                if (p.type == PlyType::Invalid) hs.fail("unknown property type '" + std::string(tok[1]) + "'");
            } else {
                hs.fail("bad property line");
            }
            elements.back().properties.push_back(p);
        } else {
            // A line the PLY header does not define ("Created by ..." from some exporters): assimp
            // and MeshLab read past it, and so do we, saying so. The elements and properties, which
            // say how to read the data, stay strict.
            stray.push_back("PLY header line " + std::to_string(hs.line_number()) + " ('" + std::string(tok[0]) +
                            "...') is no PLY keyword: skipped");
        }
    }
    bool ascii = format == "ascii";
    bool big = format == "binary_big_endian";
    if (!ascii && !big && format != "binary_little_endian")
        throw InputError(name, "unsupported PLY format '" + format + "'");

    RawMesh raw;
    raw.warnings = std::move(stray);
    raw.face_offsets.push_back(0);
    size_t remaining = bytes.size() - std::min(bytes.size(), data_begin);
    size_t vertex_count = 0;
    bool have_vertices = false;
    bool has_normal = false, has_uv = false, has_color = false;
    for (const PlyElement& e : elements) {
        // Minimum bytes per element: 2 in ASCII ("0\n"), the fixed part in binary.
        size_t min_bytes = 0;
        for (const PlyProperty& p : e.properties)
            min_bytes += p.is_list() ? ply_size(p.count_type) : ply_size(p.type);
        if (ascii) min_bytes = e.properties.empty() ? 0 : 2;
        if (min_bytes > 0 && e.count > remaining / min_bytes + 1)
            throw InputError(name, "header announces " + std::to_string(e.count) + " " + e.name +
                                       " elements, more than the file can hold");
        if (e.name == "vertex") {
            int xyz[3] = {-1, -1, -1};
            for (size_t i = 0; i < e.properties.size(); ++i) {
                const PlyProperty& p = e.properties[i];
                if (p.is_list()) continue;
                if (p.name == "x") xyz[0] = int(i);
                if (p.name == "y") xyz[1] = int(i);
                if (p.name == "z") xyz[2] = int(i);
            }
            if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) throw InputError(name, "vertex element lacks x, y or z");
            vertex_count = size_t(e.count);
            have_vertices = true;
            raw.positions.resize(vertex_count * 3);
            for (const PlyProperty& p : e.properties) {
                if (p.is_list()) continue;
                int slot = attribute_slot(p.name);
                if (slot >= 0 && slot < 3) has_normal = true;
                if (slot >= 3 && slot < 5) has_uv = true;
                if (slot >= 5) has_color = true;
            }
            if (has_normal) raw.normals.assign(vertex_count * 3, 0.0f);
            if (has_uv) raw.uvs.assign(vertex_count * 2, 0.0f);
            if (has_color) raw.colors.assign(vertex_count * 4, 1.0f);
        }
    }
    if (!have_vertices) throw InputError(name, "no vertex element");

    // Reads one element's properties; calls `on_value(prop, value)` for scalars and
    // `on_list(prop, values)` for lists.
    std::vector<double> list_values;
    TextScanner ts(bytes, std::min(bytes.size(), data_begin), name);
    BinaryCursor bc(bytes, std::min(bytes.size(), data_begin), big, name);
    std::vector<std::string_view> line;
    size_t face_number = 0;
    for (const PlyElement& e : elements) {
        bool is_vertex = e.name == "vertex";
        // Stanford's scans (igea.ply, ...) store faces as `element tristrips` with one list of
        // strip indices per element and -1 as the strip restart.
        bool is_strips = e.name == "tristrips";
        bool is_face = e.name == "face" || is_strips;
        int face_prop = -1;
        if (is_face)
            for (size_t i = 0; i < e.properties.size(); ++i)
                if (e.properties[i].is_list() &&
                    (e.properties[i].name == "vertex_indices" || e.properties[i].name == "vertex_index"))
                    face_prop = int(i);
        for (unsigned long long r = 0; r < e.count; ++r) {
            size_t cursor = 0;
            if (ascii) {
                if (!ts.next_line(line))
                    throw InputError(name, "truncated: expected " + std::to_string(e.count) + " " + e.name +
                                               " elements, found " + std::to_string(r));
            }
            auto next_value = [&](PlyType t) -> double {
                if (!ascii) return bc.read(t);
                double v;
                if (cursor >= line.size()) ts.fail("too few values in " + e.name + " element");
                if (!parse_double(line[cursor], &v)) ts.fail("bad number '" + std::string(line[cursor]) + "'");
                ++cursor;
                return v;
            };
            for (size_t i = 0; i < e.properties.size(); ++i) {
                const PlyProperty& p = e.properties[i];
                if (p.is_list()) {
                    double n = next_value(p.count_type);
                    // a list can be no longer than the data left (strips run to millions of indices)
                    double most = ascii ? double(line.size() - cursor) : double(bc.remaining() / ply_size(p.type));
                    if (n < 0 || n != std::floor(n) || n > most)
                        throw InputError(name, "bad list length in " + e.name + " element " + std::to_string(r));
                    list_values.resize(size_t(n));
                    for (size_t k = 0; k < size_t(n); ++k)
                        list_values[k] = next_value(p.type);
                    if (is_strips && int(i) == face_prop) {
                        append_strip_triangles(list_values, vertex_count, face_number, name, raw);
                    } else if (is_face && int(i) == face_prop) {
                        for (double v : list_values) {
                            if (v != std::floor(v))
                                throw InputError(name,
                                                 "face " + std::to_string(face_number) + " has a non-integer index");
                            check_index((long long)std::max(-1.0, std::min(v, 9e18)), vertex_count, face_number, name);
                            raw.face_indices.push_back(uint32_t(v));
                        }
                        raw.face_offsets.push_back(uint32_t(raw.face_indices.size()));
                        ++face_number;
                    }
                } else {
                    double v = next_value(p.type);
                    if (is_vertex) {
                        int k = p.name == "x" ? 0 : p.name == "y" ? 1 : p.name == "z" ? 2 : -1;
                        if (k >= 0) {
                            check_finite(v, size_t(r), name);
                            raw.positions[size_t(r) * 3 + k] = float(v);
                        } else if (int slot = attribute_slot(p.name); slot >= 0) {
                            if (!std::isfinite(v)) v = slot >= 5 ? 1.0 : 0.0; // an attribute need not stop the file
                            if (slot < 3) {
                                raw.normals[size_t(r) * 3 + slot] = float(v);
                            } else if (slot < 5) {
                                // v runs up, as in OBJ; lodlab keeps glTF's (down from the first row)
                                raw.uvs[size_t(r) * 2 + slot - 3] = slot == 4 ? 1.0f - float(v) : float(v);
                            } else {
                                // integer colours are 0..255 (0..65535 for 16 bits), float ones 0..1
                                double scale = p.type == PlyType::UInt8 || p.type == PlyType::Int8     ? 1.0 / 255
                                               : p.type == PlyType::UInt16 || p.type == PlyType::Int16 ? 1.0 / 65535
                                                                                                       : 1.0;
                                raw.colors[size_t(r) * 4 + slot - 5] = float(std::max(0.0, std::min(1.0, v * scale)));
                            }
                        }
                    }
                }
            }
        }
    }
    if (has_normal) raw.face_normal_indices = raw.face_indices;
    if (has_uv) raw.face_uv_indices = raw.face_indices;
    if (has_color) raw.face_color_indices = raw.face_indices;
    return raw;
}

std::vector<OutputFile> encode_ply(const Mesh& mesh, const std::string& path) {
    static_assert(sizeof(float) == 4, "");
    const uint16_t probe = 1;
    if (*reinterpret_cast<const uint8_t*>(&probe) != 1)
        throw InputError(path, "big-endian host not supported for PLY output");
    std::string out;
    size_t nt = mesh.triangle_count();
    const Wedges& w = mesh.wedges;
    // PLY's attributes are per vertex: with attributes, a PLY vertex is a wedge, and a reader
    // that welds by position (lodlab's) gets the same surface back.
    const bool wedges = mesh.has_attributes() && (!w.normal.empty() || !w.uv.empty() || !w.color.empty());
    size_t nv = wedges ? w.count() : mesh.vertex_count();
    out += "ply\nformat binary_little_endian 1.0\ncomment written by lodlab\nelement vertex " + std::to_string(nv) +
           "\nproperty float x\nproperty float y\nproperty float z\n";
    if (wedges && !w.normal.empty()) out += "property float nx\nproperty float ny\nproperty float nz\n";
    if (wedges && !w.uv.empty()) out += "property float s\nproperty float t\n";
    if (wedges && !w.color.empty())
        out += "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n";
    out += "element face " + std::to_string(nt) + "\nproperty list uchar uint vertex_indices\nend_header\n";
    if (!wedges) {
        out.append(reinterpret_cast<const char*>(mesh.positions.data()), nv * 12);
    } else {
        for (size_t i = 0; i < nv; ++i) {
            out.append(reinterpret_cast<const char*>(&mesh.positions[3 * size_t(w.vertex[i])]), 12);
            if (!w.normal.empty()) out.append(reinterpret_cast<const char*>(&w.normal[3 * i]), 12);
            if (!w.uv.empty()) {
                const float st[2] = {w.uv[2 * i], 1.0f - w.uv[2 * i + 1]}; // PLY's t runs up
                out.append(reinterpret_cast<const char*>(st), 8);
            }
            if (!w.color.empty())
                for (int k = 0; k < 4; ++k)
                    out.push_back(char(uint8_t(std::lround(std::max(0.0f, std::min(1.0f, w.color[4 * i + k])) * 255))));
        }
    }
    const std::vector<uint32_t>& corners = wedges ? w.corner : mesh.indices;
    for (size_t t = 0; t < nt; ++t) {
        out.push_back(char(3));
        out.append(reinterpret_cast<const char*>(&corners[3 * t]), 12);
    }
    return {{path, std::move(out), ""}};
}

} // namespace detail
} // namespace lod
