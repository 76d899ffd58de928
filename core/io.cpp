// lodlab core: mesh readers (OBJ, OFF, PLY) and writers.
//
// Every reader checks what it is given before it trusts it: header counts are compared with
// the bytes that are really there before anything is allocated, every index is range-checked
// and every coordinate must be finite. Errors are one line, "FILE: problem".
#include "mesh.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace lod {

// ===========================================================================================
// Files
// ===========================================================================================

std::string file_extension(const std::string& path) {
    size_t slash = path.find_last_of("/\\");
    size_t dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot + 1);
    for (char& c : ext)
        c = char(std::tolower((unsigned char)c));
    return ext;
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw InputError(path, "read error");
    return ss.str();
}

void write_file_atomic(const std::string& path, const std::string& bytes) {
    std::string tmp = path + ".tmp." + std::to_string(::getpid());
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw InputError(path, std::string("cannot write: ") + std::strerror(errno));
    bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    ok = (std::fflush(f) == 0) && ok;
    ok = (std::fclose(f) == 0) && ok;
    if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
        int err = errno;
        std::remove(tmp.c_str());
        throw InputError(path, std::string("cannot write: ") + std::strerror(err));
    }
}

double bounding_box_diagonal(const float* positions, size_t vertex_count) {
    if (vertex_count == 0) return 0.0;
    double lo[3] = {positions[0], positions[1], positions[2]};
    double hi[3] = {lo[0], lo[1], lo[2]};
    for (size_t i = 1; i < vertex_count; ++i)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], double(positions[3 * i + k]));
            hi[k] = std::max(hi[k], double(positions[3 * i + k]));
        }
    double dx = hi[0] - lo[0], dy = hi[1] - lo[1], dz = hi[2] - lo[2];
    return std::sqrt(dx * dx + dy * dy + dz * dz);
}

std::vector<std::pair<uint32_t, uint32_t>> sorted_edges(const Mesh& mesh) {
    std::vector<std::pair<uint32_t, uint32_t>> edges;
    edges.reserve(mesh.indices.size());
    for (size_t t = 0; t < mesh.triangle_count(); ++t)
        for (int k = 0; k < 3; ++k) {
            uint32_t a = mesh.indices[3 * t + k], b = mesh.indices[3 * t + (k + 1) % 3];
            edges.emplace_back(std::min(a, b), std::max(a, b));
        }
    std::sort(edges.begin(), edges.end());
    return edges;
}

// ===========================================================================================
// Text scanning shared by OFF and ASCII PLY
// ===========================================================================================

namespace {

// Rejects data that is clearly not a text mesh (NUL bytes: binary garbage or UTF-16).
void require_text(const std::string& bytes, size_t begin, const std::string& name) {
    size_t n = std::min(bytes.size(), begin + (size_t(1) << 16));
    for (size_t i = begin; i < n; ++i)
        if (bytes[i] == '\0')
            throw InputError(name, "binary data where text was expected (UTF-16 or not a mesh file?)");
}

// Line-oriented scanner; '\n', '\r\n' and a lone '\r' all end a line; '#' starts a comment.
class TextScanner {
public:
    TextScanner(const std::string& bytes, size_t begin, const std::string& name)
        : s_(bytes), pos_(begin), name_(name) {}

    // Next line with at least one token, split into tokens. False at end of data.
    bool next_line(std::vector<std::string_view>& tokens) {
        while (pos_ < s_.size()) {
            size_t end = pos_;
            while (end < s_.size() && s_[end] != '\n' && s_[end] != '\r')
                ++end;
            std::string_view line(s_.data() + pos_, end - pos_);
            pos_ = end;
            if (pos_ < s_.size() && s_[pos_] == '\r') {
                ++pos_;
                if (pos_ < s_.size() && s_[pos_] == '\n') ++pos_; // CRLF
            } else if (pos_ < s_.size()) {
                ++pos_; // LF
            }
            ++line_number_;
            size_t hash = line.find('#');
            if (hash != std::string_view::npos) line = line.substr(0, hash);
            tokens.clear();
            size_t i = 0;
            while (i < line.size()) {
                while (i < line.size() && std::isspace((unsigned char)line[i]))
                    ++i;
                size_t j = i;
                while (j < line.size() && !std::isspace((unsigned char)line[j]))
                    ++j;
                if (j > i) tokens.emplace_back(line.data() + i, j - i);
                i = j;
            }
            if (!tokens.empty()) return true;
        }
        return false;
    }

