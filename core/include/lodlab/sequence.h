// lodlab core: the progressive sequence (docs/engine.md, the sequence), its replay, and the .lodseq file.
//
// Layout, so that replay costs only what changes:
//  - vertices are permuted into reverse removal order: level k uses vertices [0, n - k);
//    collapse i removes vertex n - 1 - i;
//  - triangles are permuted so that those that vanish first are last: a level is a prefix
//    of the index buffer;
//  - per collapse, the corners (3 * slot + c) that switch from the removed vertex to its
//    target, CSR-compressed; for pure QEM also the target's position before and after.
#pragma once

#include "lodlab/measures.h"
#include "lodlab/mesh.h"
#include "lodlab/simplify.h"

#include <string>

namespace lod {

struct ProgressiveSequence {
    MethodDescriptor method;
    std::array<double, kMeasureCount> ratios{}; ///< r_m used by the engine
    uint32_t vertex_count = 0;                  ///< of the base mesh
    uint32_t triangle_count = 0;                ///< of the base mesh
    std::vector<uint32_t> vertex_order;         ///< new id -> base vertex id (size vertex_count)
    std::vector<uint32_t> triangle_order;       ///< slot -> base triangle id (size triangle_count)
    std::vector<uint32_t> target;               ///< per collapse: target vertex (new id)
    std::vector<uint32_t> corner_offsets;       ///< CSR, size collapse_count + 1
    std::vector<uint32_t> corners;              ///< slot corners 3 * slot + c
    std::vector<uint32_t> triangles_after;      ///< per collapse: live triangles (prefix) afterwards
    std::vector<float> error;                   ///< per collapse: conservative error of the level,
                                                ///< relative to the bounding-box diagonal
    std::vector<float> deviation;               ///< per collapse: estimated deviation (not a bound),
                                                ///< relative to the diagonal; drives automatic LOD
    /// Measured error (lodlab/level_error.h): Metro's sampled symmetric distance between the
    /// base mesh and a few levels, relative to the diagonal. Empty when not measured.
    std::vector<uint32_t> measured_levels; ///< increasing, each in [1, collapse_count()]
    std::vector<float> measured_max;       ///< sampled Hausdorff distance at each measured level
    std::vector<float> measured_mean;      ///< mean distance at each measured level
    /// Normal deviation at each measured level, degrees (level_error.h): largest and mean
    /// angle between the base's shading normals and the level's. Empty in older files.
    std::vector<float> measured_normal_max, measured_normal_mean;
    /// Texture deviation at each measured level, relative to the diagonal (level_error.h): the
    /// largest and mean distance between the level's and the base's points of one texture
    /// coordinate. Empty without texture coordinates, and in older files.
    std::vector<float> measured_texture_max, measured_texture_mean;
    /// Derived from the readings (derive_level_errors; not stored): per collapse, non-decreasing.
    std::vector<float> lod_max, lod_mean;
    std::vector<float> positions_before; ///< 3 per collapse (pure QEM), target's old position
    std::vector<float> positions_after;  ///< 3 per collapse (pure QEM), target's new position
    double build_seconds = 0;            ///< wall time of the build; 0 for a sequence read from a .lodseq
    /// With attributes (Mesh::wedges; docs/attributes.md), the wedges laid out like the vertices:
    /// sorted by their vertex's new id, so level k uses wedges [0, wedge_offsets[n - k]).
    std::vector<uint32_t> wedge_order;   ///< new wedge id -> base wedge id
    std::vector<uint32_t> wedge_offsets; ///< per new vertex id, CSR (size vertex_count + 1)
    std::vector<uint32_t> wedge_target;  ///< per new wedge id: the wedge it maps onto when its vertex goes
    std::vector<uint32_t> corner_wedges; ///< parallel to corners: the wedge (new id) the corner held before
    /// Pure QEM with attributes: the values the attribute quadric gave the target's wedges
    /// (docs/attributes.md, the attribute quadric), per collapse CSR over value_wedges (new wedge
    /// ids), value_stride floats per entry: the normal, texture coordinate and colour the base
    /// has, in that order. values_before holds what each wedge had, for replay backwards.
    uint32_t value_stride = 0;
    std::vector<uint32_t> value_offsets; ///< size collapse_count + 1, or empty
    std::vector<uint32_t> value_wedges;
    std::vector<float> values_before;
    std::vector<float> values_after;

