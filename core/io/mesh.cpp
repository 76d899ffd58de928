// lodlab core: the noise filter of Ng & Wong §3 step (1).
//
// "We first filter the noise while reading the input data ... the noise is referred to
// standalone vertices and edges in the model. Only triangles are maintained in the storage."
// We also drop degenerate and duplicate triangles and weld exactly equal positions (OBJ seams,
// and the cow's vertices 44 and 2903), which is what makes the paper's cow report 2903 vertices.
#include "lodlab/mesh.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "util/flat_map.h"

namespace lod {

namespace {

struct PositionKey {
    uint32_t bits[3];
    bool operator==(const PositionKey& o) const { return std::memcmp(bits, o.bits, sizeof bits) == 0; }
};

struct PositionHash {
    size_t operator()(const PositionKey& k) const {
        uint64_t h = 1469598103934665603ull;
        for (uint32_t b : k.bits)
            h = (h ^ b) * 1099511628211ull;
        return size_t(h ^ (h >> 29));
    }
};

PositionKey position_key(const float* p) {
    PositionKey k;
    for (int i = 0; i < 3; ++i) {
        float v = p[i] == 0.0f ? 0.0f : p[i]; // -0 and +0 are the same position
        std::memcpy(&k.bits[i], &v, 4);
    }
    return k;
}

// One corner's attributes and material, bit for bit: the key that groups corners into wedges.
struct WedgeKey {
    uint32_t vertex;
    uint32_t material;
    uint32_t bits[9]; // normal 3, uv 2, colour 4
    uint32_t source;  // RawMesh::face_source_ids, or 0
    bool operator==(const WedgeKey& o) const {
        return vertex == o.vertex && material == o.material && source == o.source &&
               std::memcmp(bits, o.bits, sizeof bits) == 0;
    }
};

struct WedgeHash {
    size_t operator()(const WedgeKey& k) const {
        uint64_t h = (uint64_t(k.vertex) * 0x9E3779B97F4A7C15ull) ^ (uint64_t(k.material) * 0xC2B2AE3D27D4EB4Full);
        for (uint32_t b : k.bits)
            h = (h ^ b) * 1099511628211ull;
        h = (h ^ k.source) * 1099511628211ull;
        return size_t(h ^ (h >> 29));
    }
};

uint32_t float_bits(float f) {
    if (f == 0.0f) f = 0.0f; // -0 and +0 alike
    uint32_t b;
    std::memcpy(&b, &f, 4);
    return b;
}

// The wedges of `mesh` (positions and indices final) from the raw file's per-corner attributes;
// source[i] is the raw corner of mesh->indices[i]. A corner without a value takes the default
// (normal 0, uv 0, colour white); docs/attributes.md.
void build_wedges(const RawMesh& raw, const std::vector<uint32_t>& source, Mesh* mesh) {
    const bool has_n = !raw.face_normal_indices.empty(), has_uv = !raw.face_uv_indices.empty();
    const bool has_c = !raw.face_color_indices.empty(), has_m = !raw.materials.empty();
    const bool has_s = !raw.face_source_ids.empty();
    // the face of each raw corner, for its material
    std::vector<uint32_t> face_of;
    if (has_m && !raw.face_materials.empty()) {
        face_of.resize(raw.face_indices.size());
        for (size_t f = 0; f < raw.face_count(); ++f)
            for (uint32_t c = raw.face_offsets[f]; c < raw.face_offsets[f + 1]; ++c)
                face_of[c] = uint32_t(f);
    }
    Wedges& w = mesh->wedges;
    w.corner.resize(mesh->indices.size());
    detail::FlatMap<WedgeKey, uint32_t, WedgeHash> ids(mesh->indices.size() / 2);
    for (size_t i = 0; i < mesh->indices.size(); ++i) {
        uint32_t rc = source[i];
        WedgeKey key{mesh->indices[i], 0, {}, has_s ? raw.face_source_ids[rc] : 0};
        float n[3] = {0, 0, 0}, uv[2] = {0, 0}, col[4] = {1, 1, 1, 1};
        if (has_n && raw.face_normal_indices[rc] != RawMesh::kNone)
            std::memcpy(n, &raw.normals[3 * size_t(raw.face_normal_indices[rc])], 12);
        if (has_uv && raw.face_uv_indices[rc] != RawMesh::kNone)
            std::memcpy(uv, &raw.uvs[2 * size_t(raw.face_uv_indices[rc])], 8);
        if (has_c && raw.face_color_indices[rc] != RawMesh::kNone)
            std::memcpy(col, &raw.colors[4 * size_t(raw.face_color_indices[rc])], 16);
        if (!face_of.empty()) key.material = raw.face_materials[face_of[rc]];
        for (int k = 0; k < 3; ++k)
            key.bits[k] = float_bits(n[k]);
        key.bits[3] = float_bits(uv[0]);
        key.bits[4] = float_bits(uv[1]);
        for (int k = 0; k < 4; ++k)
            key.bits[5 + k] = float_bits(col[k]);
        auto [id, fresh] = ids.emplace(key, uint32_t(w.vertex.size()));
        w.corner[i] = *id;
        if (fresh) {
            w.vertex.push_back(key.vertex);
            if (has_n) w.normal.insert(w.normal.end(), n, n + 3);
            if (has_uv) w.uv.insert(w.uv.end(), uv, uv + 2);
            if (has_c) w.color.insert(w.color.end(), col, col + 4);
            if (has_m) w.material.push_back(key.material);
            if (has_s) w.source.push_back(key.source);
        }
    }
    mesh->materials = raw.materials;
    if (has_m && mesh->materials.empty()) mesh->materials.emplace_back();
}

// Whether (a, b, c) runs the same way round as its sorted order (a rotation of it).
bool wound_like_sorted(uint32_t a, uint32_t b, uint32_t c) {
    if (a < b && a < c) return b < c;
    if (b < a && b < c) return c < a;
    return a < b;
}

} // namespace

Mesh filter_mesh(const RawMesh& raw, const std::string& name, FilterReport* report_out, const FilterOptions& options) {
    FilterReport report;
    report.warnings = raw.warnings;
    size_t nv = raw.vertex_count();
    report.input_vertex_count = nv;
    report.input_face_count = raw.face_count() + raw.line_count + raw.point_count;
    report.line_count = raw.line_count + raw.point_count;

    // Weld exactly equal positions onto their first occurrence.
    std::vector<uint32_t> weld(nv);
    {
        detail::FlatMap<PositionKey, uint32_t, PositionHash> first(nv);
        for (size_t i = 0; i < nv; ++i)
            weld[i] = *first.emplace(position_key(&raw.positions[3 * i]), uint32_t(i)).first;
    }

    // Triangulate (fan) and drop lines, degenerate and duplicate triangles.
    std::vector<uint32_t> triangles;
    triangles.reserve(raw.face_indices.size());
    std::vector<uint32_t> back; // back faces of double-sided geometry, kept on vertex copies
    // per kept corner: its corner in raw.face_indices, for the attributes (triangles, then back)
    std::vector<uint32_t> source, back_source;
    const bool attributes = options.keep_attributes &&
                            (!raw.face_normal_indices.empty() || !raw.face_uv_indices.empty() ||
                             !raw.face_color_indices.empty() || !raw.materials.empty() || !raw.face_source_ids.empty());
    // The triangles that are not degenerate, in file order; then those on one vertex set are
    // found by their smallest vertex (a counting sort by it, each vertex's few sorted by the
    // other two), which reads memory in order where a hash of every triangle reads it at random.
    struct Candidate {
        uint32_t a, b, c;  // welded, in the file's winding
        uint32_t begin, k; // its fan triangle (begin, begin + k, begin + k + 1) of the raw face
    };
    std::vector<Candidate> candidates;
    candidates.reserve(raw.face_indices.size() / 3 + 1);
    for (size_t f = 0; f < raw.face_count(); ++f) {
        uint32_t begin = raw.face_offsets[f], end = raw.face_offsets[f + 1];
        uint32_t n = end - begin;
        if (n < 3) {
            ++report.line_count;
            continue;
        }
        if (n > 3) ++report.polygon_count;
        for (uint32_t k = 1; k + 1 < n; ++k) {
            uint32_t a = weld[raw.face_indices[begin]];
            uint32_t b = weld[raw.face_indices[begin + k]];
            uint32_t c = weld[raw.face_indices[begin + k + 1]];
            if (a == b || b == c || a == c) {
                ++report.degenerate_count;
                continue;
            }
            const float* pa = &raw.positions[3 * a];
            const float* pb = &raw.positions[3 * b];
            const float* pc = &raw.positions[3 * c];
            double e1[3], e2[3];
            for (int i = 0; i < 3; ++i) {
                e1[i] = double(pb[i]) - pa[i];
                e2[i] = double(pc[i]) - pa[i];
            }
            double cx = e1[1] * e2[2] - e1[2] * e2[1];
            double cy = e1[2] * e2[0] - e1[0] * e2[2];
            double cz = e1[0] * e2[1] - e1[1] * e2[0];
            if (cx == 0.0 && cy == 0.0 && cz == 0.0) {
                ++report.degenerate_count;
                continue;
            }
            candidates.push_back({a, b, c, begin, k});
        }
    }
    // Per triangle: kept (0), the back of double-sided geometry (1), or a duplicate (2). Of the
    // triangles on one vertex set, in file order: the first is kept; a later one wound the other
    // way is its back (once, when double-sided geometry is kept); any other is a duplicate.
    enum : uint8_t { kKept = 0, kBack = 1, kDuplicate = 2 };
    std::vector<uint8_t> status(candidates.size(), kKept);
    {
        auto smallest = [](const Candidate& t) { return std::min(t.a, std::min(t.b, t.c)); };
        std::vector<uint32_t> start(nv + 1, 0);
        for (const Candidate& t : candidates)
            ++start[smallest(t) + 1];
        for (size_t v = 0; v < nv; ++v)
            start[v + 1] += start[v];
        // each triangle's other two vertices (sorted) and its winding, written in the order of
        // its smallest vertex, so that the pass over each vertex's triangles reads in order
        constexpr uint32_t kOtherWinding = 0x80000000u;
        struct Entry {
            uint32_t mid, high, index; // index: the candidate, its top bit the winding (set: not as sorted)
            bool operator<(const Entry& o) const {
                return mid != o.mid     ? mid < o.mid
                       : high != o.high ? high < o.high
                                        : (index & ~kOtherWinding) < (o.index & ~kOtherWinding);
            }
        };
        if (candidates.size() >= kOtherWinding) throw InputError(name, "too many triangles");
        std::vector<Entry> entries(candidates.size());
        {
            std::vector<uint32_t> at(start.begin(), start.end() - 1);
            for (size_t i = 0; i < candidates.size(); ++i) {
                const Candidate& t = candidates[i];
                uint32_t key[3] = {t.a, t.b, t.c};
                std::sort(key, key + 3);
                entries[at[key[0]]++] = {key[1], key[2],
                                         uint32_t(i) | (wound_like_sorted(t.a, t.b, t.c) ? 0u : kOtherWinding)};
            }
        }
        for (size_t v = 0; v < nv; ++v) {
            if (start[v + 1] - start[v] < 2) continue;
            Entry* group = entries.data() + start[v];
            const size_t n = start[v + 1] - start[v];
            std::sort(group, group + n); // by vertex set, and within one in file order
            uint8_t windings = 0; // of the kept triangles on this vertex set: bit 0 the sorted winding, bit 1 the other
            for (size_t j = 0; j < n; ++j) {
                if (j == 0 || group[j].mid != group[j - 1].mid || group[j].high != group[j - 1].high) windings = 0;
                const uint8_t winding = (group[j].index & kOtherWinding) ? 2 : 1;
                uint8_t& st = status[group[j].index & ~kOtherWinding];
                if (windings == 0) {
                    st = kKept;
                } else if ((windings & winding) || !options.keep_double_sided) {
                    st = kDuplicate; // the same way round: noise
                    continue;
                } else {
                    st = kBack;
                }
                windings = uint8_t(windings | winding);
            }
        }
    }
    for (size_t i = 0; i < candidates.size(); ++i) {
        const Candidate& t = candidates[i];
        const uint32_t begin = t.begin, k = t.k;
        if (status[i] == kDuplicate) {
            ++report.duplicate_count;
        } else if (status[i] == kBack) {
            ++report.double_sided_count;
            back.insert(back.end(), {t.a, t.b, t.c});
            if (attributes) back_source.insert(back_source.end(), {begin, begin + k, begin + k + 1});
        } else {
            triangles.insert(triangles.end(), {t.a, t.b, t.c});
            if (attributes) source.insert(source.end(), {begin, begin + k, begin + k + 1});
        }
    }
    std::vector<Candidate>().swap(candidates);

    // Compact: keep referenced vertices in their original order.
    std::vector<uint32_t> remap(nv, UINT32_MAX);
    for (uint32_t v : triangles)
        remap[v] = 0;
    Mesh mesh;
    mesh.positions.reserve(3 * nv);
    uint32_t next = 0;
    for (size_t i = 0; i < nv; ++i) {
        if (remap[i] == UINT32_MAX) {
            if (weld[i] != i)
                ++report.welded_vertex_count;
            else
                ++report.standalone_vertex_count;
            continue;
        }
        remap[i] = next++;
        mesh.positions.insert(mesh.positions.end(), &raw.positions[3 * i], &raw.positions[3 * i + 3]);
    }
    mesh.indices.resize(triangles.size());
    for (size_t i = 0; i < triangles.size(); ++i)
        mesh.indices[i] = remap[triangles[i]];
    // The back faces: one shell on copies of their vertices (in order of first use), after
    // everything else, so a file without any gives the same mesh as before.
    if (!back.empty()) {
        std::vector<uint32_t> copy(nv, UINT32_MAX);
        for (uint32_t v : back) {
            if (copy[v] == UINT32_MAX) {
                copy[v] = uint32_t(mesh.vertex_count());
                mesh.positions.insert(mesh.positions.end(), &raw.positions[3 * v], &raw.positions[3 * v + 3]);
            }
            mesh.indices.push_back(copy[v]);
        }
        report.warnings.push_back(std::to_string(report.double_sided_count) +
                                  " triangles are the back of double-sided geometry (the same vertices wound the "
                                  "other way): kept as a shell of their own");
    }

    if (attributes) {
        source.insert(source.end(), back_source.begin(), back_source.end());
        build_wedges(raw, source, &mesh);
    }

    report.output_vertex_count = mesh.vertex_count();
    report.output_triangle_count = mesh.triangle_count();
    if (report_out) *report_out = report;
    if (mesh.triangle_count() == 0)
        throw InputError(name, "no valid triangles after filtering (" + std::to_string(report.input_face_count) +
                                   " faces read, " + std::to_string(report.degenerate_count) + " degenerate, " +
                                   std::to_string(report.line_count) + " lines)");
    return mesh;
}

size_t seam_vertex_count(const Mesh& mesh) {
    if (!mesh.has_attributes()) return 0;
    std::vector<uint32_t> wedges(mesh.vertex_count(), 0);
    for (uint32_t v : mesh.wedges.vertex)
        ++wedges[v];
    return size_t(std::count_if(wedges.begin(), wedges.end(), [](uint32_t n) { return n > 1; }));
}

std::string attribute_summary(const Mesh& mesh) {
    std::string out;
    auto add = [&](const std::string& what) { out += (out.empty() ? "" : ", ") + what; };
    const Wedges& w = mesh.wedges;
    if (!w.normal.empty()) add("normals");
    if (!w.uv.empty()) add("uv");
    if (!w.color.empty()) add("colours");
    if (!mesh.materials.empty()) {
        size_t textured = size_t(std::count_if(mesh.materials.begin(), mesh.materials.end(), [](const Material& m) {
            return !m.base_color_texture.empty() || !m.base_color_image.empty();
        }));
        add(std::to_string(mesh.materials.size()) + " material" + (mesh.materials.size() == 1 ? "" : "s") + " (" +
            std::to_string(textured) + " textured)");
    }
    return out.empty() ? "none" : out;
}

std::vector<double> area_weighted_normals(const Mesh& mesh) {
    std::vector<double> sum(3 * mesh.vertex_count(), 0.0);
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
        const float* a = &mesh.positions[3 * size_t(mesh.indices[3 * t])];
        const float* b = &mesh.positions[3 * size_t(mesh.indices[3 * t + 1])];
        const float* c = &mesh.positions[3 * size_t(mesh.indices[3 * t + 2])];
        double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        for (int k = 0; k < 3; ++k)
            for (int q = 0; q < 3; ++q)
                sum[3 * size_t(mesh.indices[3 * t + size_t(k)]) + size_t(q)] += n[q];
    }
    return sum;
}

