// lodlab core, internal: a glTF file as tinygltf reads it, its accessors read with every check a
// hostile file needs, and its triangle primitives gathered into a RawMesh. Shared by the
// flattening reader (io/gltf.cpp) and the scene kept whole (io/gltf_scene.cpp); include only
// from core/io/*.cpp.
#pragma once

#include "io/formats.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

namespace lod {
namespace detail {

// Reads accessors with every check a hostile file needs.
class AccessorReader {
public:
    AccessorReader(const tinygltf::Model& model, const std::string& name, size_t file_size)
        : m_(model), name_(name), file_size_(file_size) {}

    size_t count(int index) const { return accessor(index).count; }

    /// All `components` values of every element as doubles (normalised integers to [0,1] or
    /// [-1,1]), sparse substitution applied.
    std::vector<double> read(int index, int components, const char* what) const {
        const tinygltf::Accessor& a = accessor(index);
        int have = tinygltf::GetNumComponentsInType(uint32_t(a.type));
        if (have != components && !(components == 4 && have == 3))
            fail(std::string(what) + " accessor has " + std::to_string(have) + " components, expected " +
                 std::to_string(components));
        // checked against the bytes before anything is allocated: an accessor with a buffer view
        // is bounded by it; one without (zeros, sparse values on top) by the file's size
        View v{nullptr, 0};
        if (a.bufferView >= 0)
            v = view(a.bufferView, a.byteOffset, a.componentType, have, a.count, what);
        else if (a.count > 4 * file_size_ + 1024)
            fail(std::string(what) + " accessor without a buffer view is larger than the file could describe");
        std::vector<double> out(a.count * size_t(components), 1.0);
        if (a.bufferView >= 0) {
            for (size_t i = 0; i < a.count; ++i)
                for (int c = 0; c < have; ++c)
                    out[i * size_t(components) + size_t(c)] = value(v, i, c, a.componentType, a.normalized);
        } else {
            for (size_t i = 0; i < a.count; ++i)
                for (int c = 0; c < have; ++c)
                    out[i * size_t(components) + size_t(c)] = 0.0;
        }
        if (a.sparse.isSparse) {
            size_t n = size_t(std::max(0, a.sparse.count));
            if (n > a.count) fail(std::string(what) + " sparse count exceeds the accessor");
            View iv = view(a.sparse.indices.bufferView, size_t(std::max(0, a.sparse.indices.byteOffset)),
                           a.sparse.indices.componentType, 1, n, what);
            View vv = view(a.sparse.values.bufferView, size_t(std::max(0, a.sparse.values.byteOffset)), a.componentType,
                           have, n, what);
            for (size_t j = 0; j < n; ++j) {
                double at = value(iv, j, 0, a.sparse.indices.componentType, false);
                if (!(at >= 0) || size_t(at) >= a.count) fail(std::string(what) + " sparse index out of range");
                for (int c = 0; c < have; ++c)
                    out[size_t(at) * size_t(components) + size_t(c)] = value(vv, j, c, a.componentType, a.normalized);
            }
        }
        for (double x : out)
            if (!std::isfinite(x)) fail(std::string(what) + " holds a value that is not finite");
        return out;
    }

