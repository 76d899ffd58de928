// lodlab core: the glTF 2.0 reader (.gltf and .glb, through tinygltf) and writer.
//
// Reading flattens the default scene into one mesh: every TRIANGLES, TRIANGLE_STRIP and
// TRIANGLE_FAN primitive of every node that has a mesh, in world space (the node's transform,
// normals by its inverse transpose), each glTF material a lodlab material. The accessors are
// read through one checked path that handles every component type, `normalized`, byte strides
// and sparse substitution, so KHR_mesh_quantization's integer attributes read like floats.
// What a flattened mesh cannot keep (skins, animations, morph targets, points and lines,
// instancing) is named in one warning; compressed primitives are refused. docs/formats.md.
//
// Writing builds the glTF JSON itself (nlohmann/json): one mesh with one primitive per material,
// POSITION, NORMAL, TEXCOORD_0, COLOR_0 and indices, materials as metallic-roughness base colour
// (factor and texture); a .glb embeds its buffer and images, a .gltf writes NAME.bin and copies
// the textures beside it.
#include "io/gltf_model.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>

namespace lod {
namespace detail {

using Matrix = GltfMatrix;

GltfMatrix matrix_identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

GltfMatrix matrix_multiply(const GltfMatrix& a, const GltfMatrix& b) {
    GltfMatrix r{};
    for (int c = 0; c < 4; ++c)
        for (int rr = 0; rr < 4; ++rr) {
            double s = 0;
            for (int k = 0; k < 4; ++k)
                s += a[k * 4 + rr] * b[c * 4 + k];
            r[c * 4 + rr] = s;
        }
    return r;
}

GltfMatrix trs_matrix(const double translation[3], const double rotation[4], const double scale[3]) {
    GltfMatrix t = matrix_identity(), s = matrix_identity();
    for (int i = 0; i < 3; ++i) {
        t[size_t(12 + i)] = translation[i];
        s[size_t(i * 5)] = scale[i];
    }
    const double x = rotation[0], y = rotation[1], z = rotation[2], w = rotation[3];
    GltfMatrix r = {1 - 2 * (y * y + z * z),
                    2 * (x * y + z * w),
                    2 * (x * z - y * w),
                    0,
                    2 * (x * y - z * w),
                    1 - 2 * (x * x + z * z),
                    2 * (y * z + x * w),
                    0,
                    2 * (x * z + y * w),
                    2 * (y * z - x * w),
                    1 - 2 * (x * x + y * y),
                    0,
                    0,
                    0,
                    0,
                    1};
    return matrix_multiply(t, matrix_multiply(r, s));
}

GltfMatrix node_matrix(const tinygltf::Node& n) {
    if (n.matrix.size() == 16) {
        GltfMatrix m;
        std::copy(n.matrix.begin(), n.matrix.end(), m.begin());
        return m;
    }
    double t[3], r[4], s[3];
    node_trs(n, t, r, s);
    return trs_matrix(t, r, s);
}

void node_trs(const tinygltf::Node& n, double t[3], double r[4], double s[3]) {
    t[0] = t[1] = t[2] = 0;
    r[0] = r[1] = r[2] = 0;
    r[3] = 1;
    s[0] = s[1] = s[2] = 1;
    if (n.translation.size() == 3) std::copy(n.translation.begin(), n.translation.end(), t);
    if (n.rotation.size() == 4) std::copy(n.rotation.begin(), n.rotation.end(), r);
    if (n.scale.size() == 3) std::copy(n.scale.begin(), n.scale.end(), s);
}

// The inverse transpose of the upper 3x3 (for normals), up to scale.
std::array<double, 9> normal_matrix(const Matrix& m) {
    auto a = [&](int r, int c) { return m[size_t(c * 4 + r)]; };
    std::array<double, 9> cof = {a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1), a(1, 2) * a(2, 0) - a(1, 0) * a(2, 2),
                                 a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0), a(0, 2) * a(2, 1) - a(0, 1) * a(2, 2),
                                 a(0, 0) * a(2, 2) - a(0, 2) * a(2, 0), a(0, 1) * a(2, 0) - a(0, 0) * a(2, 1),
                                 a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1), a(0, 2) * a(1, 0) - a(0, 0) * a(1, 2),
                                 a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0)};
    return cof; // row r of the cofactor matrix = column r of the inverse transpose's scale multiple
}

