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
// wedges it keeps. Morph targets are not animated: the base shape is drawn.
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
    /// with neither skins nor animations, or for a file that is not glTF. What cannot be bound (a
    /// malformed channel or skin, morph weights, a second set of joints) is left out with a line
    /// in *warnings; throws InputError only for a file read_mesh would refuse.
    static SceneAnimation bind(const std::string& path, const Mesh& mesh, std::vector<std::string>* warnings = nullptr);

    /// Nothing to pose: the file has neither skins nor animations.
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
    /// Where `palette` puts a point of the rest mesh bound by element `element` (a wedge, or a
    /// vertex for a mesh without attributes).
    std::array<float, 3> posed(const std::vector<float>& palette, size_t element, const float point[3]) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace lod
