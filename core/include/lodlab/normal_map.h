// lodlab core: the full-resolution surface's normals baked into a normal map over its texture
// coordinates, for drawing every level with them.
//
// Cohen, Olano & Manocha 1998 ("Appearance-preserving simplification") store a surface's normals
// in a map over its texture parameterisation and simplify the geometry alone: a coarse level
// whose vertices keep their texture coordinates looks up, at each of its points, the normal of
// the original point with the same texture coordinate. A half-edge collapse creates no new
// texture coordinates, so every level of a lodlab sequence keeps the base's parameterisation,
// and one map, baked once from the base, serves every level (our reading of "a map per level":
// baking from the full-resolution surface onto a level's own texture coordinates gives the same
// texels at every level, because those coordinates are the base's). How far a level puts a
// texture coordinate from where the base has it is the texture deviation that the measured
// levels carry (level_error.h); QEM's levels, whose coordinates the attribute quadric places, use
// the same map.
//
// The map is in object space: each texel holds the unit normal of the mesh's own frame, not a
// tangent-space offset, so it needs no tangents and no per-level tangent frame. It is meant for a
// parameterisation that is one-to-one (each texture coordinate on one point of the surface); a
// mirrored or overlapping chart puts two different normals on one texel, and the bake counts
// those texels (NormalMap::conflicting_texels) and leaves them off the map rather than guess.
#pragma once

#include "lodlab/mesh.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace lod {

struct NormalMapOptions {
    int size = 1024; ///< texels a side, 1 to 4096
    /// Texels grown outward from every chart (by the mean of the covered neighbours), so that
    /// bilinear filtering and the first mip levels next to a chart's border read the chart.
    int padding = 4;
};

struct NormalMap {
    int size = 0; ///< texels a side
    /// Per material (Mesh::materials, or one when the mesh has none): its layer, or -1 when none
    /// of its triangles has texture coordinates.
    std::vector<int> layer_of_material;
    /// Per layer, size × size texels, row 0 at texture coordinate v = 0 (the image's first row,
    /// as glTF's), RGBA8: rgb = (n + 1) / 2 for the unit normal n, alpha 255 where the texel is
    /// on a chart or its padding; a texel off every chart is 0, 0, 0, 0. The colour is thus
    /// premultiplied by its alpha, so a filtered texel's rgb / alpha is the mean of the covered
    /// texels it reads.
    std::vector<std::vector<unsigned char>> layers;
    size_t covered_texels = 0; ///< texels whose centre a triangle holds (each layer's, summed)
    /// Texels held by two triangles whose normals there are more than 10° apart: overlapping or
    /// mirrored charts, which one object-space map cannot serve. They are left off the map (0,
    /// 0, 0, 0, and no padding fills them), so that a renderer draws its own interpolated normal
    /// there.
    size_t conflicting_texels = 0;

    bool empty() const { return layers.empty(); }
    /// The share of the covered texels that two charts hold (0 for an empty map).
    double overlap() const { return covered_texels ? double(conflicting_texels) / double(covered_texels) : 0.0; }
    /// The unit normal the map holds at texel (x, y) of `layer`, false off every chart.
    bool normal_at(int layer, int x, int y, float n[3]) const;
};

/// Bakes the shading normals of `base` over its first texture coordinates (wrapped into
/// [0, 1), as a repeating texture is sampled): the file's wedge normals interpolated over each
/// triangle, or, for a mesh without normals, its smooth (area-weighted) vertex normals. Empty
/// when the mesh has no texture coordinates. A texel whose centre no triangle holds but which a
/// triangle passes within half a texel of takes that triangle's nearest normal, so that thin
/// triangles leave no cracks.
NormalMap bake_normal_map(const Mesh& base, const NormalMapOptions& options = {});

} // namespace lod