    size_t collapse_count() const { return target.size(); }
    bool moves_vertices() const { return !positions_after.empty(); }
    bool has_wedges() const { return !wedge_order.empty(); }
    bool sets_values() const { return !value_offsets.empty(); }
    /// Wedges of level k (those of its vertices); 0 without attributes.
    uint32_t level_wedge_count(size_t k) const { return has_wedges() ? wedge_offsets[level_vertex_count(k)] : 0; }
    /// Vertices and triangles of level k (k collapses applied), 0 <= k <= collapse_count().
    uint32_t level_vertex_count(size_t k) const { return vertex_count - uint32_t(k); }
    uint32_t level_triangle_count(size_t k) const { return k == 0 ? triangle_count : triangles_after[k - 1]; }
    float level_error(size_t k) const { return k == 0 ? 0.0f : error[k - 1]; }
    float level_deviation(size_t k) const { return k == 0 ? 0.0f : deviation[k - 1]; }
    bool measured() const { return !measured_levels.empty(); }
    /// Level for "remove P % of the vertices" (paper Fig. 17: 90 % of 2903 -> 2612): floor(P n / 100),
    /// capped at collapse_count().
    size_t level_for_percent(double percent) const;
    /// The first (finest) level with at most `faces` triangles; when no level
    /// goes that low, the last one.
    size_t level_for_faces(size_t faces) const;
};

/// Lays a trace out as a progressive sequence.
ProgressiveSequence build_sequence(const Mesh& base, const CollapseTrace& trace, const MethodDescriptor& method);

/// Fills seq->corner_offsets and seq->corners from the base mesh, the two orders, the targets
/// and the triangle counts: collapse i switches, of the triangles live after it, every corner
/// that holds its removed vertex, in increasing order (docs/lodseq.md, what is derived on load).
/// The orders must be permutations and each target below its removed vertex. Returns what makes
/// the layout one the engine cannot have written (a live triangle left holding its target twice,
/// a collapse that moves more triangles than a fan holds), or an empty string.
std::string derive_corners(const Mesh& base, ProgressiveSequence* seq);

/// With attributes: fills seq->wedge_order and seq->wedge_offsets, the base's wedges grouped by
/// their vertices' new ids, each vertex's in the base's order (docs/attributes.md). The vertex
/// order must be a permutation.
void derive_wedge_layout(const Mesh& base, ProgressiveSequence* seq);

/// Pure QEM: fills seq->positions_before from the base's positions and positions_after, replayed
/// in order (where each collapse's target was before it moved).
void derive_positions_before(const Mesh& base, ProgressiveSequence* seq);

/// Pure QEM with attributes: fills seq->values_before from the base's values and
/// values_after, replayed in order (what each wedge held before its collapse set it).
void derive_values_before(const Mesh& base, ProgressiveSequence* seq);

/// Runs the engine to the end and lays the result out.
ProgressiveSequence build_sequence(const Mesh& base, const SimplifyOptions& options);

/// Positions and indices of the base mesh in the sequence's order (level 0); with attributes
/// and `wedge_indices`, also each corner's wedge in the sequence's wedge order.
void initial_buffers(const Mesh& base, const ProgressiveSequence& seq, std::vector<float>* positions,
                     std::vector<uint32_t>* indices, std::vector<uint32_t>* wedge_indices = nullptr);

/// Moves between any two levels touching only what changes (docs/engine.md, the sequence).
class Replayer {
public:
    Replayer(const Mesh& base, const ProgressiveSequence& seq);

    /// Applies or undoes |level - current| records. Returns the number of records touched.
    size_t set_level(size_t level);
    size_t level() const { return level_; }
    const std::vector<float>& positions() const { return positions_; }
    /// Full index buffer; the first 3 * triangle_count() entries are the current level.
    const std::vector<uint32_t>& indices() const { return indices_; }
    uint32_t vertex_count() const { return seq_->level_vertex_count(level_); }
    uint32_t triangle_count() const { return seq_->level_triangle_count(level_); }
    float error() const { return seq_->level_error(level_); }
    /// Range of index entries [begin, end) written since the last clear_dirty(); empty when begin >= end.
    size_t dirty_index_begin() const { return dirty_begin_; }
    size_t dirty_index_end() const { return dirty_end_; }
    /// With attributes: per corner of indices(), its wedge (ProgressiveSequence::wedge_order
    /// numbering); the same dirty range applies. Empty without attributes.
    const std::vector<uint32_t>& wedge_indices() const { return wedge_indices_; }
    uint32_t wedge_count() const { return seq_->level_wedge_count(level_); }
    /// Same for vertices whose positions changed (pure QEM only).
    size_t dirty_vertex_begin() const { return dirty_vbegin_; }
    size_t dirty_vertex_end() const { return dirty_vend_; }
    /// Pure QEM with attributes: per wedge (wedge_order numbering), its current values
    /// (ProgressiveSequence::value_stride each), and the range of wedges whose values changed
    /// since the last clear_dirty(). Empty otherwise.
    const std::vector<float>& wedge_values() const { return wedge_values_; }
    size_t dirty_wedge_begin() const { return dirty_wbegin_; }
    size_t dirty_wedge_end() const { return dirty_wend_; }
    void clear_dirty();
    /// The current level as a compact mesh, with its wedges' attributes and the materials.
    Mesh mesh() const;

private:
    const Mesh* base_;
    const ProgressiveSequence* seq_;
    std::vector<float> positions_;
    std::vector<uint32_t> indices_;
    std::vector<uint32_t> wedge_indices_;
    std::vector<float> wedge_values_;
    size_t level_ = 0;
    size_t dirty_begin_ = SIZE_MAX, dirty_end_ = 0, dirty_vbegin_ = SIZE_MAX, dirty_vend_ = 0;
    size_t dirty_wbegin_ = SIZE_MAX, dirty_wend_ = 0;
};

/// Geomorphs (Hoppe 1996, §4.2): for each vertex of level `fine`, the vertex of the coarser level
/// `coarse` that it has been collapsed into by then (itself where it survives); with `wedges`,
/// the same for each wedge of `fine` (its vertex's collapses map it through wedge_target). Level
/// `fine` drawn with every vertex moved onto its ancestor's position at `coarse` is level `coarse`
/// plus triangles of zero area, so sliding each vertex from one to the other morphs the one level
/// into the other. O(wedges of `fine`). fine <= coarse <= collapse_count().
void level_ancestors(const ProgressiveSequence& seq, size_t fine, size_t coarse, std::vector<uint32_t>* vertices,
                     std::vector<uint32_t>* wedges = nullptr);

/// The level of `seq` as a compact mesh (one-shot; no Replayer kept).
Mesh extract_level(const Mesh& base, const ProgressiveSequence& seq, size_t level);

} // namespace lod
