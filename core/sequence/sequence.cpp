// lodlab core: progressive sequence layout and replay (docs/engine.md).
#include "lodlab/sequence.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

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
    seq.corner_offsets.assign(trace.corner_offsets.begin(), trace.corner_offsets.end());
    seq.corners.resize(trace.corners.size());
    for (size_t i = 0; i < k; ++i) {
        seq.target[i] = new_id[trace.target_vertex[i]];
        seq.triangles_after[i] = f - trace.dead_offsets[i + 1];
    }
    for (size_t c = 0; c < trace.corners.size(); ++c) {
        uint32_t t = trace.corners[c] / 3, corner = trace.corners[c] % 3;
        seq.corners[c] = 3 * slot[t] + corner;
    }
    if (!trace.new_position.empty()) {
        std::vector<float> current(base.positions);
        seq.positions_before.resize(3 * k);
        seq.positions_after.resize(3 * k);
        for (size_t i = 0; i < k; ++i) {
            uint32_t w = trace.target_vertex[i];
            for (int c = 0; c < 3; ++c) {
                seq.positions_before[3 * i + c] = current[3 * w + c];
                seq.positions_after[3 * i + c] = trace.new_position[3 * i + c];
                current[3 * w + c] = trace.new_position[3 * i + c];
            }
        }
    }
    if (seq.corner_offsets.empty()) seq.corner_offsets.push_back(0);
    return seq;
}

ProgressiveSequence build_sequence(const Mesh& base, const SimplifyOptions& options) {
    return build_sequence(base, simplify(base, options), options.method);
}

void initial_buffers(const Mesh& base, const ProgressiveSequence& seq, std::vector<float>* positions,
                     std::vector<uint32_t>* indices) {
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
}

// ===========================================================================================
// Replay
// ===========================================================================================

Replayer::Replayer(const Mesh& base, const ProgressiveSequence& seq) : seq_(&seq) {
    initial_buffers(base, seq, &positions_, &indices_);
}

void Replayer::clear_dirty() {
    dirty_begin_ = dirty_vbegin_ = SIZE_MAX;
    dirty_end_ = dirty_vend_ = 0;
}

size_t Replayer::set_level(size_t level) {
    const ProgressiveSequence& s = *seq_;
    level = std::min(level, s.collapse_count());
    size_t touched = 0;
    const uint32_t* offsets = s.corner_offsets.data();
    const uint32_t* corners = s.corners.data();
    uint32_t* idx = indices_.data();
    bool moves = s.moves_vertices();
    size_t lo = dirty_begin_, hi = dirty_end_;
    while (level_ < level) { // apply record level_
        size_t i = level_;
        uint32_t w = s.target[i];
        for (uint32_t c = offsets[i]; c < offsets[i + 1]; ++c) {
            idx[corners[c]] = w;
            lo = std::min<size_t>(lo, corners[c]);
            hi = std::max<size_t>(hi, corners[c] + 1);
        }
        if (moves) {
            std::memcpy(&positions_[3 * size_t(w)], &s.positions_after[3 * i], 12);
            dirty_vbegin_ = std::min<size_t>(dirty_vbegin_, w);
            dirty_vend_ = std::max<size_t>(dirty_vend_, w + 1);
        }
        ++level_;
        ++touched;
    }
    while (level_ > level) { // undo record level_ - 1
        size_t i = level_ - 1;
        uint32_t v = s.vertex_count - 1 - uint32_t(i);
        for (uint32_t c = offsets[i]; c < offsets[i + 1]; ++c) {
            idx[corners[c]] = v;
            lo = std::min<size_t>(lo, corners[c]);
            hi = std::max<size_t>(hi, corners[c] + 1);
        }
        if (moves) {
            uint32_t w = s.target[i];
            std::memcpy(&positions_[3 * size_t(w)], &s.positions_before[3 * i], 12);
            dirty_vbegin_ = std::min<size_t>(dirty_vbegin_, w);
            dirty_vend_ = std::max<size_t>(dirty_vend_, w + 1);
        }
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
    return m;
}

Mesh extract_level(const Mesh& base, const ProgressiveSequence& seq, size_t level) {
    Replayer r(base, seq);
    r.set_level(level);
    return r.mesh();
}

} // namespace lod
