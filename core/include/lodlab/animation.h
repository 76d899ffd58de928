// lodlab core: a glTF file's skins and node animations, bound to the mesh lod::read_mesh
// flattens from it, so that a viewer can draw any level of that mesh posed (docs/viewer.md,
// animation).
//
// The flattened mesh is the default scene in world space at rest: each node's own transform,
// a skinned mesh by its node's transform, as the simplifier and the measures see it. A pose maps
// those rest positions to where glTF 2.0 (§3.7.3, skins) draws them at a time of a clip:
//   - a vertex of a rigid instance moves with its node: W(t) * W(rest)^-1;
//   - a vertex of a skinned instance is skinned, as glTF specifies, by its four joints and
//     weights: sum_k w_k * J_k(t) * IBM_k, after W(rest)^-1 takes it back into the mesh's own
//     space (the skinned node's own transform is ignored, as glTF asks).
// The matrices form one palette; every wedge of the mesh names four entries and their weights.
// A half-edge level uses the file's own wedges, so its vertices are skinned exactly as the
// file's; a level that moves a vertex (QEM) skins the new position with the weights of the
// wedges it keeps. Morph targets (glTF 2.0 §3.7.2.2) are bound per element too, as deltas in
// the flattened mesh's space: the morphed rest position is rest + sum_i w_i * delta_i, which the
// palette then poses, as glTF morphs before it skins. The weights of each instance come from its
// node, else its mesh, and are animated by the clip's `weights` channels.
#pragma once

#include "lodlab/mesh.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lod {

class SceneAnimation {
public:
    SceneAnimation();
    SceneAnimation(SceneAnimation&&) noexcept;
    SceneAnimation& operator=(SceneAnimation&&) noexcept;
    ~SceneAnimation();

    /// Reads the glTF at `path` again and binds its skins and animations to `mesh`, which must
    /// be lod::read_mesh(path) (with attributes or without). Returns an empty animation for a file
    /// with no skins, animations or morph targets, or for a file that is not glTF. What cannot be
    /// bound (a malformed channel, skin or morph target, a second set of joints) is left out with
    /// a line in *warnings; throws InputError only for a file read_mesh would refuse.
    static SceneAnimation bind(const std::string& path, const Mesh& mesh, std::vector<std::string>* warnings = nullptr);

    /// Nothing to pose: the file has no skins, animations or morph targets.
    bool empty() const;
    size_t clip_count() const;
    /// The clip's name in the file, or "animation K" when it has none.
    const std::string& clip_name(size_t clip) const;
    /// Seconds: the last key time of any of its channels.
    double clip_duration(size_t clip) const;
    /// The clip named `name`, or numbered so (from 0); clip_count() when there is none.
    size_t find_clip(const std::string& name) const;
    /// Skinned instances in the scene (nodes that draw a mesh with a skin).
    size_t skinned_instances() const;

    /// Matrices in the palette; entry 0 is the identity (a wedge nothing binds).
    size_t palette_size() const;
    /// Per wedge of the bound mesh (Wedges order), 4 palette entries and their 4 weights, which sum
    /// to 1. For a mesh without attributes, per vertex.
    const std::vector<uint32_t>& joints() const;
    const std::vector<float>& weights() const;
    /// Wedges (vertices) no file vertex matched exactly by position and attributes; they took the
    /// binding of a file vertex at the same position, or none (entry 0).
    size_t unmatched() const;

    /// The palette at `time` seconds into `clip` (looped over its duration; clip_count(): the
    /// rest pose of the file's own node transforms, which still skins), 16 floats a matrix,
    /// column major.
    std::vector<float> pose(size_t clip, double time) const;

    /// One morph target of one instance: a slot of morph_weights().
    size_t morph_slots() const;
    /// What a morph target moves an element by, in the bound mesh's space (a delta of exactly 0
    /// in both is not stored). The normal delta is scaled as the element's unit normal was, so
    /// that normal + sum_i w_i * normal_i points along the morphed normal.
    struct MorphDelta {
        uint32_t slot;
        float position[3];
        float normal[3];
    };
    /// Per element, its deltas morph_deltas()[morph_offsets()[e] .. morph_offsets()[e + 1]];
    /// both empty when nothing is morphed.
    const std::vector<uint32_t>& morph_offsets() const;
    const std::vector<MorphDelta>& morph_deltas() const;
    /// The weight of every slot at `time` seconds into `clip` (clip_count(): the file's own
    /// weights: the node's, else the mesh's, else 0).
    std::vector<float> morph_weights(size_t clip, double time) const;

    /// Where `palette` puts a point `rest` of the rest mesh bound by element `element` (a wedge,
    /// or a vertex for a mesh without attributes), morphed first by `morph_weights` when given.
    std::array<float, 3> posed(const std::vector<float>& palette, size_t element, const float rest[3],
                               const std::vector<float>* morph_weights = nullptr) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace lod
