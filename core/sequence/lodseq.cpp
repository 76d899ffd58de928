// lodlab core: reading and writing .lodseq files. The byte layout is docs/lodseq.md.
//
// Version 6 is a header followed by tagged sections, each with its length, so that a reader
// can skip what it does not know: a section whose tag starts with a lower-case letter is
// optional (an older reader skips it), one with an upper-case letter is required (an older
// reader refuses the file). The method is stored as the measures it uses, by name, so adding a
// measure changes no layout. Version 5 files (one slot per measure, measured error inline) are
// still read.
#include "lodlab/lodseq.h"
#include "lodlab/io.h"
#include "util/hash.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <fstream>

namespace lod {

namespace {

const char kMagic[8] = {'L', 'O', 'D', 'S', 'E', 'Q', '\r', '\n'};
// 8: QEM's positions before each collapse are derived on load, not stored; 7: attributes (ATTR,
// SWDG, SVAL); otherwise as 6
constexpr uint32_t kVersion = 9;
constexpr uint32_t kOldestVersion = 5;
constexpr int kVersion5MeasureCount = 12; // version 5 held one weight and one ratio per measure

// Section tags (docs/lodseq.md).
constexpr char kTagMesh[4] = {'M', 'E', 'S', 'H'};     // the filtered base mesh (required, first)
constexpr char kTagSequence[4] = {'S', 'E', 'Q', 'N'}; // one progressive sequence (required)
constexpr char kTagMeasured[4] = {'l', 'e', 'r', 'r'}; // measured error of one sequence (optional)
// the normal deviation at one sequence's measured levels (optional; after its lerr)
constexpr char kTagNormalDeviation[4] = {'l', 'n', 'r', 'm'};
// the texture deviation at one sequence's measured levels (optional; after its lerr)
constexpr char kTagTextureDeviation[4] = {'l', 't', 'e', 'x'};
// the base mesh's wedges and materials (required when present; written only for a mesh with attributes)
constexpr char kTagAttributes[4] = {'A', 'T', 'T', 'R'};
// one sequence's wedge layout (required when present; follows the base's ATTR)
constexpr char kTagSequenceWedges[4] = {'S', 'W', 'D', 'G'};
// one sequence's wedge values set by the attribute quadric (pure QEM with attributes; required
// when present; follows the sequence's SWDG)
constexpr char kTagSequenceValues[4] = {'S', 'V', 'A', 'L'};
// the filter's count of back faces kept (optional; written only when there are any)
constexpr char kTagDoubleSided[4] = {'d', 'b', 'l', 's'};
// a glTF scene kept whole: the source file's size and checksum and the part count (optional: a
// reader without it still has the flattened asset), then one section per part, each a whole
// .lodseq of its own for one mesh of the scene (optional likewise; never inside a part)
// the materials' alpha modes and cutoffs (optional; after ATTR, written only when a material is
// not opaque or has another cutoff: a reader without it draws them opaque)
constexpr char kTagMaterialAlpha[4] = {'m', 'a', 'l', 'p'};
// the materials' metallic-roughness model beyond the base colour (optional; after ATTR, written
// only when a material has it: a reader without it has the base colour only)
constexpr char kTagMaterialPbr[4] = {'m', 'p', 'b', 'r'};
constexpr char kTagScene[4] = {'s', 'c', 'n', 'e'};
constexpr char kTagScenePart[4] = {'p', 'a', 'r', 't'};
constexpr uint32_t kMaxParts = 1u << 20;

using detail::fnv1a;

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
    void skip_to(size_t pos) { pos_ = pos; }
    void set_end(size_t end) { end_ = end; }
    size_t end() const { return end_; }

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

constexpr size_t kFilterFields = 10;

void write_filter_report(Writer& w, const FilterReport& r) {
    const uint64_t report[kFilterFields] = {r.input_vertex_count,   r.input_face_count,        r.polygon_count,
                                            r.line_count,           r.degenerate_count,        r.duplicate_count,
                                            r.welded_vertex_count,  r.standalone_vertex_count, r.output_vertex_count,
                                            r.output_triangle_count};
    for (uint64_t x : report)
        w.pod(x);
}

void read_filter_report(Reader& rd, FilterReport* r) {
    size_t* fields[kFilterFields] = {&r->input_vertex_count,   &r->input_face_count,        &r->polygon_count,
                                     &r->line_count,           &r->degenerate_count,        &r->duplicate_count,
                                     &r->welded_vertex_count,  &r->standalone_vertex_count, &r->output_vertex_count,
                                     &r->output_triangle_count};
    for (size_t* f : fields)
        *f = size_t(rd.pod<uint64_t>("filter report"));
}

// The per-collapse arrays, laid out alike since version 5: the count, the orders, the targets,
// corner and vanished-triangle counts per collapse (uint16 and uint8 instead of the replayer's
// 32-bit prefix sums), the corners, and the error estimates. Since version 9 the corner counts
// and the corners are empty: they follow from the rest (derive_corners).
void write_collapses(Writer& w, const ProgressiveSequence& s) {
    w.pod(uint64_t(s.collapse_count()));
    w.array(s.vertex_order);
    w.array(s.triangle_order);
    w.array(s.target);
    std::vector<uint8_t> dead_counts(s.collapse_count());
    uint32_t live = s.triangle_count;
    for (size_t i = 0; i < s.collapse_count(); ++i) {
        uint32_t d = live - s.triangles_after[i];
        // a collapse removes the one or two triangles of its edge (a fan's at most 2 x kMaxFanTriangles)
        if (d > UINT8_MAX) throw std::logic_error("collapse record too large for .lodseq");
        dead_counts[i] = uint8_t(d);
        live = s.triangles_after[i];
    }
    w.array(std::vector<uint16_t>());
    w.array(std::vector<uint32_t>());
    w.array(dead_counts);
    w.array(s.error);
    w.array(s.deviation);
}

void read_collapses(Reader& rd, uint32_t n, uint32_t f, ProgressiveSequence* out, uint32_t version) {
    ProgressiveSequence& s = *out;
    uint64_t k = rd.pod<uint64_t>("collapse count");
    if (k >= n) rd.fail("collapse count " + std::to_string(k) + " not below vertex count");
    s.vertex_order = rd.array<uint32_t>("vertex order", n);
    s.triangle_order = rd.array<uint32_t>("triangle order", f);
    s.target = rd.array<uint32_t>("targets", k);
    const bool stored = version < 9; // else derived once the layout is checked (derive_corners)
    std::vector<uint16_t> corner_counts = rd.array<uint16_t>("corner counts", stored ? k : 0);
    s.corners = rd.array_any<uint32_t>("corners", stored ? uint64_t(f) * 3 * (k + 1) : 0);
    std::vector<uint8_t> dead_counts = rd.array<uint8_t>("triangle counts", k);
    s.corner_offsets.assign(stored ? k + 1 : 1, 0);
    s.triangles_after.resize(k);
    uint64_t corner_sum = 0, live = f;
    for (uint64_t i = 0; i < k; ++i) {
        if (stored) {
            corner_sum += corner_counts[i];
            if (corner_sum > s.corners.size()) rd.fail("bad corner counts");
            s.corner_offsets[i + 1] = uint32_t(corner_sum);
        }
        if (dead_counts[i] == 0 || dead_counts[i] > live) rd.fail("bad triangle counts");
        live -= dead_counts[i];
        s.triangles_after[i] = uint32_t(live);
    }
    s.error = rd.array<float>("errors", k);
    s.deviation = rd.array<float>("deviations", k);
}

void write_measured(Writer& w, const ProgressiveSequence& s) {
    w.array(s.measured_levels);
    w.array(s.measured_max);
    w.array(s.measured_mean);
}

void read_measured(Reader& rd, ProgressiveSequence* s) {
    s->measured_levels = rd.array_any<uint32_t>("measured levels", s->collapse_count());
    s->measured_max = rd.array<float>("measured errors", s->measured_levels.size());
    s->measured_mean = rd.array<float>("measured errors", s->measured_levels.size());
}

// A reading beside a measured sequence's distances (lnrm, ltex): its index, then the largest
// and the mean value at each measured level, each in [0, limit].
void read_readings(Reader& rd, LodFile* file, const char* what, std::vector<float> ProgressiveSequence::*max,
                   std::vector<float> ProgressiveSequence::*mean, float limit) {
    uint32_t which = rd.pod<uint32_t>(what);
    if (which >= file->sequences.size() || !file->sequences[which].measured() || !(file->sequences[which].*max).empty())
        rd.fail(std::string(what) + " for no measured sequence");
    ProgressiveSequence& s = file->sequences[which];
    s.*max = rd.array<float>(what, s.measured_levels.size());
    s.*mean = rd.array<float>(what, s.measured_levels.size());
    for (size_t j = 0; j < s.measured_levels.size(); ++j)
        for (float x : {(s.*max)[j], (s.*mean)[j]})
            if (!(x >= 0 && x <= limit)) rd.fail(std::string("bad ") + what);
}

// Version 8 stores the positions after each collapse only: those before follow from the base
// and the earlier collapses (derive_positions_before, once the sequence is validated). The array
// of positions before stays in the layout, empty, so that versions 5 to 7 read the same way.
void write_positions(Writer& w, const ProgressiveSequence& s) {
    w.array(std::vector<float>());
    w.array(s.positions_after);
}

void read_positions(Reader& rd, ProgressiveSequence* s, uint32_t version) {
    const uint64_t k3 = 3 * uint64_t(s->collapse_count());
    s->positions_before = rd.array_any<float>("positions before", k3);
    if (version >= 8) {
        if (!s->positions_before.empty()) rd.fail("bad QEM position arrays");
        s->positions_after = rd.array_any<float>("positions after", k3);
        if (!s->positions_after.empty() && s->positions_after.size() != k3) rd.fail("bad QEM position arrays");
        return;
    }
    s->positions_after = rd.array<float>("positions after", s->positions_before.size());
    if (!s->positions_before.empty() && s->positions_before.size() != k3) rd.fail("bad QEM position arrays");
}

// Version 6's method: ratio mode, the Fastest flag, then each measure it uses by name with its
// weight and ratio. The ratio of a measure with weight 0 never enters a cost; it is set back to
// the value the engine leaves it at.
void write_method(Writer& w, const ProgressiveSequence& s) {
    w.pod(uint8_t(s.method.ratio_mode));
    w.pod(uint8_t(s.method.fastest));
    w.pod(uint32_t(s.method.active_count()));
    for (int m = 0; m < kMeasureCount; ++m) {
        if (!(s.method.weights[m] > 0)) continue;
        w.string(measure_info(Measure(m)).name);
        w.pod(s.method.weights[m]);
        w.pod(s.ratios[m]);
    }
}

void read_method(Reader& rd, ProgressiveSequence* s) {
    uint8_t mode = rd.pod<uint8_t>("method"), fastest = rd.pod<uint8_t>("method");
    if (mode > 1 || fastest > 1) rd.fail("bad method descriptor");
    s->method.ratio_mode = RatioMode(mode);
    s->method.fastest = fastest != 0;
    uint32_t count = rd.pod<uint32_t>("method");
    if (count == 0 || count > uint32_t(kMeasureCount)) rd.fail("bad method descriptor");
    for (uint32_t i = 0; i < count; ++i) {
        std::string name = rd.string("method");
        Measure m;
        if (!parse_measure(name, &m)) rd.fail("unknown measure '" + name + "' (written by a newer lodlab?)");
        double weight = rd.pod<double>("method"), ratio = rd.pod<double>("method");
        if (!std::isfinite(weight) || !(weight > 0) || s->method.weights[int(m)] > 0) rd.fail("bad method weight");
        if (!std::isfinite(ratio)) rd.fail("bad method ratio");
        s->method.weights[int(m)] = weight;
        s->ratios[int(m)] = ratio;
    }
    for (int m = 0; m < kMeasureCount; ++m)
        if (!(s->method.weights[m] > 0)) s->ratios[m] = unused_measure_ratio(s->method, Measure(m));
}

// Version 5's method: a weight and a ratio for each of its 12 measures, in Measure order.
void read_method_v5(Reader& rd, ProgressiveSequence* s) {
    static_assert(kMeasureCount >= kVersion5MeasureCount, "version 5 measures must keep their ids");
    for (int m = 0; m < kVersion5MeasureCount; ++m) {
        double x = rd.pod<double>("method");
        if (!std::isfinite(x) || x < 0) rd.fail("bad method weight");
        s->method.weights[m] = x;
    }
    uint8_t mode = rd.pod<uint8_t>("method"), fastest = rd.pod<uint8_t>("method");
    if (mode > 1 || fastest > 1 || s->method.active_count() == 0) rd.fail("bad method descriptor");
    s->method.ratio_mode = RatioMode(mode);
    s->method.fastest = fastest != 0;
    for (int m = 0; m < kVersion5MeasureCount; ++m)
        s->ratios[m] = rd.pod<double>("ratios");
}

// Files before version 9 hold each collapse's corners in the order the engine met them; sorted
// here (with the wedges they held, when stored) to the order build_sequence lays out now.
void sort_corners(ProgressiveSequence* s) {
    const bool wedges = !s->corner_wedges.empty();
    std::vector<std::pair<uint32_t, uint32_t>> pairs;
    for (size_t i = 0; i + 1 < s->corner_offsets.size(); ++i) {
        const uint32_t begin = s->corner_offsets[i], end = s->corner_offsets[i + 1];
        pairs.clear();
        for (uint32_t c = begin; c < end; ++c)
            pairs.emplace_back(s->corners[c], wedges ? s->corner_wedges[c] : 0);
        std::sort(pairs.begin(), pairs.end());
        for (uint32_t c = begin; c < end; ++c) {
            s->corners[c] = pairs[c - begin].first;
            if (wedges) s->corner_wedges[c] = pairs[c - begin].second;
        }
    }
}

// Every count and index of a decoded sequence against its base mesh: permutations, targets
// below the removed vertex, monotone counts, corners inside the live triangles, and one replay
// to the coarsest level. `derive` (version 9 on): the corners, and with attributes the wedge
// each switching corner held, are derived here instead of read.
void validate_wedges(const Mesh& base, ProgressiveSequence* s, const Reader& rd, bool derive);

void validate_sequence(const Mesh& base, ProgressiveSequence* seq, const Reader& rd, bool derive) {
    ProgressiveSequence& s = *seq;
    const uint32_t n = s.vertex_count, f = s.triangle_count;
    const uint64_t k = s.collapse_count();
    for (size_t j = 0; j < s.measured_levels.size(); ++j) {
        uint32_t level = s.measured_levels[j];
        if (level == 0 || level > k || (j > 0 && level <= s.measured_levels[j - 1]))
            rd.fail("measured levels are not increasing levels of the sequence");
        if (!std::isfinite(s.measured_max[j]) || s.measured_max[j] < 0 || !std::isfinite(s.measured_mean[j]) ||
            s.measured_mean[j] < 0)
            rd.fail("bad measured error");
    }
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
    uint32_t prev_tri = f;
    for (uint64_t i = 0; i < k; ++i) {
        uint32_t removed = n - 1 - uint32_t(i);
        if (s.target[i] >= removed)
            rd.fail("collapse " + std::to_string(i) + " targets a vertex that is already removed");
        if (s.triangles_after[i] > prev_tri) rd.fail("triangle counts increase");
        prev_tri = s.triangles_after[i];
        if (!std::isfinite(s.error[i]) || s.error[i] < 0 || !std::isfinite(s.deviation[i]) || s.deviation[i] < 0 ||
            (i > 0 && (s.error[i] < s.error[i - 1] || s.deviation[i] < s.deviation[i - 1])))
            rd.fail("bad error value");
    }
    for (float x : s.positions_after)
        if (!std::isfinite(x)) rd.fail("non-finite position");
    if (base.has_attributes() != s.has_wedges()) rd.fail("a sequence's wedges do not match its base mesh");
    if (derive) {
        // a replay that leaves no live triangle on a removed vertex (docs/lodseq.md, what is derived on load)
        std::string problem = derive_corners(base, &s);
        if (!problem.empty()) rd.fail(problem);
    } else {
        if (s.corner_offsets[0] != 0 || s.corner_offsets[k] != s.corners.size()) rd.fail("bad corner offsets");
        for (uint64_t i = 0; i < k; ++i) {
            if (s.corner_offsets[i + 1] < s.corner_offsets[i]) rd.fail("bad corner offsets");
            for (uint32_t c = s.corner_offsets[i]; c < s.corner_offsets[i + 1]; ++c)
                if (s.corners[c] >= 3 * s.triangles_after[i]) rd.fail("corner outside the live triangles");
        }
        // Replaying to the coarsest level must only reference live vertices.
        std::vector<float> pos;
        std::vector<uint32_t> idx;
        initial_buffers(base, s, &pos, &idx);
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
        sort_corners(&s); // older files hold each collapse's corners in the engine's order
    }
    if (s.has_wedges()) validate_wedges(base, &s, rd, derive);
}

// A sequence's wedge layout: the order a permutation grouped by vertex, every target a wedge of
// the collapse's target vertex, and each switched corner holding, before its collapse, the wedge
// it says it held (so replay never reads past the arrays or mixes two vertices' wedges).
// `derive`: the wedges the corners held are not stored but taken from this replay.
void validate_wedges(const Mesh& base, ProgressiveSequence* seq, const Reader& rd, bool derive) {
    ProgressiveSequence& s = *seq;
    const uint32_t n = s.vertex_count, nw = uint32_t(base.wedges.count());
    const uint64_t k = s.collapse_count();
    if (s.wedge_offsets[0] != 0 || s.wedge_offsets[n] != nw) rd.fail("bad wedge offsets");
    std::vector<uint32_t> new_id(n);
    for (uint32_t i = 0; i < n; ++i)
        new_id[s.vertex_order[i]] = i;
    std::vector<uint32_t> owner(nw); // new wedge id -> new vertex id
    std::vector<uint8_t> seen(nw, 0);
    for (uint32_t v = 0; v < n; ++v) {
        if (s.wedge_offsets[v + 1] < s.wedge_offsets[v]) rd.fail("bad wedge offsets");
        for (uint32_t i = s.wedge_offsets[v]; i < s.wedge_offsets[v + 1]; ++i) {
            uint32_t b = s.wedge_order[i];
            if (b >= nw || seen[b] || new_id[base.wedges.vertex[b]] != v) rd.fail("wedge order is not by vertex");
            seen[b] = 1;
            owner[i] = v;
        }
    }
    for (uint32_t x : s.corner_wedges)
        if (x >= nw) rd.fail("corner wedge out of range");
    std::vector<float> pos;
    std::vector<uint32_t> idx, wedge;
    initial_buffers(base, s, &pos, &idx, &wedge);
    if (derive) s.corner_wedges.resize(s.corners.size());
    for (uint64_t i = 0; i < k; ++i) {
        for (uint32_t c = s.corner_offsets[i]; c < s.corner_offsets[i + 1]; ++c) {
            if (derive) s.corner_wedges[c] = wedge[s.corners[c]];
            uint32_t before = s.corner_wedges[c];
            uint32_t after = s.wedge_target[before];
            if (wedge[s.corners[c]] != before || after >= nw || owner[after] != s.target[i])
                rd.fail("collapse " + std::to_string(i) + " maps a wedge wrongly");
            wedge[s.corners[c]] = after;
        }
    }
}

// The base mesh and what came with it: counts, hash, source name, filter report, arrays.
void write_base(Writer& w, const LodFile& file) {
    w.pod(uint32_t(file.base.vertex_count()));
    w.pod(uint32_t(file.base.triangle_count()));
    w.pod(mesh_hash(file.base));
    w.string(file.source_name);
    write_filter_report(w, file.filter);
    w.array(file.base.positions);
    w.array(file.base.indices);
}

void read_base_arrays(Reader& rd, uint32_t n, uint32_t f, uint64_t hash, LodFile* file, bool check_hash = true) {
    file->base.positions = rd.array<float>("positions", uint64_t(n) * 3);
    file->base.indices = rd.array<uint32_t>("indices", uint64_t(f) * 3);
    for (uint32_t i : file->base.indices)
        if (i >= n) rd.fail("base mesh index out of range");
    for (float x : file->base.positions)
        if (!std::isfinite(x)) rd.fail("non-finite position");
    if (check_hash && mesh_hash(file->base) != hash) rd.fail("base mesh hash mismatch");
}

// The base mesh's wedges (Mesh::wedges) and materials.
// A material's image slot: its file's path, its embedded bytes and their MIME type.
void write_image(Writer& w, const std::string& path, const std::string& image, const std::string& mime) {
    w.string(path);
    w.array(std::vector<uint8_t>(image.begin(), image.end()));
    w.string(mime);
}

void read_image(Reader& rd, const char* what, std::string* path, std::string* image, std::string* mime) {
    *path = rd.string(what);
    std::vector<uint8_t> bytes = rd.array_any<uint8_t>("material image", uint64_t(1) << 31);
    image->assign(bytes.begin(), bytes.end());
    *mime = rd.string(what);
}

void write_attributes(Writer& w, const Mesh& m) {
    w.array(m.wedges.vertex);
    w.array(m.wedges.corner);
    w.array(m.wedges.normal);
    w.array(m.wedges.uv);
    w.array(m.wedges.color);
    w.array(m.wedges.material);
    w.pod(uint32_t(m.materials.size()));
    for (const Material& x : m.materials) {
        w.string(x.name);
        for (float c : x.base_color)
            w.pod(c);
        write_image(w, x.base_color_texture, x.base_color_image, x.base_color_image_mime);
        w.pod(uint8_t(x.double_sided));
    }
}

void read_attributes(Reader& rd, Mesh* m) {
    const uint64_t n = m->vertex_count(), corners = m->indices.size();
    Wedges& w = m->wedges;
    w.vertex = rd.array_any<uint32_t>("wedges", corners);
    const uint64_t nw = w.vertex.size();
    if (nw == 0) rd.fail("attribute section without wedges");
    w.corner = rd.array<uint32_t>("wedge corners", corners);
    auto optional = [&](std::vector<float>* v, uint64_t k, const char* what) {
        uint64_t size = rd.pod<uint64_t>(what);
        if (size != 0 && size != k * nw) rd.fail(std::string("bad length of ") + what);
        rd.skip_to(rd.position() - 8);
        *v = rd.array<float>(what, size);
        for (float x : *v)
            if (!std::isfinite(x)) rd.fail(std::string("non-finite ") + what);
    };
    optional(&w.normal, 3, "wedge normals");
    optional(&w.uv, 2, "wedge texture coordinates");
    optional(&w.color, 4, "wedge colours");
    w.material = rd.array_any<uint32_t>("wedge materials", nw);
    if (!w.material.empty() && w.material.size() != nw) rd.fail("bad length of wedge materials");
    uint32_t count = rd.pod<uint32_t>("materials");
    if (count > 65536) rd.fail("absurd material count");
    for (uint32_t i = 0; i < count; ++i) {
        Material x;
        x.name = rd.string("material");
        for (float& c : x.base_color) {
            c = rd.pod<float>("material");
            if (!std::isfinite(c)) rd.fail("non-finite material colour");
        }
        read_image(rd, "material", &x.base_color_texture, &x.base_color_image, &x.base_color_image_mime);
        x.double_sided = rd.pod<uint8_t>("material") != 0;
        m->materials.push_back(x);
    }
    for (uint32_t v : w.vertex)
        if (v >= n) rd.fail("wedge of no vertex");
    for (uint64_t j = 0; j < corners; ++j)
        if (w.corner[j] >= nw || w.vertex[w.corner[j]] != m->indices[j]) rd.fail("wedge corner on another vertex");
    for (uint32_t x : w.material)
        if (x >= m->materials.size()) rd.fail("wedge material out of range");
}

void write_sequence_wedges(Writer& w, uint32_t which, const ProgressiveSequence& s) {
    w.pod(which);
    w.array(std::vector<uint32_t>()); // the wedge order and offsets follow from the base's wedges
    w.array(std::vector<uint32_t>()); // and the vertex order (derive_wedge_layout)
    w.array(s.wedge_target);
    w.array(std::vector<uint32_t>()); // the wedges the corners held: derived on load (validate_wedges)
}

void read_sequence_wedges(Reader& rd, const Mesh& base, ProgressiveSequence* s, uint32_t version) {
    const uint64_t nw = base.wedges.count();
    const bool stored = version < 9; // else derived from the base's wedges and the vertex order
    s->wedge_order = rd.array<uint32_t>("wedge order", stored ? nw : 0);
    s->wedge_offsets = rd.array<uint32_t>("wedge offsets", stored ? uint64_t(s->vertex_count) + 1 : 0);
    if (!stored) {
        std::vector<uint8_t> seen(s->vertex_count, 0);
        for (uint32_t v : s->vertex_order) {
            if (v >= s->vertex_count || seen[v]) rd.fail("vertex order is not a permutation");
            seen[v] = 1;
        }
        derive_wedge_layout(base, s);
    }
    s->wedge_target = rd.array<uint32_t>("wedge targets", nw);
    s->corner_wedges = rd.array<uint32_t>("corner wedges", s->corners.size()); // none since version 9
}

void write_sequence_values(Writer& w, uint32_t which, const ProgressiveSequence& s) {
    w.pod(which);
    w.pod(s.value_stride);
    w.array(s.value_offsets);
    w.array(s.value_wedges);
    w.array(s.values_after); // what each held before follows from these and the base (read_sequence_values)
}

// Each entry names a wedge of the collapse's target vertex and holds finite values of the base's
// layout (normal, uv, colour: those present).
void read_sequence_values(Reader& rd, const Mesh& base, ProgressiveSequence* s) {
    const Wedges& bw = base.wedges;
    const uint32_t expected =
        uint32_t((bw.normal.empty() ? 0 : 3) + (bw.uv.empty() ? 0 : 2) + (bw.color.empty() ? 0 : 4));
    s->value_stride = rd.pod<uint32_t>("wedge values");
    if (s->value_stride == 0 || s->value_stride != expected) rd.fail("wedge values of another layout");
    const uint64_t k = s->collapse_count();
    s->value_offsets = rd.array<uint32_t>("wedge value offsets", k + 1);
    s->value_wedges = rd.array_any<uint32_t>("wedge value entries", uint64_t(bw.count()) * (k + 1));
    const uint64_t entries = s->value_wedges.size();
    s->values_after = rd.array<float>("wedge values after", entries * s->value_stride);
    if (s->value_offsets[0] != 0 || s->value_offsets[k] != entries) rd.fail("bad wedge value offsets");
    for (uint64_t i = 0; i < k; ++i) {
        if (s->value_offsets[i + 1] < s->value_offsets[i]) rd.fail("bad wedge value offsets");
        uint32_t w = s->target[i];
        if (w >= s->vertex_count || s->value_offsets[i + 1] > entries) rd.fail("bad wedge value offsets");
        for (uint32_t j = s->value_offsets[i]; j < s->value_offsets[i + 1]; ++j) {
            uint32_t x = s->value_wedges[j];
            if (x >= bw.count() || x < s->wedge_offsets[w] || x >= s->wedge_offsets[w + 1])
                rd.fail("a wedge value for a wedge of another vertex");
        }
    }
    for (float x : s->values_after)
        if (!std::isfinite(x)) rd.fail("non-finite wedge value");
}

void begin_section(Writer& w, const char tag[4], size_t* length_at) {
    w.bytes.append(tag, 4);
    *length_at = w.bytes.size();
    w.pod(uint64_t(0));
}

void end_section(Writer& w, size_t length_at) {
    uint64_t length = w.bytes.size() - length_at - 8;
    std::memcpy(&w.bytes[length_at], &length, 8);
}

LodFile decode_v5(Reader& rd) {
    LodFile file;
    uint32_t n = rd.pod<uint32_t>("header");
    uint32_t f = rd.pod<uint32_t>("header");
    uint32_t methods = rd.pod<uint32_t>("header");
    uint64_t hash = rd.pod<uint64_t>("header");
    if (methods > 64) rd.fail("absurd method count " + std::to_string(methods));
    file.source_name = rd.string("source name");
    read_filter_report(rd, &file.filter);
    read_base_arrays(rd, n, f, hash, &file);
    for (uint32_t m = 0; m < methods; ++m) {
        ProgressiveSequence s;
        s.vertex_count = n;
        s.triangle_count = f;
        read_method_v5(rd, &s);
        read_collapses(rd, n, f, &s, 5);
        read_measured(rd, &s);
        read_positions(rd, &s, 5);
        validate_sequence(file.base, &s, rd, false);
        file.sequences.push_back(std::move(s));
    }
    return file;
}

// Versions 6 to 8 (7 adds the attribute sections, 8 drops the QEM positions before); `with_attributes`: the file has an
// ATTR section (found by a first look at the tags), so the base hash is checked after it.
LodFile decode_impl(const std::string& bytes, const std::string& name, bool nested);

LodFile decode_v6(Reader& rd, bool with_attributes, uint32_t version, bool nested, const std::string& name) {
    LodFile file;
    bool have_scene = false;
    uint32_t part_count = 0;
    uint64_t base_hash = 0;
    bool have_base = false;
    uint32_t n = 0, f = 0;
    size_t body = rd.end();
    while (rd.position() < body) {
        char tag[4];
        for (char& c : tag)
            c = char(rd.pod<uint8_t>("section tag"));
        uint64_t length = rd.pod<uint64_t>("section length");
        if (length > body - rd.position()) rd.fail("section '" + std::string(tag, 4) + "' runs past the end");
        size_t end = rd.position() + size_t(length);
        rd.set_end(end);
        if (std::memcmp(tag, kTagMesh, 4) == 0) {
            if (have_base) rd.fail("two base meshes");
            n = rd.pod<uint32_t>("base mesh");
            f = rd.pod<uint32_t>("base mesh");
            uint64_t hash = rd.pod<uint64_t>("base mesh");
            file.source_name = rd.string("source name");
            read_filter_report(rd, &file.filter);
            // the hash covers the attributes too: checked once they are read
            read_base_arrays(rd, n, f, with_attributes ? 0 : hash, &file, !with_attributes);
            base_hash = hash;
            have_base = true;
        } else if (!have_base) {
            rd.fail("the base mesh is not the first section");
        } else if (std::memcmp(tag, kTagSequence, 4) == 0) {
            if (file.sequences.size() >= 64) rd.fail("absurd method count");
            ProgressiveSequence s;
            s.vertex_count = n;
            s.triangle_count = f;
            read_method(rd, &s);
            read_collapses(rd, n, f, &s, version);
            read_positions(rd, &s, version);
            file.sequences.push_back(std::move(s));
        } else if (std::memcmp(tag, kTagAttributes, 4) == 0) {
            if (file.base.has_attributes() || !file.sequences.empty()) rd.fail("misplaced attribute section");
            read_attributes(rd, &file.base);
            if (mesh_hash(file.base) != base_hash) rd.fail("base mesh hash mismatch");
        } else if (std::memcmp(tag, kTagSequenceWedges, 4) == 0) {
            uint32_t which = rd.pod<uint32_t>("sequence wedges");
            if (!file.base.has_attributes() || which >= file.sequences.size() || file.sequences[which].has_wedges())
                rd.fail("wedges for no sequence");
            read_sequence_wedges(rd, file.base, &file.sequences[which], version);
        } else if (std::memcmp(tag, kTagSequenceValues, 4) == 0) {
            uint32_t which = rd.pod<uint32_t>("sequence values");
            if (which >= file.sequences.size() || !file.sequences[which].has_wedges() ||
                file.sequences[which].sets_values() || !file.sequences[which].moves_vertices())
                rd.fail("wedge values for no sequence");
            read_sequence_values(rd, file.base, &file.sequences[which]);
        } else if (std::memcmp(tag, kTagMaterialAlpha, 4) == 0) {
            uint32_t count = rd.pod<uint32_t>("material alpha");
            if (!file.base.has_attributes() || count != file.base.materials.size() || !file.sequences.empty())
                rd.fail("alpha modes for no material");
            for (Material& m : file.base.materials) {
                uint8_t mode = rd.pod<uint8_t>("material alpha");
                float cutoff = rd.pod<float>("material alpha");
                if (mode > uint8_t(AlphaMode::Blend) || !(cutoff >= 0 && cutoff <= 1)) rd.fail("bad alpha mode");
                m.alpha_mode = AlphaMode(mode);
                m.alpha_cutoff = cutoff;
            }
        } else if (std::memcmp(tag, kTagMaterialPbr, 4) == 0) {
            uint32_t count = rd.pod<uint32_t>("material pbr");
            if (!file.base.has_attributes() || count != file.base.materials.size() || !file.sequences.empty())
                rd.fail("metallic-roughness for no material");
            for (Material& m : file.base.materials) {
                float values[7];
                for (float& x : values) {
                    x = rd.pod<float>("material pbr");
                    if (!std::isfinite(x)) rd.fail("non-finite material value");
                }
                m.metallic = values[0], m.roughness = values[1], m.normal_scale = values[2];
                m.occlusion_strength = values[3];
                for (int k = 0; k < 3; ++k)
                    m.emissive_factor[k] = values[4 + k];
                for (MaterialTexture* t : {&m.metallic_roughness, &m.normal, &m.occlusion, &m.emissive})
                    read_image(rd, "material pbr", &t->path, &t->image, &t->mime);
            }
        } else if (std::memcmp(tag, kTagDoubleSided, 4) == 0) {
            file.filter.double_sided_count = size_t(rd.pod<uint64_t>("double-sided count"));
        } else if (std::memcmp(tag, kTagMeasured, 4) == 0) {
            uint32_t which = rd.pod<uint32_t>("measured error");
            if (which >= file.sequences.size() || file.sequences[which].measured())
                rd.fail("measured error for no sequence");
            read_measured(rd, &file.sequences[which]);
        } else if (std::memcmp(tag, kTagNormalDeviation, 4) == 0) {
            read_readings(rd, &file, "normal deviation", &ProgressiveSequence::measured_normal_max,
                          &ProgressiveSequence::measured_normal_mean, 180.0f);
        } else if (std::memcmp(tag, kTagTextureDeviation, 4) == 0) {
            read_readings(rd, &file, "texture deviation", &ProgressiveSequence::measured_texture_max,
                          &ProgressiveSequence::measured_texture_mean, FLT_MAX);
        } else if (std::memcmp(tag, kTagScene, 4) == 0) {
            if (nested || have_scene) rd.fail("misplaced scene section");
            file.source_size = rd.pod<uint64_t>("scene");
            file.source_checksum = rd.pod<uint64_t>("scene");
            part_count = rd.pod<uint32_t>("scene");
            if (part_count == 0 || part_count > kMaxParts) rd.fail("absurd scene part count");
            have_scene = true;
        } else if (std::memcmp(tag, kTagScenePart, 4) == 0) {
            if (!have_scene || file.parts.size() >= part_count) rd.fail("a scene part without its scene");
            ScenePart part;
            part.mesh = rd.pod<uint32_t>("scene part");
            if (!file.parts.empty() && part.mesh <= file.parts.back().mesh) rd.fail("scene parts out of order");
            std::vector<char> inner = rd.array_any<char>("scene part", end - rd.position());
            LodFile sub = decode_impl(std::string(inner.begin(), inner.end()),
                                      name + " (mesh " + std::to_string(part.mesh) + ")", true);
            part.base = std::move(sub.base);
            part.filter = sub.filter;
            part.sequences = std::move(sub.sequences);
            file.parts.push_back(std::move(part));
        } else if (std::islower((unsigned char)tag[0])) {
            rd.skip_to(end); // optional, from a newer lodlab
        } else {
            rd.fail("unknown required section '" + std::string(tag, 4) + "' (written by a newer lodlab?)");
        }
        if (rd.position() != end) rd.fail("section '" + std::string(tag, 4) + "' has trailing bytes");
        rd.set_end(body);
    }
    if (!have_base) rd.fail("no base mesh");
    if (with_attributes != file.base.has_attributes()) rd.fail("no attribute section");
    if (file.parts.size() != part_count) rd.fail("scene parts missing");
    for (const ScenePart& part : file.parts) { // each part has the file's methods, in its order
        if (part.sequences.size() != file.sequences.size()) rd.fail("a scene part without every method");
        for (size_t i = 0; i < part.sequences.size(); ++i)
            if (part.sequences[i].method.name() != file.sequences[i].method.name())
                rd.fail("a scene part with other methods");
    }
    for (ProgressiveSequence& s : file.sequences)
        validate_sequence(file.base, &s, rd, version >= 9);
    for (ProgressiveSequence& s : file.sequences) { // once the layout is known to be sound
        if (version >= 8 && s.moves_vertices()) derive_positions_before(file.base, &s);
        if (s.sets_values()) derive_values_before(file.base, &s);
    }
    return file;
}

} // namespace

uint64_t mesh_hash(const Mesh& mesh) {
    uint64_t h = fnv1a(mesh.positions.data(), mesh.positions.size() * sizeof(float));
    h = fnv1a(mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t), h);
    if (!mesh.has_attributes()) return h; // bare geometry: the hash of versions 5 and 6
    const Wedges& w = mesh.wedges;
    h = fnv1a(w.vertex.data(), w.vertex.size() * 4, h);
    h = fnv1a(w.corner.data(), w.corner.size() * 4, h);
    h = fnv1a(w.normal.data(), w.normal.size() * 4, h);
    h = fnv1a(w.uv.data(), w.uv.size() * 4, h);
    h = fnv1a(w.color.data(), w.color.size() * 4, h);
    return fnv1a(w.material.data(), w.material.size() * 4, h);
}

