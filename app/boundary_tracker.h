// lodview: the boundary edges of a replayed level, kept up to date from what the replay changed
//. No GL here: GpuMesh turns edges() into line segments.
#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace lodapp {

/// Edges held by exactly one live triangle. The level is the first `live` triangle slots of an
/// index array (3 entries a slot), as lod::Replayer lays it out. Each update compares only the
/// slots in the range that may have changed since the previous one (the replay's dirty range,
/// which can be wide) and re-counts the edges of those that did change, so a small slider step
/// costs a pass of integer compares and a few hash updates instead of a sort of every edge; the
/// first update takes every live slot.
class BoundaryTracker {
public:
    /// Slots [lo, hi) may differ from the previous update (their corners, or whether they are
    /// live); every other slot must be as it was.
    void update(const std::vector<uint32_t>& indices, size_t live, size_t lo, size_t hi);
    /// Each boundary edge as (min vertex << 32 | max vertex).
    const std::unordered_set<uint64_t>& edges() const { return boundary_; }
    /// Slots the last update compared, and those of them it had to re-count (changed corners,
    /// or live on one side only).
    size_t last_slots_visited() const { return visited_; }
    size_t last_slots_changed() const { return changed_; }

private:
    void add(uint32_t a, uint32_t b, int delta);
    std::unordered_map<uint64_t, uint32_t> count_; // live triangles per edge
    std::unordered_set<uint64_t> boundary_;
    std::vector<uint32_t> snapshot_; // the indices as of the previous update
    size_t snapshot_live_ = 0;
    bool first_ = true;
    size_t visited_ = 0, changed_ = 0;
};

} // namespace lodapp
