// lodlab core: progressive sequence layout and replay (docs/engine.md).
#include "lodlab/sequence.h"
#include "lodlab/classify.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

namespace lod {

// ===========================================================================================
// Levels
// ===========================================================================================

size_t ProgressiveSequence::level_for_percent(double percent) const {
    percent = std::max(0.0, std::min(100.0, percent));
    // floor with a little slack so that 90 % of 2903 (2612.7) gives 2612 and 50 % of 2 gives 1
    size_t k = collapses_for_percent(percent, vertex_count);
    return std::min(k, collapse_count());
}

size_t ProgressiveSequence::level_for_faces(size_t faces) const {
    if (faces >= triangle_count) return 0;
    // triangles_after is non-increasing: first level with at most `faces` triangles
    auto it =
        std::lower_bound(triangles_after.begin(), triangles_after.end(), uint32_t(std::min<size_t>(faces, UINT32_MAX)),
                         [](uint32_t a, uint32_t b) { return a > b; });
    if (it == triangles_after.end()) return collapse_count();
    return size_t(it - triangles_after.begin()) + 1;
}

// ===========================================================================================
// Layout
// ===========================================================================================

namespace {

// Wedge i's values in the layout of ProgressiveSequence::value_stride: normal, uv, colour (those present).
void base_values(const Mesh& base, uint32_t i, float* out) {
    const Wedges& w = base.wedges;
    if (!w.normal.empty()) out = std::copy_n(&w.normal[3 * size_t(i)], 3, out);
    if (!w.uv.empty()) out = std::copy_n(&w.uv[2 * size_t(i)], 2, out);
    if (!w.color.empty()) std::copy_n(&w.color[4 * size_t(i)], 4, out);
}

// Every wedge's values at level 0, by new wedge id (value_stride each).
std::vector<float> level0_values(const Mesh& base, const ProgressiveSequence& seq) {
    const size_t m = seq.value_stride;
    std::vector<float> value(m * seq.wedge_order.size());
    for (size_t i = 0; i < seq.wedge_order.size(); ++i)
        base_values(base, seq.wedge_order[i], &value[m * i]);
    return value;
}

// The wedges in the order of their vertices' new ids (docs/attributes.md), the map of each onto
// its target, and for each corner a collapse switches the wedge it held before: replayed from
// the trace's per-wedge targets, in the collapses' order.
void layout_wedges(const Mesh& base, const CollapseTrace& trace, const std::vector<uint32_t>& slot,
                   ProgressiveSequence* seq) {
    const Wedges& w = base.wedges;
    const uint32_t nw = uint32_t(w.count());
    derive_wedge_layout(base, seq);
    std::vector<uint32_t> new_wedge(nw);
    for (uint32_t i = 0; i < nw; ++i)
        new_wedge[seq->wedge_order[i]] = i;
    seq->wedge_target.assign(nw, UINT32_MAX);
    for (uint32_t i = 0; i < nw && i < trace.wedge_target.size(); ++i)
        if (trace.wedge_target[i] != UINT32_MAX) seq->wedge_target[new_wedge[i]] = new_wedge[trace.wedge_target[i]];
    // replay the corners' wedges to learn what each switched corner held
    std::vector<uint32_t> current(w.corner.size());
    for (size_t t = 0; t < base.triangle_count(); ++t)
        for (int c = 0; c < 3; ++c)
            current[3 * size_t(slot[t]) + c] = new_wedge[w.corner[3 * t + c]];
    seq->corner_wedges.resize(seq->corners.size());
    for (size_t j = 0; j < seq->corners.size(); ++j) {
        uint32_t& wedge = current[seq->corners[j]];
        seq->corner_wedges[j] = wedge;
        wedge = seq->wedge_target[wedge];
    }
    if (trace.value_offsets.empty()) return;
    // the attribute quadric's values, in the new wedge ids; what each replaced follows from them
    seq->value_stride = trace.value_stride;
    seq->value_offsets = trace.value_offsets;
    seq->value_wedges.resize(trace.value_wedges.size());
    for (size_t j = 0; j < trace.value_wedges.size(); ++j)
        seq->value_wedges[j] = new_wedge[trace.value_wedges[j]];
    seq->values_after = trace.new_values;
    derive_values_before(base, seq);
}

} // namespace

void derive_wedge_layout(const Mesh& base, ProgressiveSequence* seq) {
    const Wedges& w = base.wedges;
    const uint32_t n = seq->vertex_count, nw = uint32_t(w.count());
    std::vector<uint32_t> new_id(n);
    for (uint32_t i = 0; i < n; ++i)
        new_id[seq->vertex_order[i]] = i;
    seq->wedge_offsets.assign(size_t(n) + 1, 0);
    for (uint32_t i = 0; i < nw; ++i)
        ++seq->wedge_offsets[new_id[w.vertex[i]] + 1];
    for (uint32_t v = 0; v < n; ++v)
        seq->wedge_offsets[v + 1] += seq->wedge_offsets[v];
    std::vector<uint32_t> fill(seq->wedge_offsets.begin(), seq->wedge_offsets.end() - 1);
    seq->wedge_order.assign(nw, 0);
    for (uint32_t i = 0; i < nw; ++i) // stable: a vertex's wedges keep their order
        seq->wedge_order[fill[new_id[w.vertex[i]]]++] = i;
}

void derive_positions_before(const Mesh& base, ProgressiveSequence* seq) {
    const size_t k = seq->collapse_count();
    std::vector<float> current(3 * size_t(seq->vertex_count)); // per new vertex id, as replay reaches it
    for (uint32_t i = 0; i < seq->vertex_count; ++i)
        std::memcpy(&current[3 * size_t(i)], &base.positions[3 * size_t(seq->vertex_order[i])], 12);
    seq->positions_before.resize(3 * k);
    for (size_t i = 0; i < k; ++i) {
        float* at = &current[3 * size_t(seq->target[i])];
        std::memcpy(&seq->positions_before[3 * i], at, 12);
        std::memcpy(at, &seq->positions_after[3 * i], 12);
    }
}

void derive_values_before(const Mesh& base, ProgressiveSequence* seq) {
    const size_t m = seq->value_stride;
    std::vector<float> value = level0_values(base, *seq); // per new wedge id, as replay reaches it
    seq->values_before.resize(seq->values_after.size());
    for (size_t j = 0; j < seq->value_wedges.size(); ++j) {
        float* x = &value[m * seq->value_wedges[j]];
        std::memcpy(&seq->values_before[m * j], x, 4 * m);
        std::memcpy(x, &seq->values_after[m * j], 4 * m);
    }
}

std::string derive_corners(const Mesh& base, ProgressiveSequence* seq) {
    ProgressiveSequence& s = *seq;
    const uint32_t n = s.vertex_count, none = UINT32_MAX;
    const uint64_t k = s.collapse_count();
    std::vector<float> pos;
    std::vector<uint32_t> idx;
    initial_buffers(base, s, &pos, &idx);
    pos = std::vector<float>();
    // per vertex, a singly linked list of the corners that hold it
    std::vector<uint32_t> head(n, none), next(idx.size());
    for (size_t c = idx.size(); c-- > 0;) {
        next[c] = head[idx[c]];
        head[idx[c]] = uint32_t(c);
    }
    s.corner_offsets.assign(1, 0);
    s.corner_offsets.reserve(k + 1);
    s.corners.clear();
    for (uint64_t i = 0; i < k; ++i) {
        const uint32_t removed = n - 1 - uint32_t(i), target = s.target[i], live = 3 * s.triangles_after[i];
        const size_t begin = s.corners.size();
        for (uint32_t c = head[removed], after; c != none; c = after) {
            after = next[c];
            if (c >= live) continue; // its triangle has vanished, in this collapse or before
            const uint32_t* t = &idx[c - c % 3];
            if (t[0] == target || t[1] == target || t[2] == target)
                return "collapse " + std::to_string(i) + " leaves a triangle holding its target twice";
            if (s.corners.size() - begin == 2 * kMaxFanTriangles)
                return "collapse " + std::to_string(i) + " moves more triangles than a fan holds";
            idx[c] = target;
            next[c] = head[target];
            head[target] = c;
            s.corners.push_back(c);
        }
        head[removed] = none;
        // few: insertion sort
        for (size_t j = begin + 1; j < s.corners.size(); ++j)
            for (size_t m = j; m > begin && s.corners[m - 1] > s.corners[m]; --m)
                std::swap(s.corners[m - 1], s.corners[m]);
        s.corner_offsets.push_back(uint32_t(s.corners.size()));
    }
    return {};
}

ProgressiveSequence build_sequence(const Mesh& base, const CollapseTrace& trace, const MethodDescriptor& method) {
    ProgressiveSequence seq;
    seq.method = method;
    seq.ratios = trace.ratios;
    seq.build_seconds = trace.seconds;
    uint32_t n = uint32_t(base.vertex_count());
    uint32_t f = uint32_t(base.triangle_count());
    seq.vertex_count = n;
    seq.triangle_count = f;
    size_t k = trace.collapse_count();

    // Vertices: never-removed first (base order), then the removed ones in reverse order.
    std::vector<uint32_t> new_id(n, UINT32_MAX);
    for (size_t i = 0; i < k; ++i)
        new_id[trace.removed_vertex[i]] = uint32_t(n - 1 - i);
    seq.vertex_order.assign(n, 0);
    uint32_t next = 0;
    for (uint32_t v = 0; v < n; ++v)
        if (new_id[v] == UINT32_MAX) new_id[v] = next++;
    for (uint32_t v = 0; v < n; ++v)
        seq.vertex_order[new_id[v]] = v;

    // Triangles: never-dying first (base order), then by death time, latest first.
    std::vector<uint32_t> slot(f, UINT32_MAX);
    // collapse i's dead triangles occupy [f - dead_offsets[i+1], f - dead_offsets[i])
    for (size_t i = 0; i < k; ++i) {
        uint32_t begin = trace.dead_offsets[i], end = trace.dead_offsets[i + 1];
        for (uint32_t j = begin; j < end; ++j)
            slot[trace.dead_triangles[j]] = f - 1 - j;
    }
    next = 0;
    for (uint32_t t = 0; t < f; ++t)
        if (slot[t] == UINT32_MAX) slot[t] = next++;
    seq.triangle_order.assign(f, 0);
    for (uint32_t t = 0; t < f; ++t)
        seq.triangle_order[slot[t]] = t;

    seq.target.resize(k);
    seq.triangles_after.resize(k);
    seq.error.assign(trace.error.begin(), trace.error.end());
    seq.deviation.assign(trace.deviation.begin(), trace.deviation.end());
    for (size_t i = 0; i < k; ++i) {
        seq.target[i] = new_id[trace.target_vertex[i]];
        seq.triangles_after[i] = f - trace.dead_offsets[i + 1];
    }
    // the corners each collapse switches follow from the rest, as a .lodseq reader derives them
    std::string problem = derive_corners(base, &seq);
    if (!problem.empty()) throw std::logic_error("build_sequence: " + problem);
    if (!trace.new_position.empty()) {
        seq.positions_after = trace.new_position;
        derive_positions_before(base, &seq);
    }
    if (base.has_attributes()) layout_wedges(base, trace, slot, &seq);
    return seq;
}

ProgressiveSequence build_sequence(const Mesh& base, const SimplifyOptions& options) {
    return build_sequence(base, simplify(base, options), options.method);
}

void initial_buffers(const Mesh& base, const ProgressiveSequence& seq, std::vector<float>* positions,
                     std::vector<uint32_t>* indices, std::vector<uint32_t>* wedge_indices) {
    uint32_t n = seq.vertex_count, f = seq.triangle_count;
    std::vector<uint32_t> new_id(n);
    for (uint32_t i = 0; i < n; ++i)
        new_id[seq.vertex_order[i]] = i;
    positions->resize(size_t(3) * n);
    for (uint32_t i = 0; i < n; ++i)
        std::memcpy(&(*positions)[3 * size_t(i)], &base.positions[3 * size_t(seq.vertex_order[i])], 12);
    indices->resize(size_t(3) * f);
    for (uint32_t s = 0; s < f; ++s)
        for (int c = 0; c < 3; ++c)
            (*indices)[3 * size_t(s) + c] = new_id[base.indices[3 * size_t(seq.triangle_order[s]) + c]];
    if (!wedge_indices || !seq.has_wedges() || !base.has_attributes()) return;
    std::vector<uint32_t> new_wedge(seq.wedge_order.size());
    for (uint32_t i = 0; i < seq.wedge_order.size(); ++i)
        new_wedge[seq.wedge_order[i]] = i;
    wedge_indices->resize(size_t(3) * f);
    for (uint32_t s = 0; s < f; ++s)
        for (int c = 0; c < 3; ++c)
            (*wedge_indices)[3 * size_t(s) + c] = new_wedge[base.wedges.corner[3 * size_t(seq.triangle_order[s]) + c]];
}

// ===========================================================================================
// Replay
// ===========================================================================================

Replayer::Replayer(const Mesh& base, const ProgressiveSequence& seq) : base_(&base), seq_(&seq) {
    initial_buffers(base, seq, &positions_, &indices_, &wedge_indices_);
    if (seq.sets_values() && base.has_attributes()) wedge_values_ = level0_values(base, seq);
}

void Replayer::clear_dirty() {
    dirty_begin_ = dirty_vbegin_ = dirty_wbegin_ = SIZE_MAX;
    dirty_end_ = dirty_vend_ = dirty_wend_ = 0;
}

size_t Replayer::set_level(size_t level) {
    const ProgressiveSequence& s = *seq_;
    level = std::min(level, s.collapse_count());
    size_t touched = 0;
    const uint32_t* offsets = s.corner_offsets.data();
    const uint32_t* corners = s.corners.data();
    uint32_t* idx = indices_.data();
    bool moves = s.moves_vertices();
    uint32_t* wedge = wedge_indices_.empty() ? nullptr : wedge_indices_.data();
    const uint32_t* before = s.corner_wedges.data();
    const uint32_t* wedge_target = s.wedge_target.data();
    size_t lo = dirty_begin_, hi = dirty_end_;
    const bool values = !wedge_values_.empty();
    const size_t m = s.value_stride;
    // collapse i's wedge values: `after` going forwards, `before` going back
    auto set_values = [&](size_t i, const std::vector<float>& from) {
        for (uint32_t j = s.value_offsets[i]; j < s.value_offsets[i + 1]; ++j) {
            uint32_t x = s.value_wedges[j];
            std::memcpy(&wedge_values_[m * x], &from[m * j], 4 * m);
            dirty_wbegin_ = std::min<size_t>(dirty_wbegin_, x);
            dirty_wend_ = std::max<size_t>(dirty_wend_, size_t(x) + 1);
        }
    };
    while (level_ < level) { // apply record level_
        size_t i = level_;
        uint32_t w = s.target[i];
        for (uint32_t c = offsets[i]; c < offsets[i + 1]; ++c) {
            idx[corners[c]] = w;
            if (wedge) wedge[corners[c]] = wedge_target[before[c]];
            lo = std::min<size_t>(lo, corners[c]);
            hi = std::max<size_t>(hi, corners[c] + 1);
        }
        if (moves) {
            std::memcpy(&positions_[3 * size_t(w)], &s.positions_after[3 * i], 12);
            dirty_vbegin_ = std::min<size_t>(dirty_vbegin_, w);
            dirty_vend_ = std::max<size_t>(dirty_vend_, w + 1);
        }
        if (values) set_values(i, s.values_after);
        ++level_;
        ++touched;
    }
    while (level_ > level) { // undo record level_ - 1
        size_t i = level_ - 1;
        uint32_t v = s.vertex_count - 1 - uint32_t(i);
        for (uint32_t c = offsets[i]; c < offsets[i + 1]; ++c) {
            idx[corners[c]] = v;
            if (wedge) wedge[corners[c]] = before[c];
            lo = std::min<size_t>(lo, corners[c]);
            hi = std::max<size_t>(hi, corners[c] + 1);
        }
        if (moves) {
            uint32_t w = s.target[i];
            std::memcpy(&positions_[3 * size_t(w)], &s.positions_before[3 * i], 12);
            dirty_vbegin_ = std::min<size_t>(dirty_vbegin_, w);
            dirty_vend_ = std::max<size_t>(dirty_vend_, w + 1);
        }
        if (values) set_values(i, s.values_before);
        --level_;
        ++touched;
    }
    dirty_begin_ = lo;
    dirty_end_ = hi;
    return touched;
}

Mesh Replayer::mesh() const {
    Mesh m;
    m.positions.assign(positions_.begin(), positions_.begin() + 3 * size_t(vertex_count()));
    m.indices.assign(indices_.begin(), indices_.begin() + 3 * size_t(triangle_count()));
    if (wedge_indices_.empty()) return m;
    // the level's wedges are a prefix of the sequence's wedge order; each keeps its values
    const ProgressiveSequence& s = *seq_;
    const Wedges& bw = base_->wedges;
    Wedges& w = m.wedges;
    uint32_t nw = wedge_count(), nv = vertex_count();
    w.vertex.resize(nw);
    for (uint32_t v = 0; v < nv; ++v)
        for (uint32_t i = s.wedge_offsets[v]; i < s.wedge_offsets[v + 1]; ++i)
            w.vertex[i] = v;
    auto copy = [&](const std::vector<float>& from, std::vector<float>& to, size_t k) {
        if (from.empty()) return;
        to.resize(k * nw);
        for (uint32_t i = 0; i < nw; ++i)
            std::memcpy(&to[k * i], &from[k * size_t(s.wedge_order[i])], 4 * k);
    };
    copy(bw.normal, w.normal, 3);
    copy(bw.uv, w.uv, 2);
    copy(bw.color, w.color, 4);
    if (!wedge_values_.empty()) { // the attribute quadric's values, where QEM set them
        const size_t stride = s.value_stride;
        for (uint32_t i = 0; i < nw; ++i) {
            const float* x = &wedge_values_[stride * i];
            if (!w.normal.empty()) std::memcpy(&w.normal[3 * size_t(i)], x, 12), x += 3;
            if (!w.uv.empty()) std::memcpy(&w.uv[2 * size_t(i)], x, 8), x += 2;
            if (!w.color.empty()) std::memcpy(&w.color[4 * size_t(i)], x, 16);
        }
    }
    if (!bw.material.empty()) {
        w.material.resize(nw);
        for (uint32_t i = 0; i < nw; ++i)
            w.material[i] = bw.material[s.wedge_order[i]];
    }
    if (!bw.source.empty()) {
        w.source.resize(nw);
        for (uint32_t i = 0; i < nw; ++i)
            w.source[i] = bw.source[s.wedge_order[i]];
    }
    w.corner.assign(wedge_indices_.begin(), wedge_indices_.begin() + 3 * size_t(triangle_count()));
    m.materials = base_->materials;
    // drop the wedges no corner of this level uses (their corners went with the vanished triangles)
    std::vector<uint32_t> remap(nw, UINT32_MAX);
    for (uint32_t c : w.corner)
        remap[c] = 0;
    uint32_t next = 0;
    for (uint32_t i = 0; i < nw; ++i) {
        if (remap[i] == UINT32_MAX) continue;
        remap[i] = next;
        w.vertex[next] = w.vertex[i];
        if (!w.normal.empty()) std::memmove(&w.normal[3 * size_t(next)], &w.normal[3 * size_t(i)], 12);
        if (!w.uv.empty()) std::memmove(&w.uv[2 * size_t(next)], &w.uv[2 * size_t(i)], 8);
        if (!w.color.empty()) std::memmove(&w.color[4 * size_t(next)], &w.color[4 * size_t(i)], 16);
        if (!w.material.empty()) w.material[next] = w.material[i];
        if (!w.source.empty()) w.source[next] = w.source[i];
        ++next;
    }
    w.vertex.resize(next);
    if (!w.normal.empty()) w.normal.resize(3 * size_t(next));
    if (!w.uv.empty()) w.uv.resize(2 * size_t(next));
    if (!w.color.empty()) w.color.resize(4 * size_t(next));
    if (!w.material.empty()) w.material.resize(next);
    if (!w.source.empty()) w.source.resize(next);
    for (uint32_t& c : w.corner)
        c = remap[c];
    return m;
}

void level_ancestors(const ProgressiveSequence& seq, size_t fine, size_t coarse, std::vector<uint32_t>* vertices,
                     std::vector<uint32_t>* wedges) {
    coarse = std::min(coarse, seq.collapse_count());
    fine = std::min(fine, coarse);
    const uint32_t nf = seq.level_vertex_count(fine), nc = seq.level_vertex_count(coarse);
    // collapse i removes vertex n - 1 - i onto target[i], which is alive after it and so has a
    // smaller id: in increasing id order, a removed vertex's target already has its ancestor
    vertices->resize(nf);
    for (uint32_t v = 0; v < nf; ++v)
        (*vertices)[v] = v < nc ? v : (*vertices)[seq.target[seq.vertex_count - 1 - v]];
    if (!wedges) return;
    wedges->clear();
    if (!seq.has_wedges()) return;
    // wedges are sorted by their vertex, and a wedge's target belongs to its vertex's target; a
    // wedge no corner held when its vertex went has no target and follows the vertex's first
    const uint32_t wc = seq.level_wedge_count(coarse);
    wedges->resize(seq.level_wedge_count(fine));
    for (uint32_t v = 0; v < nf; ++v)
        for (uint32_t w = seq.wedge_offsets[v]; w < seq.wedge_offsets[v + 1]; ++w) {
            uint32_t t = seq.wedge_target[w];
            (*wedges)[w] = w < wc ? w : t < w ? (*wedges)[t] : seq.wedge_offsets[(*vertices)[v]];
        }
}

Mesh extract_level(const Mesh& base, const ProgressiveSequence& seq, size_t level) {
    Replayer r(base, seq);
    r.set_level(level);
    return r.mesh();
}

} // namespace lod