namespace {

// An image's bytes from its buffer view, checked against the buffer; empty when they are not there.
std::string image_bytes(const tinygltf::Model& m, const tinygltf::Image& img) {
    if (img.bufferView < 0) return std::string(img.image.begin(), img.image.end());
    if (size_t(img.bufferView) >= m.bufferViews.size()) return {};
    const tinygltf::BufferView& bv = m.bufferViews[size_t(img.bufferView)];
    if (bv.buffer < 0 || size_t(bv.buffer) >= m.buffers.size()) return {};
    const std::vector<unsigned char>& b = m.buffers[size_t(bv.buffer)].data;
    if (bv.byteOffset > b.size() || bv.byteLength > b.size() - bv.byteOffset) return {};
    return std::string(reinterpret_cast<const char*>(b.data()) + bv.byteOffset, bv.byteLength);
}

// tinygltf hands every image's bytes here: kept as they are, never decoded (lodlab passes
// images through untouched).
bool keep_image_bytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
    // tinygltf 2.7 hands over an image's buffer view without checking it against its buffer (a
    // damaged .glb reads past the end): those bytes are taken later, checked (image_bytes)
    if (image->bufferView >= 0) {
        image->as_is = true;
        return true;
    }
    if (size < 0) return false;
    image->image.assign(bytes, bytes + size);
    image->as_is = true;
    return true;
}

const std::set<std::string>& understood_extensions() {
    static const std::set<std::string> known = {"KHR_mesh_quantization", "KHR_materials_emissive_strength",
                                                "KHR_texture_transform", "KHR_materials_unlit"};
    return known;
}

} // namespace

namespace {

// A glTF 1.0 file, which tinygltf refuses with a message about its JSON: a .glb of container
// version 1, or JSON whose asset version is 1.x or whose objects are keyed by id (glTF 1.0's
// dictionaries, where 2.0 has arrays).
bool is_gltf1(std::string_view bytes, bool binary) {
    if (binary) return bytes.size() >= 8 && bytes[4] == 1 && bytes[5] == 0 && bytes[6] == 0 && bytes[7] == 0;
    nlohmann::json j = nlohmann::json::parse(bytes, nullptr, false);
    if (!j.is_object()) return false;
    auto asset = j.find("asset");
    if (asset != j.end() && asset->is_object()) {
        auto version = asset->find("version");
        if (version != asset->end() && version->is_string()) return version->get<std::string>().rfind("1.", 0) == 0;
    }
    for (const char* key : {"accessors", "meshes", "nodes"}) {
        auto it = j.find(key);
        if (it != j.end() && it->is_object()) return true;
    }
    return false;
}

} // namespace

void load_gltf_model(std::string_view bytes, const std::string& name, const ReadContext& context,
                     tinygltf::Model* model, std::vector<std::string>* warnings) {
    if (bytes.empty()) throw InputError(name, "empty file");
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(keep_image_bytes, nullptr);
    std::string err, warn;
    // from memory, nothing is read from beside the file
    std::string base_dir = context.read_companions ? directory_of(name) : std::string("/nonexistent/");
    if (base_dir.empty()) base_dir = ".";
    bool binary = bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0;
    if (bytes.size() > UINT32_MAX) throw InputError(name, "file too large for glTF");
    bool ok =
        binary ? loader.LoadBinaryFromMemory(model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                             unsigned(bytes.size()), base_dir)
               : loader.LoadASCIIFromString(model, &err, &warn, bytes.data(), unsigned(bytes.size()), base_dir);
    // tinygltf refuses glTF 1.0 with a complaint about its JSON, or reads an empty scene from it
    if ((!ok || model->meshes.empty()) && is_gltf1(bytes, binary))
        throw InputError(name, "glTF 1.0, which lodlab does not read (it reads glTF 2.0: convert the file first)");
    if (!ok) {
        // tinygltf stops at a compressed primitive's accessors (no bufferView): name the cause
        for (const char* e : {"KHR_draco_mesh_compression", "EXT_meshopt_compression"})
            if (bytes.find(e) != std::string::npos)
                throw InputError(name, std::string("compressed with ") + e +
                                           ", which lodlab does not decode (decompress it first)");
        throw InputError(name, err.empty() ? "cannot parse glTF" : one_line(err));
    }
    for (const std::string& e : model->extensionsRequired)
        if (e == "KHR_draco_mesh_compression" || e == "EXT_meshopt_compression" || e == "KHR_meshopt_compression")
            throw InputError(name, "compressed with " + e + ", which lodlab does not decode (decompress it first)");
    for (const tinygltf::Mesh& mesh : model->meshes)
        for (const tinygltf::Primitive& prim : mesh.primitives)
            if (prim.extensions.count("KHR_draco_mesh_compression"))
                throw InputError(name, "a primitive is compressed with KHR_draco_mesh_compression, which lodlab does "
                                       "not decode (decompress it first)");
    {
        std::string unknown;
        for (const std::string& e : model->extensionsUsed)
            if (!understood_extensions().count(e)) unknown += (unknown.empty() ? "" : ", ") + e;
        if (!unknown.empty()) warnings->push_back("extensions lodlab does not interpret: " + unknown);
    }
    // tinygltf's warnings: a missing external image among them
    if (!warn.empty()) warnings->push_back("glTF: " + one_line(warn));
}

