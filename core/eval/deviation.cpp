// Per-vertex deviation of a level from its original (lodlab/metro.h): the forward distance at
// the original's vertices, carried to the corners of the level triangle closest to each, and
// each level vertex's own distance to the original.
#include "lodlab/metro.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace lod {

std::vector<float> vertex_deviation(const Mesh& original, const ClosestPointTree& original_tree, const Mesh& level) {
    std::vector<float> out(level.vertex_count(), 0.0f);
    if (level.triangle_count() == 0) return out;
    // (a) each used level vertex against the original surface
    std::vector<char> used(level.vertex_count(), 0);
    for (uint32_t v : level.indices)
        used[v] = 1;
    uint32_t hint = UINT32_MAX;
    for (size_t v = 0; v < level.vertex_count(); ++v) {
        if (!used[v]) continue;
        const double p[3] = {level.positions[3 * v], level.positions[3 * v + 1], level.positions[3 * v + 2]};
        out[v] = float(std::sqrt(original_tree.squared_distance(p, &hint)));
    }
    // (b) each original vertex against the level surface, given to the closest triangle's corners
    ClosestPointTree level_tree(level);
    std::vector<char> original_used(original.vertex_count(), 0);
    for (uint32_t v : original.indices)
        original_used[v] = 1;
    hint = UINT32_MAX;
    for (size_t v = 0; v < original.vertex_count(); ++v) {
        if (!original_used[v]) continue;
        const double p[3] = {original.positions[3 * v], original.positions[3 * v + 1], original.positions[3 * v + 2]};
        float d = float(std::sqrt(level_tree.squared_distance(p, &hint)));
        const uint32_t* corner = &level.indices[3 * size_t(level_tree.triangle_of(hint))];
        for (int k = 0; k < 3; ++k)
            out[corner[k]] = std::max(out[corner[k]], d);
    }
    return out;
}

} // namespace lod
