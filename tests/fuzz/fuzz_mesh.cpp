// libFuzzer target for one mesh reader (LODLAB_FUZZ_FORMAT: "obj", "off", "ply", "gltf" or "glb"), then the
// whole pipeline on what it accepted; a glTF's skins, animations and morph targets are also
// bound to the mesh (lod::SceneAnimation, which reads the file again) and posed. An InputError
// is a correct answer; anything else that escapes, and any sanitizer report, is a bug.
#include "fuzz_common.h"
#include "lodlab/animation.h"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

namespace {

// Binds and poses every clip (and the rest pose) at a few times, every element morphed and
// skinned; the file is written where bind reads it back.
void exercise_animation(const std::string& bytes, const lod::Mesh& mesh) {
    const std::string path = "/tmp/lodlab_fuzz_" + std::to_string(getpid()) + "." LODLAB_FUZZ_FORMAT;
    if (FILE* f = std::fopen(path.c_str(), "wb")) {
        std::fwrite(bytes.data(), 1, bytes.size(), f);
        std::fclose(f);
    } else {
        return;
    }
    lod::SceneAnimation a = lod::SceneAnimation::bind(path, mesh);
    std::remove(path.c_str());
    const bool per_wedge = mesh.has_attributes();
    const size_t elements = per_wedge ? mesh.wedges.count() : mesh.vertex_count();
    for (size_t c = 0; c <= a.clip_count(); ++c)
        for (double t : {0.0, 0.37, 1e9}) {
            const std::vector<float> palette = a.pose(c, t), weights = a.morph_weights(c, t);
            if (a.empty() || a.joints().size() != 4 * elements) continue;
            for (size_t e = 0; e < elements; ++e)
                a.posed(palette, e, &mesh.positions[3 * (per_wedge ? mesh.wedges.vertex[e] : e)], &weights);
        }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string bytes(reinterpret_cast<const char*>(data), size);
    try {
        lod::RawMesh raw = lod::parse_raw_mesh(bytes, LODLAB_FUZZ_FORMAT, "fuzz." LODLAB_FUZZ_FORMAT);
        lod::Mesh mesh = lod::filter_mesh(raw, "fuzz");
        if (std::strcmp(LODLAB_FUZZ_FORMAT, "gltf") == 0 || std::strcmp(LODLAB_FUZZ_FORMAT, "glb") == 0)
            exercise_animation(bytes, mesh);
        lodfuzz::exercise(mesh);
    } catch (const lod::InputError&) {
    }
    return 0;
}