size_t gltf_data_size(const tinygltf::Model& model, size_t file_size) {
    size_t data_size = file_size;
    for (const tinygltf::Buffer& b : model.buffers)
        data_size += b.data.size();
    return data_size;
}

RawMesh parse_gltf(std::string_view bytes, const std::string& name, const ReadContext& context) {
    tinygltf::Model model;
    std::vector<std::string> warnings;
    load_gltf_model(bytes, name, context, &model, &warnings);
    return flatten_gltf(model, name, gltf_data_size(model, bytes.size()), context, std::move(warnings), nullptr);
}

std::vector<GltfInstance> scene_instances(const tinygltf::Model& model, const std::string& name) {
    std::vector<GltfInstance> instances;
    std::vector<int> roots;
    int scene = model.defaultScene >= 0 ? model.defaultScene : 0;
    if (size_t(scene) < model.scenes.size()) {
        roots = model.scenes[size_t(scene)].nodes;
    } else {
        for (size_t i = 0; i < model.nodes.size(); ++i)
            roots.push_back(int(i)); // no scene: every node, as a viewer would show them
    }
    std::vector<std::pair<int, Matrix>> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it)
        stack.emplace_back(*it, matrix_identity());
    size_t visited = 0;
    while (!stack.empty()) {
        auto [n, parent] = stack.back();
        stack.pop_back();
        if (n < 0 || size_t(n) >= model.nodes.size())
            throw InputError(name, "a scene names a node that does not exist");
        if (++visited > 4 * model.nodes.size() + 16) throw InputError(name, "the node hierarchy has a cycle");
        const tinygltf::Node& node = model.nodes[size_t(n)];
        Matrix world = matrix_multiply(parent, node_matrix(node));
        if (node.mesh >= 0) instances.push_back({n, node.mesh, world});
        for (auto c = node.children.rbegin(); c != node.children.rend(); ++c)
            stack.emplace_back(*c, world);
    }
    if (model.scenes.empty() && model.nodes.empty())
        for (size_t i = 0; i < model.meshes.size(); ++i)
            instances.push_back({-1, int(i), matrix_identity()});
    return instances;
}

