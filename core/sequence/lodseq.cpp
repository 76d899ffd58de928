// lodlab core: reading and writing .lodseq files (docs/lodseq.md).
#include "lodlab/io.h"
#include "lodlab/lodseq.h"
#include "lodlab/level_error.h"

#include <cmath>
#include <cstring>
#include <fstream>

namespace lod {


namespace {

const char kMagic[8] = {'L', 'O', 'D', 'S', 'E', 'Q', '\r', '\n'};
constexpr uint32_t kVersion = 5; // 2: per-level deviation estimate; 3: compact per-collapse counts;
                                 // 4: 12 method weights (the named readings of issue 10), no build
                                 //    time (the bytes depend on the input and options only);
                                 // 5: measured error at a few levels (issue 12 §4)

uint64_t fnv1a(const void* data, size_t size, uint64_t h = 1469598103934665603ull) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i)
        h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

class Writer {
public:
    template <typename T> void pod(const T& v) { bytes.append(reinterpret_cast<const char*>(&v), sizeof(T)); }
    template <typename T> void array(const std::vector<T>& v) {
        pod(uint64_t(v.size()));
        bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    }
    void string(const std::string& s) {
        pod(uint32_t(s.size()));
        bytes.append(s);
    }
    std::string bytes;
};

class Reader {
public:
    Reader(const std::string& bytes, size_t end, const std::string& name) : b_(bytes), end_(end), name_(name) {}
    template <typename T> T pod(const char* what) {
        if (end_ - pos_ < sizeof(T)) fail(std::string("truncated in ") + what);
        T v;
        std::memcpy(&v, b_.data() + pos_, sizeof(T));
        pos_ += sizeof(T);
        return v;
    }
    template <typename T> std::vector<T> array(const char* what, uint64_t expected) {
        uint64_t n = pod<uint64_t>(what);
        if (n != expected)
            fail(std::string("bad length of ") + what + " (" + std::to_string(n) + ", expected " +
                 std::to_string(expected) + ")");
        return raw<T>(what, n);
    }
    template <typename T> std::vector<T> array_any(const char* what, uint64_t max) {
        uint64_t n = pod<uint64_t>(what);
        if (n > max) fail(std::string("bad length of ") + what);
        return raw<T>(what, n);
    }
    std::string string(const char* what) {
        uint32_t n = pod<uint32_t>(what);
        if (n > end_ - pos_ || n > 4096) fail(std::string("bad length of ") + what);
        std::string s = b_.substr(pos_, n);
        pos_ += n;
        return s;
    }
    [[noreturn]] void fail(const std::string& problem) const { throw InputError(name_, "damaged .lodseq: " + problem); }
    size_t position() const { return pos_; }

private:
    template <typename T> std::vector<T> raw(const char* what, uint64_t n) {
        if (n > (end_ - pos_) / sizeof(T)) fail(std::string("truncated in ") + what);
        std::vector<T> v(n);
        if (n) std::memcpy(v.data(), b_.data() + pos_, n * sizeof(T));
        pos_ += n * sizeof(T);
        return v;
    }
    const std::string& b_;
    size_t pos_ = 0;
    size_t end_;
    const std::string& name_;
};

} // namespace

uint64_t mesh_hash(const Mesh& mesh) {
    uint64_t h = fnv1a(mesh.positions.data(), mesh.positions.size() * sizeof(float));
    return fnv1a(mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t), h);
}

std::string encode_lodseq(const LodFile& file) {
    Writer w;
    w.bytes.append(kMagic, 8);
    w.pod(kVersion);
    w.pod(uint32_t(file.base.vertex_count()));
    w.pod(uint32_t(file.base.triangle_count()));
    w.pod(uint32_t(file.sequences.size()));
    w.pod(mesh_hash(file.base));
    w.string(file.source_name);
    const FilterReport& r = file.filter;
    uint64_t report[10] = {r.input_vertex_count,   r.input_face_count,        r.polygon_count,
                           r.line_count,           r.degenerate_count,        r.duplicate_count,
                           r.welded_vertex_count,  r.standalone_vertex_count, r.output_vertex_count,
                           r.output_triangle_count};
    for (uint64_t x : report)
        w.pod(x);
    w.array(file.base.positions);
    w.array(file.base.indices);
    for (const ProgressiveSequence& s : file.sequences) {
        for (double x : s.method.weights)
            w.pod(x);
        w.pod(uint8_t(s.method.ratio_mode));
        w.pod(uint8_t(s.method.fastest));
        for (double x : s.ratios)
            w.pod(x);
        w.pod(uint64_t(s.collapse_count()));
        w.array(s.vertex_order);
        w.array(s.triangle_order);
        w.array(s.target);
        // Per collapse, the number of corners that switch (uint16: a fan is at most
        // 2 x 512 triangles) and of triangles that vanish (uint8: 1 or 2) instead of the
        // 32-bit prefix sums the replayer uses: 5 bytes less per collapse.
        std::vector<uint16_t> corner_counts(s.collapse_count());
        std::vector<uint8_t> dead_counts(s.collapse_count());
        uint32_t live = s.triangle_count;
        for (size_t i = 0; i < s.collapse_count(); ++i) {
            uint32_t c = s.corner_offsets[i + 1] - s.corner_offsets[i], d = live - s.triangles_after[i];
            if (c > UINT16_MAX || d > UINT8_MAX) throw std::logic_error("collapse record too large for .lodseq");
            corner_counts[i] = uint16_t(c);
            dead_counts[i] = uint8_t(d);
            live = s.triangles_after[i];
        }
        w.array(corner_counts);
        w.array(s.corners);
        w.array(dead_counts);
        w.array(s.error);
        w.array(s.deviation);
        w.array(s.measured_levels);
        w.array(s.measured_max);
        w.array(s.measured_mean);
        w.array(s.positions_before);
        w.array(s.positions_after);
    }
    uint64_t checksum = fnv1a(w.bytes.data(), w.bytes.size());
    w.pod(checksum);
    return w.bytes;
}

