// lodlab core, internal: the 64-bit FNV-1a hash of a run of bytes (include only from core/*.cpp).
#pragma once

#include <cstddef>
#include <cstdint>

namespace lod {
namespace detail {

constexpr uint64_t kFnvOffset = 1469598103934665603ull;

/// FNV-1a over `size` bytes from `data`, continuing from `h` (the offset basis to start).
inline uint64_t fnv1a(const void* data, size_t size, uint64_t h = kFnvOffset) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i)
        h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

} // namespace detail
} // namespace lod
