// lodlab core, internal: triangle adjacency for the collapse engine and the vertex classifier
// (per-vertex incident-triangle lists, rings, union-find).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace lod {
namespace detail {

constexpr uint32_t kNone = UINT32_MAX;

/// Per-vertex list of incident triangles in one arena; a list that outgrows its slot moves to
/// the end of the arena with twice the room (amortised O(1) append, no per-vertex allocation).
/// The slots left behind are reclaimed: when the arena would have to grow while a quarter or more
/// of it is such holes, the lists are packed into a fresh arena first, each with room for half
/// as many again (their order kept, so the engine's walks, and the sequences, are the same),
/// which bounds the arena to a small multiple of what the lists hold.
/// Each corner remembers where it sits in its vertex's list, so removal is O(1) too, even
/// around a vertex of very high valence.
class Adjacency {
public:
    void build(const std::vector<uint32_t>& tri, size_t vertex_count);
    const uint32_t* begin(uint32_t v) const { return &arena_[begin_[v]]; }
    uint32_t count(uint32_t v) const { return count_[v]; }
    /// Adds triangle t, which must already hold v in one corner.
    void append(uint32_t v, uint32_t t);
    /// Removes triangle t, which must still hold v in one corner.
    void remove(uint32_t v, uint32_t t) {
        uint32_t i = where_[corner(t, v)];
        uint32_t last = arena_[begin_[v] + --count_[v]];
        arena_[begin_[v] + i] = last;
        where_[corner(last, v)] = i;
    }
    void clear(uint32_t v) { count_[v] = 0; }
    /// Slots in the arena, lists and holes together (what the compaction bounds).
    size_t arena_size() const { return arena_.size(); }

private:
    size_t corner(uint32_t t, uint32_t v) const {
        const uint32_t* c = &(*tri_)[3 * size_t(t)];
        return 3 * size_t(t) + (c[0] == v ? 0 : c[1] == v ? 1 : 2);
    }
    void grow(uint32_t v); // v's list is full: room for twice as many, moved or compacted
    void compact();
    const std::vector<uint32_t>* tri_ = nullptr;
    size_t holes_ = 0;            // arena slots no list owns any more
    std::vector<uint32_t> begin_; // arena offsets: a 32-bit index, checked where the arena grows
    std::vector<uint32_t> count_, capacity_, where_, arena_;
};

/// A neighbour of a vertex and the number of live triangles on the edge to it.
struct RingEntry {
    uint32_t vertex;
    uint32_t edge_triangles;
};

/// Per-vertex scratch stamped with an epoch: "seen in this walk" without clearing an array.
struct VertexMarks {
    std::vector<uint32_t> mark, slot;
    uint32_t epoch = 0;

    void resize(size_t n) {
        mark.assign(n, 0);
        slot.assign(n, 0);
        epoch = 0;
    }
    uint32_t next() {
        if (++epoch == 0) {
            std::fill(mark.begin(), mark.end(), 0);
            epoch = 1;
        }
        return epoch;
    }
};

/// Disjoint sets of vertex ids (union-find with path halving): the checker's boundary loops and
/// reach_bound's pieces.
struct DisjointSets {
    std::vector<uint32_t> parent;

    explicit DisjointSets(size_t n) : parent(n) {
        for (size_t i = 0; i < n; ++i)
            parent[i] = uint32_t(i);
    }
    uint32_t find(uint32_t x) {
        while (parent[x] != x)
            x = parent[x] = parent[parent[x]];
        return x;
    }
    void unite(uint32_t a, uint32_t b) {
        a = find(a), b = find(b);
        if (a != b) parent[a] = b;
    }
};

/// The distinct neighbours of v, each with the number of live triangles on the edge to it.
/// O(valence).
void collect_ring(const Adjacency& adj, const std::vector<uint32_t>& tri, uint32_t v, VertexMarks& marks,
                  std::vector<RingEntry>& ring);

inline bool holds(const uint32_t* t, uint32_t x) { return t[0] == x || t[1] == x || t[2] == x; }
/// The corner of t that holds v (t must hold it).
inline int corner_of(const uint32_t* t, uint32_t v) { return t[0] == v ? 0 : t[1] == v ? 1 : 2; }

} // namespace detail
} // namespace lod
