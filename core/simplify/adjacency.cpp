// lodlab core: per-vertex triangle lists and rings (see adjacency.h).
#include "simplify/adjacency.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace lod {
namespace detail {

namespace {

// begin_ holds 32-bit arena offsets: about 6 slots a triangle at most, so 700 M triangles.
void check_arena_size(size_t slots) {
    if (slots > std::numeric_limits<uint32_t>::max())
        throw std::length_error("mesh too large for the collapse engine (over 2^32 incident-triangle slots)");
}

} // namespace

void Adjacency::build(const std::vector<uint32_t>& tri, size_t vertex_count) {
    tri_ = &tri;
    begin_.assign(vertex_count, 0);
    count_.assign(vertex_count, 0);
    capacity_.assign(vertex_count, 0);
    where_.assign(tri.size(), 0);
    for (uint32_t v : tri)
        ++capacity_[v];
    size_t offset = 0;
    for (size_t v = 0; v < vertex_count; ++v) {
        begin_[v] = uint32_t(offset);
        offset += capacity_[v];
        check_arena_size(offset);
    }
    check_arena_size(offset + vertex_count / 4 + 16);
    arena_.assign(offset + vertex_count / 4 + 16, 0);
    holes_ = 0;
    for (size_t c = 0; c < tri.size(); ++c) {
        uint32_t v = tri[c];
        where_[c] = count_[v];
        arena_[begin_[v] + count_[v]++] = uint32_t(c / 3);
    }
}

void Adjacency::append(uint32_t v, uint32_t t) {
    if (count_[v] == capacity_[v]) grow(v);
    where_[corner(t, v)] = count_[v];
    arena_[begin_[v] + count_[v]++] = t;
}

void Adjacency::grow(uint32_t v) {
    uint32_t cap = std::max<uint32_t>(4, capacity_[v] * 2);
    if (arena_.size() + cap > arena_.capacity() && 4 * holes_ >= arena_.size()) {
        compact(); // every list packed with room to spare, v's included
        if (count_[v] < capacity_[v]) return;
    }
    holes_ += capacity_[v];
    size_t at = arena_.size();
    check_arena_size(at + cap);
    arena_.resize(at + cap);
    std::copy(arena_.begin() + begin_[v], arena_.begin() + begin_[v] + count_[v], arena_.begin() + at);
    begin_[v] = uint32_t(at);
    capacity_[v] = cap;
}

void Adjacency::compact() {
    size_t used = 0;
    for (size_t v = 0; v < begin_.size(); ++v) {
        // room for half as many again (a vertex collapsed away keeps none): a list that shrank,
        // as its neighbours' collapses took triangles from it, gives back what it no longer needs
        capacity_[v] = count_[v] == 0 ? 0 : count_[v] + count_[v] / 2 + 1;
        used += capacity_[v];
    }
    check_arena_size(used);
    std::vector<uint32_t> packed;
    packed.reserve(used + used / 4); // and room for the lists that move on
    for (size_t v = 0; v < begin_.size(); ++v) {
        size_t at = packed.size();
        packed.insert(packed.end(), arena_.begin() + begin_[v], arena_.begin() + begin_[v] + count_[v]);
        packed.resize(at + capacity_[v]);
        begin_[v] = uint32_t(at);
    }
    arena_.swap(packed);
    holes_ = 0;
}

void collect_ring(const Adjacency& adj, const std::vector<uint32_t>& tri, uint32_t v, VertexMarks& marks,
                  std::vector<RingEntry>& ring) {
    ring.clear();
    uint32_t e = marks.next();
    const uint32_t* tris = adj.begin(v);
    for (uint32_t i = 0; i < adj.count(v); ++i) {
        const uint32_t* t = &tri[3 * tris[i]];
        for (int k = 0; k < 3; ++k) {
            uint32_t x = t[k];
            if (x == v) continue;
            if (marks.mark[x] != e) {
                marks.mark[x] = e;
                marks.slot[x] = uint32_t(ring.size());
                ring.push_back({x, 0});
            }
            ++ring[marks.slot[x]].edge_triangles;
        }
    }
}

} // namespace detail
} // namespace lod
