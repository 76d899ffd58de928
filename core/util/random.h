// lodlab core, internal: a small seedable random source (include only from core/*.cpp and the
// bench, which jitters its test meshes and draws its bootstrap samples with it).
#pragma once

#include <cstdint>

namespace lod {
namespace detail {

// SplitMix64 (Steele, Lea & Flood 2014): tiny, seedable, identical on every platform.
struct Random {
    uint64_t state;
    double next() {
        uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        z ^= z >> 31;
        return double(z >> 11) * (1.0 / 9007199254740992.0); // [0, 1)
    }
    /// The state after `count` calls of next(), without making their numbers.
    void skip(uint64_t count) { state += count * 0x9E3779B97F4A7C15ull; }
};

} // namespace detail
} // namespace lod