    /// Indices (any unsigned type).
    std::vector<uint32_t> indices(int index, size_t vertex_count) const {
        const tinygltf::Accessor& a = accessor(index);
        if (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
            a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            fail("indices are not of an unsigned integer type");
        std::vector<double> v = read(index, 1, "index");
        std::vector<uint32_t> out(v.size());
        for (size_t i = 0; i < v.size(); ++i) {
            if (v[i] >= double(vertex_count))
                fail("index " + std::to_string((unsigned long long)v[i]) + " out of range (" +
                     std::to_string(vertex_count) + " vertices)");
            out[i] = uint32_t(v[i]);
        }
        return out;
    }

    /// Every element's bytes as the file stores them (no conversion), packed one after another
    /// with no stride, sparse substitution applied; *element the size of one. Accessors of
    /// MAT types (never a vertex attribute) are refused.
    std::string raw_elements(int index, size_t* element) const {
        const tinygltf::Accessor& a = accessor(index);
        if (a.type == TINYGLTF_TYPE_MAT2 || a.type == TINYGLTF_TYPE_MAT3 || a.type == TINYGLTF_TYPE_MAT4)
            fail("a vertex attribute accessor holds matrices");
        int components = tinygltf::GetNumComponentsInType(uint32_t(a.type));
        int size = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
        if (components <= 0 || size <= 0) fail("an accessor has an unknown type");
        const size_t e = size_t(components) * size_t(size);
        *element = e;
        if (a.bufferView < 0 && a.count > 4 * file_size_ + 1024)
            fail("an accessor without a buffer view is larger than the file could describe");
        std::string out(a.count * e, '\0');
        if (a.bufferView >= 0) {
            View v = view(a.bufferView, a.byteOffset, a.componentType, components, a.count, "an");
            for (size_t i = 0; i < a.count; ++i)
                std::memcpy(&out[i * e], v.data + i * v.stride, e);
        }
        if (a.sparse.isSparse) {
            size_t n = size_t(std::max(0, a.sparse.count));
            if (n > a.count) fail("a sparse count exceeds its accessor");
            View iv = view(a.sparse.indices.bufferView, size_t(std::max(0, a.sparse.indices.byteOffset)),
                           a.sparse.indices.componentType, 1, n, "a sparse");
            View vv = view(a.sparse.values.bufferView, size_t(std::max(0, a.sparse.values.byteOffset)), a.componentType,
                           components, n, "a sparse");
            for (size_t j = 0; j < n; ++j) {
                double at = value(iv, j, 0, a.sparse.indices.componentType, false);
                if (!(at >= 0) || size_t(at) >= a.count) fail("a sparse index is out of range");
                std::memcpy(&out[size_t(at) * e], vv.data + j * vv.stride, e);
            }
        }
        return out;
    }

    /// Component c of element i of packed raw_elements() bytes, as the number stored (not normalised).
    static double raw_value(const std::string& packed, size_t element, size_t i, int c, int component_type) {
        View v{reinterpret_cast<const unsigned char*>(packed.data()) + i * element, element};
        return value(v, 0, c, component_type, false);
    }

    [[noreturn]] void fail(const std::string& problem) const { throw InputError(name_, problem); }

private:
    struct View {
        const unsigned char* data;
        size_t stride;
    };

    const tinygltf::Accessor& accessor(int index) const {
        if (index < 0 || size_t(index) >= m_.accessors.size())
            fail("accessor " + std::to_string(index) + " does not exist");
        return m_.accessors[size_t(index)];
    }

    View view(int index, size_t offset, int component_type, int components, size_t count, const char* what) const {
        if (index < 0 || size_t(index) >= m_.bufferViews.size())
            fail(std::string(what) + " accessor's buffer view does not exist");
        const tinygltf::BufferView& bv = m_.bufferViews[size_t(index)];
        if (bv.buffer < 0 || size_t(bv.buffer) >= m_.buffers.size()) fail("a buffer view names no buffer");
        const tinygltf::Buffer& b = m_.buffers[size_t(bv.buffer)];
        if (bv.byteOffset > b.data.size() || bv.byteLength > b.data.size() - bv.byteOffset)
            fail("buffer view " + std::to_string(index) + " runs past its buffer (missing or short .bin?)");
        int size = tinygltf::GetComponentSizeInBytes(uint32_t(component_type));
        if (size <= 0) fail(std::string(what) + " accessor has an unknown component type");
        size_t element = size_t(size) * size_t(components);
        size_t stride = bv.byteStride ? bv.byteStride : element;
        if (stride < element) fail(std::string(what) + " accessor's stride is smaller than its element");
        if (count > 0 && (offset > bv.byteLength || (count - 1) > (bv.byteLength - offset) / stride ||
                          offset + (count - 1) * stride + element > bv.byteLength))
            fail(std::string(what) + " accessor runs past its buffer view");
        return {b.data.data() + bv.byteOffset + offset, stride};
    }

    static double value(const View& v, size_t i, int c, int type, bool normalized) {
        const unsigned char* p = v.data + i * v.stride;
        switch (type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float f;
            std::memcpy(&f, p + 4 * c, 4);
            return f;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
            uint8_t x = p[c];
            return normalized ? x / 255.0 : x;
        }
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            int8_t x;
            std::memcpy(&x, p + c, 1);
            return normalized ? std::max(x / 127.0, -1.0) : x;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t x;
            std::memcpy(&x, p + 2 * c, 2);
            return normalized ? x / 65535.0 : x;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t x;
            std::memcpy(&x, p + 2 * c, 2);
            return normalized ? std::max(x / 32767.0, -1.0) : x;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            uint32_t x;
            std::memcpy(&x, p + 4 * c, 4);
            return x;
        }
        default:
            return 0;
        }
    }