    size_t line_number() const { return line_number_; }
    size_t remaining_bytes() const { return s_.size() - pos_; }
    [[noreturn]] void fail(const std::string& problem) const {
        throw InputError(name_, "line " + std::to_string(line_number_) + ": " + problem);
    }

private:
    const std::string& s_;
    size_t pos_;
    size_t line_number_ = 0;
    const std::string& name_;
};

bool parse_double(std::string_view t, double* out) {
    if (t.empty() || t.size() > 64) return false;
    char buf[65];
    std::memcpy(buf, t.data(), t.size());
    buf[t.size()] = 0;
    char* end = nullptr;
    errno = 0;
    double v = std::strtod(buf, &end);
    if (end != buf + t.size()) return false;
    *out = v;
    return true;
}

bool parse_int(std::string_view t, long long* out) {
    if (t.empty() || t.size() > 20) return false;
    char buf[21];
    std::memcpy(buf, t.data(), t.size());
    buf[t.size()] = 0;
    char* end = nullptr;
    errno = 0;
    long long v = std::strtoll(buf, &end, 10);
    if (end != buf + t.size() || errno == ERANGE) return false;
    *out = v;
    return true;
}

void check_finite(double v, size_t vertex, const std::string& name) {
    if (!std::isfinite(v) || std::fabs(v) > 3.0e38)
        throw InputError(name, "vertex " + std::to_string(vertex) + " has a non-finite coordinate");
}

void check_index(long long index, size_t vertex_count, size_t face, const std::string& name) {
    if (index < 0 || (unsigned long long)index >= vertex_count)
        throw InputError(name, "face " + std::to_string(face) + " has vertex index " + std::to_string(index) +
                                   " outside 0.." + std::to_string(vertex_count == 0 ? 0 : vertex_count - 1));
}

// ===========================================================================================
// OFF
// ===========================================================================================

RawMesh parse_off(const std::string& bytes, const std::string& name) {
    RawMesh raw;
    require_text(bytes, 0, name);
    TextScanner sc(bytes, 0, name);
    std::vector<std::string_view> tok;
    if (!sc.next_line(tok)) throw InputError(name, "empty file");
    std::string head(tok[0]);
    // OFF, COFF, NOFF, CNOFF, STOFF ...: optional prefixes, counts may follow on the same line.
    if (head.size() < 3 || head.compare(head.size() - 3, 3, "OFF") != 0)
        throw InputError(name, "not an OFF file (missing OFF header)");
    if (head.find('4') != std::string::npos || head.find("n") != std::string::npos)
        throw InputError(name, "unsupported OFF variant '" + head + "' (only 3D OFF is read)");
    size_t first = 1;
    if (tok.size() == 1) {
        if (!sc.next_line(tok)) throw InputError(name, "truncated: missing vertex/face counts");
        first = 0;
    }
    long long nv = 0, nf = 0;
    if (tok.size() < first + 2 || !parse_int(tok[first], &nv) || !parse_int(tok[first + 1], &nf) || nv < 0 || nf < 0)
        sc.fail("bad vertex/face counts");
    // Each vertex needs at least 6 bytes ("0 0 0\n"), each face at least 8 ("3 0 1 2\n").
    if ((unsigned long long)nv > sc.remaining_bytes() / 6 + 1 || (unsigned long long)nf > sc.remaining_bytes() / 8 + 1)
        throw InputError(name, "header announces " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                                   " faces, more than the file can hold");
    raw.positions.resize(size_t(nv) * 3);
    for (long long i = 0; i < nv; ++i) {
        if (!sc.next_line(tok))
            throw InputError(name,
                             "truncated: expected " + std::to_string(nv) + " vertices, found " + std::to_string(i));
        if (tok.size() < 3) sc.fail("vertex needs 3 coordinates");
        for (int k = 0; k < 3; ++k) {
            double v;
            if (!parse_double(tok[k], &v)) sc.fail("bad coordinate '" + std::string(tok[k]) + "'");
            check_finite(v, size_t(i), name);
            raw.positions[size_t(i) * 3 + k] = float(v);
        }
    }
    raw.face_offsets.reserve(size_t(nf) + 1);
    raw.face_offsets.push_back(0);
    for (long long f = 0; f < nf; ++f) {
        if (!sc.next_line(tok))
            throw InputError(name, "truncated: expected " + std::to_string(nf) + " faces, found " + std::to_string(f));
        long long n;
        if (!parse_int(tok[0], &n) || n < 0) sc.fail("bad face size");
        if ((unsigned long long)n + 1 > tok.size())
            sc.fail("face announces " + std::to_string(n) + " vertices but lists fewer");
        for (long long k = 0; k < n; ++k) {
            long long idx;
            if (!parse_int(tok[size_t(k) + 1], &idx))
                sc.fail("bad vertex index '" + std::string(tok[size_t(k) + 1]) + "'");
            check_index(idx, size_t(nv), size_t(f), name);
            raw.face_indices.push_back(uint32_t(idx));
        }
        raw.face_offsets.push_back(uint32_t(raw.face_indices.size()));
    }
    return raw;
}

// ===========================================================================================
// PLY
// ===========================================================================================

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64, Invalid };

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
    BinaryCursor(const std::string& s, size_t pos, bool big_endian, const std::string& name)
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
    const std::string& s_;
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