RawMesh flatten_gltf(const tinygltf::Model& model, const std::string& name, size_t data_size,
                     const ReadContext& context, std::vector<std::string> warnings, FlattenTrace* trace) {
    RawMesh raw;
    raw.warnings = std::move(warnings);
    AccessorReader reader(model, name, data_size);

    // materials: glTF's, then one default for primitives without
    // a texture's image: a file beside the glTF, or bytes embedded in it
    auto image_of = [&](int texture, const std::string& material, MaterialTexture* out) {
        if (texture < 0 || size_t(texture) >= model.textures.size()) return;
        int source = model.textures[size_t(texture)].source;
        if (source < 0 || size_t(source) >= model.images.size()) return;
        const tinygltf::Image& img = model.images[size_t(source)];
        bool data_uri = img.uri.compare(0, 5, "data:") == 0;
        if (!img.uri.empty() && !data_uri) {
            out->path = directory_of(name) + img.uri;
            if (context.read_companions && !is_regular_file(out->path))
                raw.warnings.push_back(missing_texture_warning(out->path, material));
        } else {
            out->image = image_bytes(model, img);
            if (out->image.empty())
                raw.warnings.push_back("an image of material '" + material +
                                       "' lies outside its buffer: it is left out");
            out->mime = img.mimeType.empty() ? "image/png" : img.mimeType;
            if (data_uri) {
                size_t semi = img.uri.find(';');
                if (semi != std::string::npos && semi > 5) out->mime = img.uri.substr(5, semi - 5);
            }
        }
    };
    // the slots beyond the base colour; one on another texture coordinate set is left out
    auto slot = [&](int texture, int texcoord, const std::string& material, const char* what, MaterialTexture* out) {
        if (texture < 0) return;
        if (texcoord != 0) {
            raw.warnings.push_back("the " + std::string(what) + " texture of material '" + material +
                                   "' uses TEXCOORD_" + std::to_string(texcoord) +
                                   ", which the flattened mesh does not keep: it is left out");
            return;
        }
        image_of(texture, material, out);
    };
    for (const tinygltf::Material& gm : model.materials) {
        Material m;
        m.name = gm.name.empty() ? "material_" + std::to_string(raw.materials.size()) : gm.name;
        const auto& f = gm.pbrMetallicRoughness.baseColorFactor;
        for (size_t k = 0; k < 4 && k < f.size(); ++k)
            m.base_color[k] = std::isfinite(f[k]) ? float(std::max(0.0, std::min(1.0, f[k]))) : 1.0f;
        m.double_sided = gm.doubleSided;
        m.alpha_mode = gm.alphaMode == "MASK"    ? AlphaMode::Mask
                       : gm.alphaMode == "BLEND" ? AlphaMode::Blend
                                                 : AlphaMode::Opaque;
        if (std::isfinite(gm.alphaCutoff)) m.alpha_cutoff = float(std::max(0.0, std::min(1.0, gm.alphaCutoff)));
        MaterialTexture base;
        image_of(gm.pbrMetallicRoughness.baseColorTexture.index, m.name, &base);
        m.base_color_texture = base.path;
        m.base_color_image = base.image;
        m.base_color_image_mime = base.image.empty() ? "" : base.mime;
        auto unit = [](double x, float otherwise) {
            return std::isfinite(x) ? float(std::max(0.0, std::min(1.0, x))) : otherwise;
        };
        const tinygltf::PbrMetallicRoughness& pbr = gm.pbrMetallicRoughness;
        m.metallic = unit(pbr.metallicFactor, 1.0f);
        m.roughness = unit(pbr.roughnessFactor, 1.0f);
        slot(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord, m.name, "metallic-roughness",
             &m.metallic_roughness);
        slot(gm.normalTexture.index, gm.normalTexture.texCoord, m.name, "normal", &m.normal);
        if (std::isfinite(gm.normalTexture.scale)) m.normal_scale = float(gm.normalTexture.scale);
        slot(gm.occlusionTexture.index, gm.occlusionTexture.texCoord, m.name, "occlusion", &m.occlusion);
        m.occlusion_strength = unit(gm.occlusionTexture.strength, 1.0f);
        slot(gm.emissiveTexture.index, gm.emissiveTexture.texCoord, m.name, "emissive", &m.emissive);
        for (size_t k = 0; k < 3 && k < gm.emissiveFactor.size(); ++k)
            m.emissive_factor[k] = unit(gm.emissiveFactor[k], 0.0f);
        raw.materials.push_back(m);
    }
    uint32_t default_material = UINT32_MAX;

    // the scene's nodes, depth first, with their world transforms
    const std::vector<GltfInstance> instances = scene_instances(model, name);
    if (trace) trace->instances = instances;

    size_t skipped_primitives = 0, morph = 0;
    PrimitiveGatherer gather(&raw, reader, name, !model.materials.empty());
    for (size_t i = 0; i < instances.size(); ++i) {
        const int mesh_index = instances[i].mesh;
        if (mesh_index < 0 || size_t(mesh_index) >= model.meshes.size())
            throw InputError(name, "a node names a mesh that does not exist");
        for (const tinygltf::Primitive& prim : model.meshes[size_t(mesh_index)].primitives) {
            if (!PrimitiveGatherer::is_triangles(prim)) {
                ++skipped_primitives;
                continue;
            }
            if (!prim.targets.empty()) ++morph;
            uint32_t material = 0;
            if (prim.material >= 0 && size_t(prim.material) < model.materials.size()) {
                material = uint32_t(prim.material);
            } else if (!model.materials.empty()) {
                // a primitive without a material among ones with: glTF's default material, white
                if (default_material == UINT32_MAX) {
                    default_material = uint32_t(raw.materials.size());
                    raw.materials.emplace_back();
                    raw.materials.back().name = "lodlab_default";
                }
                material = default_material;
            }
            uint32_t first = gather.append(prim, instances[i].world.data(), material);
            if (trace) trace->primitives.push_back({i, &prim, first});
        }
    }
    gather.finish();
    if (raw.face_indices.empty()) {
        if (instances.empty()) throw InputError(name, "the scene holds no mesh");
        if (skipped_primitives)
            throw InputError(name, "holds only point or line primitives (" + std::to_string(skipped_primitives) +
                                       "), which lodlab does not simplify");
        throw InputError(name, "the scene's meshes hold no triangles");
    }
    std::string dropped;
    auto drop = [&](size_t n, const char* what) {
        if (n) dropped += (dropped.empty() ? "" : ", ") + std::to_string(n) + " " + what;
    };
    drop(skipped_primitives, "point or line primitives");
    drop(model.skins.size(), "skins");
    drop(model.animations.size(), "animations");
    drop(morph, "primitives with morph targets (their base shape is read)");
    if (!dropped.empty()) raw.warnings.push_back("read as one mesh in world space, without " + dropped);
    return raw;
}

bool PrimitiveGatherer::is_triangles(const tinygltf::Primitive& prim) {
    int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    return mode == TINYGLTF_MODE_TRIANGLES || mode == TINYGLTF_MODE_TRIANGLE_STRIP ||
           mode == TINYGLTF_MODE_TRIANGLE_FAN;
}