std::string encode_lodseq(const LodFile& file) {
    Writer w;
    w.bytes.append(kMagic, 8);
    w.pod(kVersion);
    size_t length_at;
    begin_section(w, kTagMesh, &length_at);
    write_base(w, file);
    end_section(w, length_at);
    if (file.base.has_attributes()) {
        begin_section(w, kTagAttributes, &length_at);
        write_attributes(w, file.base);
        end_section(w, length_at);
    }
    bool alpha = false;
    for (const Material& m : file.base.materials)
        alpha |= m.alpha_mode != AlphaMode::Opaque || m.alpha_cutoff != 0.5f;
    if (alpha) {
        begin_section(w, kTagMaterialAlpha, &length_at);
        w.pod(uint32_t(file.base.materials.size()));
        for (const Material& m : file.base.materials) {
            w.pod(uint8_t(m.alpha_mode));
            w.pod(m.alpha_cutoff);
        }
        end_section(w, length_at);
    }
    bool pbr = false;
    for (const Material& m : file.base.materials)
        pbr |= m.has_pbr();
    if (pbr && file.base.has_attributes()) {
        begin_section(w, kTagMaterialPbr, &length_at);
        w.pod(uint32_t(file.base.materials.size()));
        for (const Material& m : file.base.materials) {
            for (float x : {m.metallic, m.roughness, m.normal_scale, m.occlusion_strength, m.emissive_factor[0],
                            m.emissive_factor[1], m.emissive_factor[2]})
                w.pod(x);
            for (const MaterialTexture* t : {&m.metallic_roughness, &m.normal, &m.occlusion, &m.emissive})
                write_image(w, t->path, t->image, t->mime);
        }
        end_section(w, length_at);
    }
    if (file.filter.double_sided_count > 0) {
        begin_section(w, kTagDoubleSided, &length_at);
        w.pod(uint64_t(file.filter.double_sided_count));
        end_section(w, length_at);
    }
    for (const ProgressiveSequence& s : file.sequences) {
        begin_section(w, kTagSequence, &length_at);
        write_method(w, s);
        write_collapses(w, s);
        write_positions(w, s);
        end_section(w, length_at);
    }
    for (size_t i = 0; i < file.sequences.size(); ++i) {
        if (!file.sequences[i].has_wedges()) continue;
        begin_section(w, kTagSequenceWedges, &length_at);
        write_sequence_wedges(w, uint32_t(i), file.sequences[i]);
        end_section(w, length_at);
        if (!file.sequences[i].sets_values()) continue;
        begin_section(w, kTagSequenceValues, &length_at);
        write_sequence_values(w, uint32_t(i), file.sequences[i]);
        end_section(w, length_at);
    }
    for (size_t i = 0; i < file.sequences.size(); ++i) {
        if (!file.sequences[i].measured()) continue;
        begin_section(w, kTagMeasured, &length_at);
        w.pod(uint32_t(i));
        write_measured(w, file.sequences[i]);
        end_section(w, length_at);
        const ProgressiveSequence& s = file.sequences[i];
        // the normal and the texture deviation, each where the sequence has it
        auto readings = [&](const char tag[4], const std::vector<float>& max, const std::vector<float>& mean) {
            if (max.size() != s.measured_levels.size() || mean.size() != s.measured_levels.size()) return;
            begin_section(w, tag, &length_at);
            w.pod(uint32_t(i));
            w.array(max);
            w.array(mean);
            end_section(w, length_at);
        };
        readings(kTagNormalDeviation, s.measured_normal_max, s.measured_normal_mean);
        readings(kTagTextureDeviation, s.measured_texture_max, s.measured_texture_mean);
    }
    if (!file.parts.empty()) {
        begin_section(w, kTagScene, &length_at);
        w.pod(file.source_size);
        w.pod(file.source_checksum);
        w.pod(uint32_t(file.parts.size()));
        end_section(w, length_at);
    }
    for (const ScenePart& part : file.parts) {
        LodFile sub;
        sub.base = part.base;
        sub.filter = part.filter;
        sub.sequences = part.sequences;
        std::string inner = encode_lodseq(sub);
        begin_section(w, kTagScenePart, &length_at);
        w.pod(part.mesh);
        w.pod(uint64_t(inner.size()));
        w.bytes += inner;
        end_section(w, length_at);
    }
    uint64_t checksum = fnv1a(w.bytes.data(), w.bytes.size());
    w.pod(checksum);
    return w.bytes;
}

