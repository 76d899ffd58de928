// lodlab core, internal: the engine's priority queue (paper §3 step 4).
#pragma once

#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace lod {
namespace detail {

/// Indexed binary min-heap of vertices keyed by (cost, vertex id): ties broken by id so that
/// every run is deterministic. O(log n) update and erase of any vertex.
class VertexHeap {
public:
    static constexpr uint32_t kAbsent = UINT32_MAX;

    explicit VertexHeap(size_t n) : position_(n, kAbsent), key_(n, std::numeric_limits<double>::infinity()) {}
    bool empty() const { return heap_.empty(); }
    size_t size() const { return heap_.size(); }
    uint32_t top() const { return heap_[0]; }
    double key(uint32_t v) const { return key_[v]; }
    bool contains(uint32_t v) const { return position_[v] != kAbsent; }
    /// Inserts v or moves it to its new key.
    void update(uint32_t v, double key) {
        key_[v] = key;
        if (position_[v] == kAbsent) {
            position_[v] = uint32_t(heap_.size());
            heap_.push_back(v);
            up(position_[v]);
        } else {
            up(position_[v]);
            down(position_[v]);
        }
    }
    void erase(uint32_t v) {
        uint32_t i = position_[v];
        if (i == kAbsent) return;
        uint32_t last = heap_.back();
        heap_.pop_back();
        position_[v] = kAbsent;
        if (last != v) {
            heap_[i] = last;
            position_[last] = i;
            up(i);
            down(i);
        }
    }

private:
    bool less(uint32_t a, uint32_t b) const { return key_[a] < key_[b] || (key_[a] == key_[b] && a < b); }
    void up(uint32_t i) {
        while (i > 0) {
            uint32_t parent = (i - 1) / 2;
            if (!less(heap_[i], heap_[parent])) break;
            swap(i, parent);
            i = parent;
        }
    }
    void down(uint32_t i) {
        for (;;) {
            uint32_t l = 2 * i + 1, r = l + 1, m = i;
            if (l < heap_.size() && less(heap_[l], heap_[m])) m = l;
            if (r < heap_.size() && less(heap_[r], heap_[m])) m = r;
            if (m == i) break;
            swap(i, m);
            i = m;
        }
    }
    void swap(uint32_t i, uint32_t j) {
        std::swap(heap_[i], heap_[j]);
        position_[heap_[i]] = i;
        position_[heap_[j]] = j;
    }
    std::vector<uint32_t> heap_;
    std::vector<uint32_t> position_;
    std::vector<double> key_;
};

} // namespace detail
} // namespace lod
