#include <lodlab/lodlab.h>

#include <cstdio>

int main(int argc, char** argv) {
    if (argc != 3) return std::fprintf(stderr, "usage: %s IN.obj OUT.obj\n", argv[0]), 2;
    try {
        lod::Mesh mesh = lod::read_mesh(argv[1]); // OBJ, OFF or PLY; noise filtered (paper §3)
        lod::SimplifyOptions options;
        options.method = lod::MethodDescriptor::single(lod::Measure::PVLOD);
        lod::ProgressiveSequence seq = lod::build_sequence(mesh, options); // every level at once
        lod::Mesh coarse = lod::extract_level(mesh, seq, seq.level_for_percent(90));
        lod::write_mesh(argv[2], coarse);
        lod::MetroResult e = lod::metro(mesh, coarse);
        std::printf("%zu -> %zu triangles, mean error %.3g %% of the diagonal\n", mesh.triangle_count(),
                    coarse.triangle_count(), 100 * e.mean / e.diagonal);
    } catch (const lod::InputError& e) {
        return std::fprintf(stderr, "%s\n", e.what()), 1;
    }
}
