// lodlab core, internal: an insert-only hash map with open addressing and linear probing (include
// only from core/*.cpp). The readers weld a million positions and look up a million triangles
// and corners in it; std::unordered_map's node per entry made that most of a read's time.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <new>
#include <utility>
#include <vector>

namespace lod {
namespace detail {

// An allocator that asks the kernel for transparent huge pages on a large block: a table of tens
// of megabytes, touched at random, otherwise spends more time in page faults and TLB misses
// than in probing (a million-triangle OFF read: 0.15 s of its 0.55 s).
template <typename T> struct HugePageAllocator {
    using value_type = T;
    HugePageAllocator() = default;
    template <typename U> HugePageAllocator(const HugePageAllocator<U>&) {}
    T* allocate(size_t n) {
        const size_t bytes = n * sizeof(T);
        if (bytes < kLarge) return static_cast<T*>(::operator new(bytes));
        void* p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (p == MAP_FAILED) throw std::bad_alloc();
        ::madvise(p, bytes, MADV_HUGEPAGE); // advice: refused where the kernel has none to give
        return static_cast<T*>(p);
    }
    void deallocate(T* p, size_t n) {
        const size_t bytes = n * sizeof(T);
        if (bytes < kLarge)
            ::operator delete(p);
        else
            ::munmap(p, bytes);
    }
    template <typename U> bool operator==(const HugePageAllocator<U>&) const { return true; }
    template <typename U> bool operator!=(const HugePageAllocator<U>&) const { return false; }
    static constexpr size_t kLarge = size_t(4) << 20;
};

template <typename Key, typename Value, typename Hash> class FlatMap {
public:
    /// Sized so that `expected` entries fill at most three quarters of it.
    explicit FlatMap(size_t expected = 0) { rehash(capacity_for(expected)); }

    /// The value stored under `key`, after storing `value` there when the key is new; second
    /// is true when it was. The pointer holds until the next emplace.
    std::pair<Value*, bool> emplace(const Key& key, const Value& value) {
        if (4 * (count_ + 1) > 3 * keys_.size()) rehash(2 * keys_.size());
        size_t i = slot(key);
        while (used_[i]) {
            if (keys_[i] == key) return {&values_[i], false};
            i = (i + 1) & mask_;
        }
        used_[i] = 1;
        keys_[i] = key;
        values_[i] = value;
        ++count_;
        return {&values_[i], true};
    }
    size_t size() const { return count_; }

private:
    static size_t capacity_for(size_t n) {
        size_t c = 16;
        while (3 * c < 4 * n)
            c <<= 1;
        return c;
    }
    // the key's hash, mixed (the finaliser of MurmurHash3) so that linear probing sees all its bits
    size_t slot(const Key& key) const {
        uint64_t h = uint64_t(Hash()(key));
        h ^= h >> 33;
        h *= 0xff51afd7ed558ccdull;
        h ^= h >> 33;
        h *= 0xc4ceb9fe1a85ec53ull;
        h ^= h >> 33;
        return size_t(h) & mask_;
    }
    void rehash(size_t capacity) {
        std::vector<Key, HugePageAllocator<Key>> keys(capacity);
        std::vector<Value, HugePageAllocator<Value>> values(capacity);
        std::vector<uint8_t, HugePageAllocator<uint8_t>> used(capacity, 0);
        keys_.swap(keys);
        values_.swap(values);
        used_.swap(used);
        mask_ = capacity - 1;
        count_ = 0;
        for (size_t i = 0; i < used.size(); ++i)
            if (used[i]) emplace(keys[i], values[i]);
    }
    std::vector<Key, HugePageAllocator<Key>> keys_;
    std::vector<Value, HugePageAllocator<Value>> values_;
    std::vector<uint8_t, HugePageAllocator<uint8_t>> used_;
    size_t mask_ = 0, count_ = 0;
};

} // namespace detail
} // namespace lod