LodFile decode_lodseq(const std::string& bytes, const std::string& name) {
    if (bytes.size() < 8 || std::memcmp(bytes.data(), kMagic, 8) != 0)
        throw InputError(name, "not a .lodseq file (bad magic)");
    if (bytes.size() < 8 + 4 + 8) throw InputError(name, "damaged .lodseq: truncated header");
    uint32_t version;
    std::memcpy(&version, bytes.data() + 8, 4);
    if (version != kVersion)
        throw InputError(name, ".lodseq version " + std::to_string(version) +
                                   " is not supported (this lodlab reads version " + std::to_string(kVersion) + ")");
    size_t body = bytes.size() - 8;
    uint64_t stored;
    std::memcpy(&stored, bytes.data() + body, 8);
    if (fnv1a(bytes.data(), body) != stored)
        throw InputError(name, "damaged .lodseq: checksum mismatch (truncated or corrupted)");

    Reader rd(bytes, body, name);
    rd.pod<uint64_t>("magic");
    rd.pod<uint32_t>("version");
    LodFile file;
    uint32_t n = rd.pod<uint32_t>("header");
    uint32_t f = rd.pod<uint32_t>("header");
    uint32_t methods = rd.pod<uint32_t>("header");
    uint64_t hash = rd.pod<uint64_t>("header");
    if (methods > 64) rd.fail("absurd method count " + std::to_string(methods));
    file.source_name = rd.string("source name");
    uint64_t report[10];
    for (uint64_t& x : report)
        x = rd.pod<uint64_t>("filter report");
    FilterReport& r = file.filter;
    r.input_vertex_count = report[0];
    r.input_face_count = report[1];
    r.polygon_count = report[2];
    r.line_count = report[3];
    r.degenerate_count = report[4];
    r.duplicate_count = report[5];
    r.welded_vertex_count = report[6];
    r.standalone_vertex_count = report[7];
    r.output_vertex_count = report[8];
    r.output_triangle_count = report[9];
    file.base.positions = rd.array<float>("positions", uint64_t(n) * 3);
    file.base.indices = rd.array<uint32_t>("indices", uint64_t(f) * 3);
    for (uint32_t i : file.base.indices)
        if (i >= n) rd.fail("base mesh index out of range");
    for (float x : file.base.positions)
        if (!std::isfinite(x)) rd.fail("non-finite position");
    if (mesh_hash(file.base) != hash) rd.fail("base mesh hash mismatch");
    for (uint32_t m = 0; m < methods; ++m) {
        ProgressiveSequence s;
        s.vertex_count = n;
        s.triangle_count = f;
        for (double& x : s.method.weights) {
            x = rd.pod<double>("method");
            if (!std::isfinite(x) || x < 0) rd.fail("bad method weight");
        }
        uint8_t mode = rd.pod<uint8_t>("method"), fastest = rd.pod<uint8_t>("method");
        if (mode > 1 || fastest > 1 || s.method.active_count() == 0) rd.fail("bad method descriptor");
        s.method.ratio_mode = RatioMode(mode);
        s.method.fastest = fastest != 0;
        for (double& x : s.ratios)
            x = rd.pod<double>("ratios");
        s.build_seconds = 0; // not stored: a file is the same bytes however and wherever it was built
        uint64_t k = rd.pod<uint64_t>("collapse count");
        if (k >= n) rd.fail("collapse count " + std::to_string(k) + " not below vertex count");
        s.vertex_order = rd.array<uint32_t>("vertex order", n);
        s.triangle_order = rd.array<uint32_t>("triangle order", f);
        s.target = rd.array<uint32_t>("targets", k);
        std::vector<uint16_t> corner_counts = rd.array<uint16_t>("corner counts", k);
        s.corners = rd.array_any<uint32_t>("corners", uint64_t(f) * 3 * (k + 1));
        std::vector<uint8_t> dead_counts = rd.array<uint8_t>("triangle counts", k);
        s.corner_offsets.resize(k + 1);
        s.corner_offsets[0] = 0;
        s.triangles_after.resize(k);
        uint64_t corner_sum = 0, live = f;
        for (uint64_t i = 0; i < k; ++i) {
            corner_sum += corner_counts[i];
            if (corner_sum > s.corners.size()) rd.fail("bad corner counts");
            s.corner_offsets[i + 1] = uint32_t(corner_sum);
            if (dead_counts[i] == 0 || dead_counts[i] > live) rd.fail("bad triangle counts");
            live -= dead_counts[i];
            s.triangles_after[i] = uint32_t(live);
        }
        s.error = rd.array<float>("errors", k);
        s.deviation = rd.array<float>("deviations", k);
        s.measured_levels = rd.array_any<uint32_t>("measured levels", k);
        s.measured_max = rd.array<float>("measured errors", s.measured_levels.size());
        s.measured_mean = rd.array<float>("measured errors", s.measured_levels.size());
        for (size_t j = 0; j < s.measured_levels.size(); ++j) {
            uint32_t level = s.measured_levels[j];
            if (level == 0 || level > k || (j > 0 && level <= s.measured_levels[j - 1]))
                rd.fail("measured levels are not increasing levels of the sequence");
            if (!std::isfinite(s.measured_max[j]) || s.measured_max[j] < 0 || !std::isfinite(s.measured_mean[j]) ||
                s.measured_mean[j] < 0)
                rd.fail("bad measured error");
        }
        s.positions_before = rd.array_any<float>("positions before", 3 * k);
        s.positions_after = rd.array<float>("positions after", s.positions_before.size());
        if (!s.positions_before.empty() && s.positions_before.size() != 3 * k) rd.fail("bad QEM position arrays");
        // Validate: permutations, targets below the removed vertex, monotone counts, corners.
        std::vector<uint8_t> seen(std::max(n, f), 0);
        for (uint32_t v : s.vertex_order) {
            if (v >= n || seen[v]) rd.fail("vertex order is not a permutation");
            seen[v] = 1;
        }
        std::fill(seen.begin(), seen.end(), 0);
        for (uint32_t t : s.triangle_order) {
            if (t >= f || seen[t]) rd.fail("triangle order is not a permutation");
            seen[t] = 1;
        }
        if (s.corner_offsets[0] != 0 || s.corner_offsets[k] != s.corners.size()) rd.fail("bad corner offsets");
        uint32_t prev_tri = f;
        for (uint64_t i = 0; i < k; ++i) {
            uint32_t removed = n - 1 - uint32_t(i);
            if (s.target[i] >= removed)
                rd.fail("collapse " + std::to_string(i) + " targets a vertex that is already removed");
            if (s.corner_offsets[i + 1] < s.corner_offsets[i]) rd.fail("bad corner offsets");
            if (s.triangles_after[i] > prev_tri) rd.fail("triangle counts increase");
            prev_tri = s.triangles_after[i];
            if (!std::isfinite(s.error[i]) || s.error[i] < 0 || !std::isfinite(s.deviation[i]) || s.deviation[i] < 0 ||
                (i > 0 && (s.error[i] < s.error[i - 1] || s.deviation[i] < s.deviation[i - 1])))
                rd.fail("bad error value");
            for (uint32_t c = s.corner_offsets[i]; c < s.corner_offsets[i + 1]; ++c)
                if (s.corners[c] >= 3 * s.triangles_after[i]) rd.fail("corner outside the live triangles");
        }
        for (float x : s.positions_after)
            if (!std::isfinite(x)) rd.fail("non-finite position");
        // Replaying to the coarsest level must only reference live vertices; check once.
        {
            std::vector<float> pos;
            std::vector<uint32_t> idx;
            initial_buffers(file.base, s, &pos, &idx);
            for (uint64_t i = 0; i < k; ++i) {
                uint32_t removed = n - 1 - uint32_t(i);
                for (uint32_t c = s.corner_offsets[i]; c < s.corner_offsets[i + 1]; ++c) {
                    if (idx[s.corners[c]] != removed)
                        rd.fail("collapse " + std::to_string(i) + " rewrites a corner of another vertex");
                    idx[s.corners[c]] = s.target[i];
                }
            }
            for (size_t j = 0; j < 3 * size_t(k == 0 ? f : s.triangles_after[k - 1]); ++j)
                if (idx[j] >= n - k) rd.fail("coarsest level references a removed vertex");
        }
        derive_level_errors(&s);
        file.sequences.push_back(std::move(s));
    }
    if (rd.position() != body) rd.fail("trailing bytes");
    return file;
}

void write_lodseq(const std::string& path, const LodFile& file) { write_file_atomic(path, encode_lodseq(file)); }

LodFile read_lodseq(const std::string& path) { return decode_lodseq(read_file(path), path); }

bool is_lodseq_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    char buf[8];
    return in.read(buf, 8) && std::memcmp(buf, kMagic, 8) == 0;
}

} // namespace lod