uint32_t PrimitiveGatherer::append(const tinygltf::Primitive& prim, const double* world, uint32_t material) {
    RawMesh& raw = *raw_;
    const std::string& name = name_;
    auto attr = [&](const char* key) {
        auto it = prim.attributes.find(key);
        return it == prim.attributes.end() ? -1 : it->second;
    };
    int pos_acc = attr("POSITION");
    if (pos_acc < 0) throw InputError(name, "a primitive has no POSITION");
    std::vector<double> pos = reader_.read(pos_acc, 3, "POSITION");
    size_t nv = pos.size() / 3;
    auto same_count = [&](int acc, const char* what) {
        if (reader_.count(acc) != nv)
            throw InputError(name, std::string(what) + " has " + std::to_string(reader_.count(acc)) +
                                       " elements, POSITION " + std::to_string(nv));
    };
    std::vector<double> nrm, uv, col;
    if (int a = attr("NORMAL"); a >= 0) {
        same_count(a, "NORMAL");
        nrm = reader_.read(a, 3, "NORMAL");
    }
    if (int a = attr("TEXCOORD_0"); a >= 0) {
        same_count(a, "TEXCOORD_0");
        uv = reader_.read(a, 2, "TEXCOORD_0");
    }
    if (int a = attr("COLOR_0"); a >= 0) {
        same_count(a, "COLOR_0");
        col = reader_.read(a, 4, "COLOR_0");
    }
    std::vector<uint32_t> idx;
    if (prim.indices >= 0) {
        idx = reader_.indices(prim.indices, nv);
    } else {
        idx.resize(nv);
        for (size_t i = 0; i < nv; ++i)
            idx[i] = uint32_t(i);
    }
    Matrix wm = matrix_identity();
    if (world) std::copy(world, world + 16, wm.begin());
    const double* w = wm.data();
    std::array<double, 9> nm = normal_matrix(wm);
    uint32_t base = uint32_t(raw.positions.size() / 3);
    if (raw.positions.size() / 3 + nv > UINT32_MAX / 2) throw InputError(name, "too many vertices");
    for (size_t i = 0; i < nv; ++i) {
        const double* p = &pos[3 * i];
        for (int r = 0; r < 3; ++r) {
            double x = w[r] * p[0] + w[4 + r] * p[1] + w[8 + r] * p[2] + w[12 + r];
            if (!std::isfinite(x) || std::fabs(x) > 3e38)
                throw InputError(name, "vertex " + std::to_string(i) + " has a coordinate that is not finite");
            raw.positions.push_back(float(x));
        }
        if (nrm.empty()) {
            raw.normals.insert(raw.normals.end(), {0.0f, 0.0f, 0.0f});
        } else {
            const double* q = &nrm[3 * i];
            double v[3];
            apply_normal_matrix(nm, q, v);
            double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            for (double c : v)
                raw.normals.push_back(l > 0 ? float(c / l) : 0.0f);
        }
        if (uv.empty())
            raw.uvs.insert(raw.uvs.end(), {0.0f, 0.0f});
        else
            raw.uvs.insert(raw.uvs.end(), {float(uv[2 * i]), float(uv[2 * i + 1])});
        for (int k = 0; k < 4; ++k)
            raw.colors.push_back(col.empty() ? 1.0f : float(col[4 * i + size_t(k)]));
    }
    auto emit = [&](uint32_t a, uint32_t b, uint32_t c) {
        for (uint32_t v : {a, b, c}) {
            uint32_t g = base + v;
            raw.face_indices.push_back(g);
            normal_idx_.push_back(nrm.empty() ? RawMesh::kNone : g);
            uv_idx_.push_back(uv.empty() ? RawMesh::kNone : g);
            color_idx_.push_back(col.empty() ? RawMesh::kNone : g);
        }
        raw.face_offsets.push_back(uint32_t(raw.face_indices.size()));
        if (materials_) raw.face_materials.push_back(material);
    };
    int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (idx.size() % 3 != 0)
            throw InputError(name, "a TRIANGLES primitive has " + std::to_string(idx.size()) +
                                       " indices, not a multiple of 3");
        for (size_t i = 0; i + 2 < idx.size(); i += 3)
            emit(idx[i], idx[i + 1], idx[i + 2]);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (size_t i = 0; i + 2 < idx.size(); ++i)
            if (i % 2 == 0)
                emit(idx[i], idx[i + 1], idx[i + 2]);
            else
                emit(idx[i + 1], idx[i], idx[i + 2]);
    } else {
        for (size_t i = 1; i + 1 < idx.size(); ++i)
            emit(idx[0], idx[i], idx[i + 1]);
    }
    any_normal_ = any_normal_ || !nrm.empty();
    any_uv_ = any_uv_ || !uv.empty();
    any_color_ = any_color_ || !col.empty();
    if (raw.face_indices.size() > UINT32_MAX / 2) throw InputError(name, "too many face corners");
    return base;
}

