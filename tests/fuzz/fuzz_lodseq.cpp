// libFuzzer target for the .lodseq reader: a file it accepts must replay without fault.
#include "fuzz_common.h"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string bytes(reinterpret_cast<const char*>(data), size);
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