std::vector<float> smooth_vertex_normals(const Mesh& mesh) {
    const std::vector<double> n = area_weighted_normals(mesh);
    std::vector<float> out(n.size());
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
        double l = std::sqrt(n[3 * v] * n[3 * v] + n[3 * v + 1] * n[3 * v + 1] + n[3 * v + 2] * n[3 * v + 2]);
        for (int q = 0; q < 3; ++q)
            out[3 * v + size_t(q)] = l > 0 ? float(n[3 * v + size_t(q)] / l) : 0.0f;
    }
    return out;
}

double bounding_box_diagonal(const float* positions, size_t vertex_count) {
    if (vertex_count == 0) return 0.0;
    double lo[3] = {positions[0], positions[1], positions[2]};
    double hi[3] = {lo[0], lo[1], lo[2]};
    for (size_t i = 1; i < vertex_count; ++i)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], double(positions[3 * i + k]));
            hi[k] = std::max(hi[k], double(positions[3 * i + k]));
        }
    double dx = hi[0] - lo[0], dy = hi[1] - lo[1], dz = hi[2] - lo[2];
    return std::sqrt(dx * dx + dy * dy + dz * dz);
}

std::vector<std::pair<uint32_t, uint32_t>> sorted_edges(const Mesh& mesh) {
    std::vector<std::pair<uint32_t, uint32_t>> edges;
    edges.reserve(mesh.indices.size());
    for (size_t t = 0; t < mesh.triangle_count(); ++t)
        for (int k = 0; k < 3; ++k) {
            uint32_t a = mesh.indices[3 * t + k], b = mesh.indices[3 * t + (k + 1) % 3];
            edges.emplace_back(std::min(a, b), std::max(a, b));
        }
    std::sort(edges.begin(), edges.end());
    return edges;
}

} // namespace lod
