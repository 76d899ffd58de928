// libFuzzer target for one mesh reader (LODLAB_FUZZ_FORMAT: "obj", "off", "ply", "gltf" or "glb"), then the
// whole pipeline on what it accepted. An InputError is a correct answer; anything else that
// escapes, and any sanitizer report, is a bug.
#include "fuzz_common.h"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string bytes(reinterpret_cast<const char*>(data), size);
    try {
        lod::RawMesh raw = lod::parse_raw_mesh(bytes, LODLAB_FUZZ_FORMAT, "fuzz." LODLAB_FUZZ_FORMAT);
        lod::Mesh mesh = lod::filter_mesh(raw, "fuzz");
        lodfuzz::exercise(mesh);
    } catch (const lod::InputError&) {
    }
    return 0;
}