void PrimitiveGatherer::finish() {
    // the pools have an entry for every vertex (a default where its primitive lacks the
    // attribute), and a corner names its own vertex's entry or none
    RawMesh& raw = *raw_;
    if (any_normal_)
        raw.face_normal_indices = std::move(normal_idx_);
    else
        raw.normals.clear();
    if (any_uv_)
        raw.face_uv_indices = std::move(uv_idx_);
    else
        raw.uvs.clear();
    if (any_color_)
        raw.face_color_indices = std::move(color_idx_);
    else
        raw.colors.clear();
}

namespace {

std::string mime_of(const std::string& path) {
    std::string ext = file_extension(path);
    if (ext == "jpg" || ext == "jpeg") return "image/jpeg";
    if (ext == "png") return "image/png";
    return "";
}

// The binary buffer: views appended at 4-byte alignment.
struct Blob {
    std::string bytes;
    nlohmann::json views = nlohmann::json::array();
    int add(const void* data, size_t size, int target = 0) {
        while (bytes.size() % 4)
            bytes.push_back('\0');
        nlohmann::json v = {{"buffer", 0}, {"byteOffset", bytes.size()}, {"byteLength", size}};
        if (target) v["target"] = target;
        bytes.append(static_cast<const char*>(data), size);
        views.push_back(v);
        return int(views.size()) - 1;
    }
};

// The vertex accessors of `mesh` (its wedges, or its vertices when it has none): the
// primitives' "attributes" object.
nlohmann::json add_vertex_accessors(const Mesh& mesh, Blob& blob, nlohmann::json& accessors) {
    const Wedges& w = mesh.wedges;
    const bool wedges = mesh.has_attributes();
    const size_t nv = wedges ? w.count() : mesh.vertex_count();
    auto vertex_of = [&](size_t i) { return wedges ? w.vertex[i] : uint32_t(i); };
    std::vector<float> pos(3 * nv);
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < nv; ++i)
        for (int k = 0; k < 3; ++k) {
            float x = mesh.positions[3 * size_t(vertex_of(i)) + size_t(k)];
            pos[3 * i + size_t(k)] = x;
            lo[k] = std::min(lo[k], x);
            hi[k] = std::max(hi[k], x);
        }
    nlohmann::json attributes;
    auto add_accessor = [&](const std::vector<float>& data, const char* type, size_t components) {
        int view = blob.add(data.data(), data.size() * 4, 34962);
        accessors.push_back(
            {{"bufferView", view}, {"componentType", 5126}, {"count", data.size() / components}, {"type", type}});
        return int(accessors.size()) - 1;
    };
    int p = add_accessor(pos, "VEC3", 3);
    accessors[size_t(p)]["min"] = {lo[0], lo[1], lo[2]};
    accessors[size_t(p)]["max"] = {hi[0], hi[1], hi[2]};
    attributes["POSITION"] = p;
    if (wedges && !w.normal.empty()) {
        // glTF requires unit normals: a wedge without one takes its vertex's area-weighted normal
        const std::vector<double> fallback = area_weighted_normals(mesh);
        std::vector<float> nrm(3 * nv);
        for (size_t i = 0; i < nv; ++i) {
            double v[3] = {w.normal[3 * i], w.normal[3 * i + 1], w.normal[3 * i + 2]};
            double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            if (!(l > 1e-12)) {
                for (int q = 0; q < 3; ++q)
                    v[q] = fallback[3 * size_t(w.vertex[i]) + size_t(q)];
                l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                if (!(l > 1e-12)) {
                    v[0] = 0, v[1] = 0, v[2] = 1;
                    l = 1;
                }
            }
            for (int q = 0; q < 3; ++q)
                nrm[3 * i + size_t(q)] = float(v[q] / l);
        }
        attributes["NORMAL"] = add_accessor(nrm, "VEC3", 3);
    }
    if (wedges && !w.uv.empty()) attributes["TEXCOORD_0"] = add_accessor(w.uv, "VEC2", 2);
    if (wedges && !w.color.empty()) attributes["COLOR_0"] = add_accessor(w.color, "VEC4", 4);
    return attributes;
}