    const tinygltf::Model& m_;
    const std::string& name_;
    size_t file_size_;
};

/// Loads a .gltf or .glb from memory: buffers read (a .gltf's .bin files from beside `name` when
/// `context` reads companions), images kept as their bytes and never decoded, compressed meshes
/// refused. Appends to *warnings what a user should know (extensions lodlab does not interpret,
/// tinygltf's own warnings, a missing external image among them). Throws InputError.
void load_gltf_model(std::string_view bytes, const std::string& name, const ReadContext& context,
                     tinygltf::Model* model, std::vector<std::string>* warnings);

/// The bytes the buffers of `model` hold together with the file's own: the bound on what an
/// accessor without a buffer view may describe.
size_t gltf_data_size(const tinygltf::Model& model, size_t file_size);

/// A column-major 4x4 matrix, as glTF stores them.
using GltfMatrix = std::array<double, 16>;
GltfMatrix matrix_identity();
GltfMatrix matrix_multiply(const GltfMatrix& a, const GltfMatrix& b);
/// T * R * S of a translation, a unit quaternion (x, y, z, w) and a scale.
GltfMatrix trs_matrix(const double translation[3], const double rotation[4], const double scale[3]);
/// A node's translation, rotation and scale, glTF's defaults where it gives none.
void node_trs(const tinygltf::Node& node, double translation[3], double rotation[4], double scale[3]);
/// A node's local transform: its matrix, or its translation, rotation and scale.
GltfMatrix node_matrix(const tinygltf::Node& node);
/// The inverse transpose of a transform's upper 3x3 times its determinant (the cofactors), row
/// major: what takes a normal into the transform's space, before it is made unit length.
std::array<double, 9> normal_matrix(const GltfMatrix& m);
/// out = normal_matrix(m) * n, for a normal n of m's space.
inline void apply_normal_matrix(const std::array<double, 9>& nm, const double n[3], double out[3]) {
    for (int r = 0; r < 3; ++r)
        out[r] = nm[size_t(r * 3)] * n[0] + nm[size_t(r * 3 + 1)] * n[1] + nm[size_t(r * 3 + 2)] * n[2];
}

/// A node of the default scene that draws a mesh, and its world transform.
struct GltfInstance {
    int node; ///< -1 for a file without nodes (each mesh drawn once, untransformed)
    int mesh;
    GltfMatrix world;
};
/// The default scene's instances, depth first, children in order (the flattening order; a file
/// without a scene: every node as a root). Throws InputError for a node that does not exist or
/// a cycle.
std::vector<GltfInstance> scene_instances(const tinygltf::Model& model, const std::string& name);

struct GatheredPrimitive {
    size_t instance; ///< index into scene_instances()
    const tinygltf::Primitive* primitive;
    uint32_t first_vertex; ///< its vertex 0 in the RawMesh (the others follow in order)
};
/// Where flatten_gltf put each triangle primitive it gathered, in order.
struct FlattenTrace {
    std::vector<GltfInstance> instances; ///< scene_instances(), as flattened
    std::vector<GatheredPrimitive> primitives;
};
/// The default scene as one RawMesh in world space (parse_gltf after load_gltf_model), with
/// `warnings` first among its own; *trace (optional) says where each primitive went.
RawMesh flatten_gltf(const tinygltf::Model& model, const std::string& name, size_t data_size,
                     const ReadContext& context, std::vector<std::string> warnings, FlattenTrace* trace);

/// A .glb file: the JSON chunk (padded with spaces) and, when `bin_chunk`, the binary chunk
/// `bin` (already padded to 4 bytes).
std::string glb_container(std::string json, const std::string& bin, bool bin_chunk);

/// Gathers triangle primitives into a RawMesh: positions (transformed by a node's matrix, or as
/// they are), NORMAL, TEXCOORD_0 and COLOR_0 per vertex, TRIANGLE_STRIP and TRIANGLE_FAN
/// triangulated (alternate strip triangles flipped), one material per primitive.
class PrimitiveGatherer {
public:
    PrimitiveGatherer(RawMesh* raw, const AccessorReader& reader, const std::string& name, bool materials)
        : raw_(raw), reader_(reader), name_(name), materials_(materials) {
        raw_->face_offsets.assign(1, 0);
    }
    /// True for the modes gathered (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN).
    static bool is_triangles(const tinygltf::Primitive& prim);
    /// Appends `prim`'s vertices and triangles; `world` is a column-major 4x4 matrix or null
    /// (the mesh's own space). Returns the raw vertex of the primitive's vertex 0 (the others
    /// follow in order). Throws InputError.
    uint32_t append(const tinygltf::Primitive& prim, const double* world, uint32_t material);
    /// Moves the per-corner attribute indices into the RawMesh (an attribute no primitive has is dropped).
    void finish();

private:
    RawMesh* raw_;
    const AccessorReader& reader_;
    const std::string& name_;
    bool materials_;
    bool any_normal_ = false, any_uv_ = false, any_color_ = false;
    std::vector<uint32_t> normal_idx_, uv_idx_, color_idx_;
};

} // namespace detail
} // namespace lod
