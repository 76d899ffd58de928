// libFuzzer target for the glTF scene kept whole (lodlab/scene.h): parse from memory, simplify
// each small mesh in place and give it a one-level chain, encode the scene as a .glb, and read
// that back. An InputError on the input is a correct answer; one on lodlab's own output, or
// anything else that escapes, or any sanitizer report, is a bug.
#include "lodlab/scene.h"
#include "lodlab/sequence.h"
#include "lodlab/simplify.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string bytes(reinterpret_cast<const char*>(data), size);
    std::string glb;
    try {
        lod::GltfScene scene = lod::GltfScene::parse(bytes, "fuzz.glb");
        for (size_t k = 0; k < scene.mesh_count() && k < 4; ++k) {
            if (!scene.has_triangles(k)) continue;
            lod::Mesh mesh = scene.mesh(k);
            if (mesh.triangle_count() == 0 || mesh.triangle_count() > 2000) continue;
            lod::SimplifyOptions o;
            o.method = lod::MethodDescriptor::single(k % 2 ? lod::Measure::QEM : lod::Measure::DCLOD);
            lod::ProgressiveSequence seq = lod::build_sequence(mesh, o);
            scene.set_level(k, lod::extract_level(mesh, seq, seq.collapse_count() / 2));
            scene.set_lod_chain(k, {lod::extract_level(mesh, seq, seq.collapse_count())}, {0.5, 0.1});
        }
        glb = scene.to_glb();
    } catch (const lod::InputError&) {
        return 0;
    }
    try {
        lod::GltfScene again = lod::GltfScene::parse(glb, "fuzz-out.glb");
        for (size_t k = 0; k < again.mesh_count(); ++k)
            if (again.has_triangles(k)) (void)again.mesh(k);
    } catch (const lod::InputError&) {
        std::abort(); // lodlab could not read what it wrote
    }
    return 0;
}