// One primitive per material that `mesh` uses, on the vertex accessors `attributes`.
nlohmann::json add_primitives(const Mesh& mesh, const nlohmann::json& attributes, bool has_materials, Blob& blob,
                              nlohmann::json& accessors) {
    const std::vector<uint32_t>& corners = mesh.has_attributes() ? mesh.wedges.corner : mesh.indices;
    std::map<uint32_t, std::vector<uint32_t>> groups;
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
        std::vector<uint32_t>& g = groups[mesh.triangle_material(t)];
        g.insert(g.end(), {corners[3 * t], corners[3 * t + 1], corners[3 * t + 2]});
    }
    nlohmann::json primitives = nlohmann::json::array();
    for (const auto& [material, idx] : groups) {
        int view = blob.add(idx.data(), idx.size() * 4, 34963);
        accessors.push_back({{"bufferView", view}, {"componentType", 5125}, {"count", idx.size()}, {"type", "SCALAR"}});
        nlohmann::json prim = {{"attributes", attributes}, {"indices", accessors.size() - 1}, {"mode", 4}};
        if (has_materials) prim["material"] = material;
        primitives.push_back(prim);
    }
    return primitives;
}

} // namespace

std::string glb_container(std::string json, const std::string& bin, bool bin_chunk) {
    while (json.size() % 4)
        json.push_back(' ');
    std::string out;
    auto u32 = [&](uint32_t x) { out.append(reinterpret_cast<const char*>(&x), 4); };
    out += "glTF";
    u32(2);
    u32(uint32_t(12 + 8 + json.size() + (bin_chunk ? 8 + bin.size() : 0)));
    u32(uint32_t(json.size()));
    out += "JSON";
    out += json;
    if (bin_chunk) {
        u32(uint32_t(bin.size()));
        out.append("BIN\0", 4);
        out += bin;
    }
    return out;
}

std::vector<OutputFile> encode_gltf(const Mesh& mesh, const std::string& path) {
    return encode_gltf_lods({&mesh}, false, {}, path);
}