RawMesh parse_ply(const std::string& bytes, const std::string& name) {
    if (bytes.empty()) throw InputError(name, "empty file");
    if (bytes.compare(0, 3, "ply") != 0) throw InputError(name, "not a PLY file (missing 'ply' magic)");
    // The header is text up to "end_header\n".
    size_t header_end = bytes.find("end_header");
    if (header_end == std::string::npos || header_end > (1u << 20))
        throw InputError(name, "truncated PLY header (no end_header)");
    size_t data_begin = header_end + 10;
    if (data_begin < bytes.size() && bytes[data_begin] == '\r') ++data_begin;
    if (data_begin < bytes.size() && bytes[data_begin] == '\n') ++data_begin;
    std::string header = bytes.substr(0, header_end);
    require_text(header, 0, name);

    std::vector<PlyElement> elements;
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
            hs.fail("unknown header keyword '" + std::string(tok[0]) + "'");
        }
    }
    bool ascii = format == "ascii";
    bool big = format == "binary_big_endian";
    if (!ascii && !big && format != "binary_little_endian")
        throw InputError(name, "unsupported PLY format '" + format + "'");

    RawMesh raw;
    raw.face_offsets.push_back(0);
    size_t remaining = bytes.size() - std::min(bytes.size(), data_begin);
    size_t vertex_count = 0;
    bool have_vertices = false;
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
                        }
                    }
                }
            }
        }
    }
    return raw;
}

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
// What it cannot tell us at all (README, "What lodlab accepts and refuses"): a coordinate it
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

} // namespace

RawMesh parse_raw_mesh(const std::string& bytes, const std::string& format, const std::string& name) {
    if (format == "off") return parse_off(bytes, name);
    if (format == "ply") return parse_ply(bytes, name);
    if (format == "obj") return parse_obj(bytes, name);
    throw InputError(name, "unknown mesh format '" + format + "' (expected .obj, .off or .ply)");
}

RawMesh read_raw_mesh(const std::string& path) {
    std::string ext = file_extension(path);
    if (ext != "obj" && ext != "off" && ext != "ply")
        throw InputError(path, "unknown mesh format (expected .obj, .off or .ply)");
    return parse_raw_mesh(read_file(path), ext, path);
}

Mesh read_mesh(const std::string& path, FilterReport* report) { return filter_mesh(read_raw_mesh(path), path, report); }

// ===========================================================================================
// Writers
// ===========================================================================================

void write_mesh(const std::string& path, const Mesh& mesh) {
    std::string ext = file_extension(path);
    std::string out;
    char buf[128];
    size_t nv = mesh.vertex_count(), nt = mesh.triangle_count();
    if (ext == "obj") {
        out += "# written by lodlab\n";
        for (size_t i = 0; i < nv; ++i) {
            int n = std::snprintf(buf, sizeof buf, "v %.9g %.9g %.9g\n", mesh.positions[3 * i],
                                  mesh.positions[3 * i + 1], mesh.positions[3 * i + 2]);
            out.append(buf, size_t(n));
        }
        for (size_t t = 0; t < nt; ++t) {
            int n = std::snprintf(buf, sizeof buf, "f %u %u %u\n", mesh.indices[3 * t] + 1, mesh.indices[3 * t + 1] + 1,
                                  mesh.indices[3 * t + 2] + 1);
            out.append(buf, size_t(n));
        }
    } else if (ext == "off") {
        out += "OFF\n" + std::to_string(nv) + " " + std::to_string(nt) + " 0\n";
        for (size_t i = 0; i < nv; ++i) {
            int n = std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g\n", mesh.positions[3 * i], mesh.positions[3 * i + 1],
                                  mesh.positions[3 * i + 2]);
            out.append(buf, size_t(n));
        }
        for (size_t t = 0; t < nt; ++t) {
            int n = std::snprintf(buf, sizeof buf, "3 %u %u %u\n", mesh.indices[3 * t], mesh.indices[3 * t + 1],
                                  mesh.indices[3 * t + 2]);
            out.append(buf, size_t(n));
        }
    } else if (ext == "ply") {
        out += "ply\nformat binary_little_endian 1.0\ncomment written by lodlab\nelement vertex " + std::to_string(nv) +
               "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(nt) +
               "\nproperty list uchar uint vertex_indices\nend_header\n";
        static_assert(sizeof(float) == 4, "");
        const uint16_t probe = 1;
        if (*reinterpret_cast<const uint8_t*>(&probe) != 1)
            throw InputError(path, "big-endian host not supported for PLY output");
        out.append(reinterpret_cast<const char*>(mesh.positions.data()), nv * 12);
        for (size_t t = 0; t < nt; ++t) {
            out.push_back(char(3));
            out.append(reinterpret_cast<const char*>(&mesh.indices[3 * t]), 12);
        }
    } else {
        throw InputError(path, "unknown output format (expected .obj, .off or .ply)");
    }
    write_file_atomic(path, out);
}

} // namespace lod