// Whether a version 6-8 body holds a section with `tag` (walks the section headers only).
bool has_section(const std::string& bytes, size_t body, const char tag[4]) {
    size_t pos = 12;
    while (pos + 12 <= body) {
        uint64_t length;
        std::memcpy(&length, bytes.data() + pos + 4, 8);
        if (std::memcmp(bytes.data() + pos, tag, 4) == 0) return true;
        if (length > body - pos - 12) return false;
        pos += 12 + size_t(length);
    }
    return false;
}

uint64_t file_checksum(const std::string& bytes) { return fnv1a(bytes.data(), bytes.size()); }

namespace {

LodFile decode_impl(const std::string& bytes, const std::string& name, bool nested) {
    if (bytes.size() < 8 || std::memcmp(bytes.data(), kMagic, 8) != 0)
        throw InputError(name, "not a .lodseq file (bad magic)");
    if (bytes.size() < 8 + 4 + 8) throw InputError(name, "damaged .lodseq: truncated header");
    uint32_t version;
    std::memcpy(&version, bytes.data() + 8, 4);
    if (version < kOldestVersion || version > kVersion)
        throw InputError(name, ".lodseq version " + std::to_string(version) + " is not supported (this lodlab reads " +
                                   std::to_string(kOldestVersion) + " to " + std::to_string(kVersion) + ")");
    size_t body = bytes.size() - 8;
    uint64_t stored;
    std::memcpy(&stored, bytes.data() + body, 8);
    if (fnv1a(bytes.data(), body) != stored)
        throw InputError(name, "damaged .lodseq: checksum mismatch (truncated or corrupted)");

    Reader rd(bytes, body, name);
    rd.pod<uint64_t>("magic");
    rd.pod<uint32_t>("version");
    LodFile file =
        version == 5 ? decode_v5(rd) : decode_v6(rd, has_section(bytes, body, kTagAttributes), version, nested, name);
    if (rd.position() != body) rd.fail("trailing bytes");
    return file;
}

} // namespace

LodFile decode_lodseq(const std::string& bytes, const std::string& name) { return decode_impl(bytes, name, false); }

void write_lodseq(const std::string& path, const LodFile& file) { write_file_atomic(path, encode_lodseq(file)); }

LodFile read_lodseq(const std::string& path) { return decode_lodseq(read_file(path), path); }

bool is_lodseq_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    char buf[8];
    return in.read(buf, 8) && std::memcmp(buf, kMagic, 8) == 0;
}

} // namespace lod
