// libFuzzer target for the .lodseq reader: a file it accepts must replay without fault.
// The trailing FNV-1a checksum is recomputed over the mutated bytes first, so that mutations
// reach the count, permutation and index validation behind it instead of all failing there.
#include "fuzz_common.h"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string bytes(reinterpret_cast<const char*>(data), size);
    if (bytes.size() >= 16) {
        uint64_t h = 1469598103934665603ull; // as core/sequence.cpp's fnv1a
        for (size_t i = 0; i + 8 < bytes.size(); ++i)
            h = (h ^ uint8_t(bytes[i])) * 1099511628211ull;
        std::memcpy(&bytes[bytes.size() - 8], &h, 8);
    }
    try {
        lod::LodFile f = lod::decode_lodseq(bytes, "fuzz.lodseq");
        for (const lod::ProgressiveSequence& s : f.sequences) {
            lod::Replayer r(f.base, s);
            r.set_level(s.collapse_count());
            r.set_level(0);
            lod::extract_level(f.base, s, s.collapse_count() / 2);
        }
    } catch (const lod::InputError&) {
    }
    return 0;
}
