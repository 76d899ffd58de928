// lodlab core: the OFF reader and writer.
#include "io/formats.h"
#include "io/text_scan.h"

#include <cstdio>

namespace lod {
namespace detail {

RawMesh parse_off(std::string_view bytes, const std::string& name, const ReadContext& /*context*/) {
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
    raw.face_indices.reserve(3 * size_t(nf)); // triangles, mostly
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

std::vector<OutputFile> encode_off(const Mesh& mesh, const std::string& path) {
    std::string out;
    char buf[128];
    size_t nv = mesh.vertex_count(), nt = mesh.triangle_count();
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
    return {{path, std::move(out), ""}};
}

} // namespace detail
} // namespace lod
