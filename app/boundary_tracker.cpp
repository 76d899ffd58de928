// lodview: incremental boundary edges (see boundary_tracker.h).
#include "boundary_tracker.h"

#include <algorithm>

namespace lodapp {

void BoundaryTracker::add(uint32_t a, uint32_t b, int delta) {
    if (a == b) return;
    uint64_t key = uint64_t(std::min(a, b)) << 32 | std::max(a, b);
    uint32_t& n = count_[key];
    n = uint32_t(int(n) + delta);
    if (n == 1)
        boundary_.insert(key);
    else
        boundary_.erase(key);
    if (n == 0) count_.erase(key);
}

void BoundaryTracker::update(const std::vector<uint32_t>& indices, size_t live, size_t lo, size_t hi) {
    size_t slots = indices.size() / 3;
    if (first_) {
        first_ = false;
        snapshot_.assign(indices.size(), 0);
        snapshot_live_ = 0;
        lo = 0;
        hi = slots;
    }
    // whether a slot is live can change only between the two live counts
    lo = std::min({lo, live, snapshot_live_});
    hi = std::min(slots, std::max({hi, live, snapshot_live_}));
    visited_ = hi > lo ? hi - lo : 0;
    changed_ = 0;
    for (size_t t = lo; t < hi; ++t) {
        const uint32_t* old = &snapshot_[3 * t];
        const uint32_t* now = &indices[3 * t];
        bool was = t < snapshot_live_, is = t < live;
        if (was && is && old[0] == now[0] && old[1] == now[1] && old[2] == now[2]) continue;
        if (!was && !is) continue;
        ++changed_;
        if (was)
            for (int k = 0; k < 3; ++k)
                add(old[k], old[(k + 1) % 3], -1);
        if (is)
            for (int k = 0; k < 3; ++k)
                add(now[k], now[(k + 1) % 3], +1);
        std::copy(now, now + 3, snapshot_.begin() + std::ptrdiff_t(3 * t));
    }
    snapshot_live_ = live;
}

} // namespace lodapp
