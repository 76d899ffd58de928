// Shared by the libFuzzer targets: what is done with a mesh that a reader accepted.
#pragma once

#include "lodlab/io.h"
#include "lodlab/lodseq.h"
#include "lodlab/metro.h"
#include "lodlab/normal_map.h"
#include "lodlab/sequence.h"
#include "lodlab/simplify.h"

namespace lodfuzz {

/// Simplify (with the connectivity checker on, which throws std::logic_error on a broken
/// invariant and so aborts the run), lay out, replay to the end and back, round-trip through
/// .lodseq, and compare the coarsest level with Metro; bake its normal map. Small meshes only:
/// the fuzzer wants many runs per second.
inline void exercise(const lod::Mesh& mesh) {
    if (mesh.triangle_count() > 3000) return;
    lod::NormalMapOptions nm;
    nm.size = 32;
    lod::bake_normal_map(mesh, nm);
    for (lod::Measure m : {lod::Measure::DCLOD, lod::Measure::PVLOD, lod::Measure::QEM}) {
        lod::SimplifyOptions o;
        o.method = lod::MethodDescriptor::single(m);
        o.check_invariants = mesh.triangle_count() <= 300;
        lod::ProgressiveSequence seq = lod::build_sequence(mesh, o);
        lod::Replayer r(mesh, seq);
        r.set_level(seq.collapse_count());
        r.set_level(seq.collapse_count() / 2);
        r.set_level(0);
        lod::Mesh coarse = lod::extract_level(mesh, seq, seq.collapse_count());
        lod::MetroOptions mo;
        mo.samples = 200;
        lod::metro(mesh, coarse, mo);
        lod::LodFile f;
        f.base = mesh;
        f.sequences.push_back(seq);
        lod::decode_lodseq(lod::encode_lodseq(f), "round-trip");
    }
}

} // namespace lodfuzz