std::vector<OutputFile> encode_gltf_lods(const std::vector<const Mesh*>& levels, bool shared_vertices,
                                         const std::vector<double>& screen_coverage, const std::string& path) {
    if (levels.empty()) throw InputError(path, "no level to write");
    const bool glb = file_extension(path) == "glb";
    const Mesh& mesh = *levels[0];
    std::vector<OutputFile> files;
    nlohmann::json doc;
    doc["asset"] = {{"version", "2.0"}, {"generator", "lodlab"}};
    Blob blob;
    nlohmann::json accessors = nlohmann::json::array();

    // one mesh and one node per level; with shared vertices, the levels' primitives differ in
    // their index accessors only
    nlohmann::json meshes = nlohmann::json::array(), nodes = nlohmann::json::array();
    nlohmann::json shared;
    for (size_t k = 0; k < levels.size(); ++k) {
        const Mesh& level = *levels[k];
        nlohmann::json attributes;
        if (shared_vertices && k > 0) {
            attributes = shared;
        } else {
            attributes = add_vertex_accessors(level, blob, accessors);
            if (k == 0) shared = attributes;
        }
        nlohmann::json m = {
            {"primitives", add_primitives(level, attributes, !mesh.materials.empty(), blob, accessors)}};
        nlohmann::json node = {{"mesh", k}};
        if (levels.size() > 1) {
            m["name"] = "LOD" + std::to_string(k);
            node["name"] = "LOD" + std::to_string(k);
        }
        meshes.push_back(m);
        nodes.push_back(node);
    }
    if (levels.size() > 1) {
        // MSFT_lod: the scene's node is the finest level, `ids` the coarser ones in order; the
        // screen-coverage hints go in its extras (docs/formats.md, LOD chains)
        nlohmann::json ids = nlohmann::json::array();
        for (size_t k = 1; k < levels.size(); ++k)
            ids.push_back(k);
        nodes[0]["extensions"] = {{"MSFT_lod", {{"ids", ids}}}};
        if (!screen_coverage.empty()) nodes[0]["extras"] = {{"MSFT_screencoverage", screen_coverage}};
        doc["extensionsUsed"] = {"MSFT_lod"};
    }
    // materials, textures and images (every level has the first's materials)
    nlohmann::json materials = nlohmann::json::array(), textures = nlohmann::json::array(),
                   images = nlohmann::json::array();
    std::string dir = directory_of(path);
    TextureNames names;
    std::vector<std::string> image_keys; // per image: "file:PATH" or "bytes:..."
    // one image a distinct source (a file, or embedded bytes), shared by the slots that use it;
    // returns the texture's index, -1 when there is none or it cannot be read
    auto texture_for = [&](const std::string& source, std::string bytes, std::string mime,
                           const std::string& material) {
        std::string key = source.empty() ? "bytes:" + bytes : "file:" + source;
        for (size_t i = 0; i < image_keys.size(); ++i)
            if (image_keys[i] == key) return int(i);
        if (source.empty() && bytes.empty()) return -1;
        nlohmann::json image;
        bool fresh = false;
        if (!source.empty()) {
            mime = mime_of(source);
            if (glb) {
                if (!read_regular_file(source, size_t(1) << 30, &bytes)) {
                    files.push_back(
                        {"", "texture " + source + " cannot be read: material '" + material + "' is written without it",
                         "", true});
                    bytes.clear();
                }
            } else {
                std::string name = names.for_file(source, &fresh);
                OutputFile copy;
                copy.path = dir + name;
                copy.copy_from = source;
                files.push_back(copy);
                image = {{"uri", name}};
            }
        }
        if (image.is_null() && !bytes.empty()) {
            if (mime.empty()) mime = "image/png";
            if (glb) {
                image = {{"bufferView", blob.add(bytes.data(), bytes.size())}, {"mimeType", mime}};
            } else {
                std::string name = names.for_bytes(bytes, file_stem(path), extension_of_mime(mime), &fresh);
                files.push_back({dir + name, bytes, ""});
                image = {{"uri", name}};
            }
        }
        if (image.is_null()) return -1;
        images.push_back(image);
        textures.push_back({{"source", images.size() - 1}});
        image_keys.push_back(key);
        return int(textures.size()) - 1;
    };
    for (size_t m = 0; m < mesh.materials.size(); ++m) {
        const Material& mat = mesh.materials[m];
        nlohmann::json pbr = {
            {"baseColorFactor", {mat.base_color[0], mat.base_color[1], mat.base_color[2], mat.base_color[3]}},
            {"metallicFactor", mat.metallic},
            {"roughnessFactor", mat.roughness}};
        int index = texture_for(mat.base_color_texture, mat.base_color_image, mat.base_color_image_mime, mat.name);
        if (index >= 0) pbr["baseColorTexture"] = {{"index", index}};
        auto other = [&](const MaterialTexture& t) { return texture_for(t.path, t.image, t.mime, mat.name); };
        int metallic_roughness = other(mat.metallic_roughness), normal = other(mat.normal),
            occlusion = other(mat.occlusion), emissive = other(mat.emissive);
        if (metallic_roughness >= 0) pbr["metallicRoughnessTexture"] = {{"index", metallic_roughness}};
        nlohmann::json jm = {{"name", mat.name}, {"pbrMetallicRoughness", pbr}};
        if (normal >= 0) {
            jm["normalTexture"] = {{"index", normal}};
            if (mat.normal_scale != 1) jm["normalTexture"]["scale"] = mat.normal_scale;
        }
        if (occlusion >= 0) {
            jm["occlusionTexture"] = {{"index", occlusion}};
            if (mat.occlusion_strength != 1) jm["occlusionTexture"]["strength"] = mat.occlusion_strength;
        }
        if (emissive >= 0) jm["emissiveTexture"] = {{"index", emissive}};
        if (mat.emissive_factor[0] != 0 || mat.emissive_factor[1] != 0 || mat.emissive_factor[2] != 0)
            jm["emissiveFactor"] = {mat.emissive_factor[0], mat.emissive_factor[1], mat.emissive_factor[2]};
        if (mat.double_sided) jm["doubleSided"] = true;
        if (mat.alpha_mode == AlphaMode::Mask) {
            jm["alphaMode"] = "MASK";
            if (mat.alpha_cutoff != 0.5f) jm["alphaCutoff"] = mat.alpha_cutoff;
        } else if (mat.alpha_mode == AlphaMode::Blend) {
            jm["alphaMode"] = "BLEND";
        }
        materials.push_back(jm);
    }

    while (blob.bytes.size() % 4)
        blob.bytes.push_back('\0');
    doc["meshes"] = meshes;
    doc["nodes"] = nodes;
    doc["scenes"] = {{{"nodes", {0}}}};
    doc["scene"] = 0;
    doc["accessors"] = accessors;
    doc["bufferViews"] = blob.views;
    nlohmann::json buffer = {{"byteLength", blob.bytes.size()}};
    if (!glb) {
        std::string bin = file_stem(path) + ".bin";
        buffer["uri"] = bin;
        files.push_back({dir + bin, blob.bytes, ""});
    }
    doc["buffers"] = {buffer};
    if (!materials.empty()) doc["materials"] = materials;
    if (!images.empty()) {
        doc["images"] = images;
        doc["textures"] = textures;
    }
    std::string json = doc.dump(glb ? -1 : 1);
    if (!glb) {
        files.push_back({path, json + "\n", ""});
        return files;
    }
    files.push_back({path, glb_container(std::move(json), blob.bytes, true), ""});
    return files;
}

} // namespace detail
} // namespace lod
