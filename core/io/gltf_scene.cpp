// lodlab core: a glTF asset kept whole (lodlab/scene.h; docs/formats.md, "Scenes kept whole").
//
// The file is read twice over: tinygltf checks it and loads its buffers (io/gltf_model.h), and
// its JSON is kept as nlohmann::json, so that writing it back touches only what a level
// changes: the primitives' accessors, and the buffer that holds them. Every other object,
// extension and extra goes out as it came in.
#include "io/gltf_model.h"
#include "lodlab/io.h"
#include "lodlab/scene.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <unordered_map>

namespace lod {

namespace {

using nlohmann::json;

// Extensions that name no accessor or buffer view (or only where this file renumbers them):
// with any other in use, unused accessors and views are kept, since it might refer to them.
bool renumbering_safe(const std::string& e) {
    static const std::set<std::string> known = {"KHR_texture_transform",  "KHR_lights_punctual",
                                                "KHR_mesh_quantization",  "KHR_texture_basisu",
                                                "EXT_texture_webp",       "EXT_texture_avif",
                                                "MSFT_texture_dds",       "KHR_xmp_json_ld",
                                                "KHR_animation_pointer",  "MSFT_lod",
                                                "EXT_mesh_gpu_instancing"};
    return known.count(e) || e.compare(0, 14, "KHR_materials_") == 0;
}

// Every place of the document that holds an accessor's index.
template <class F> void for_each_accessor_ref(json& doc, F f) {
    auto ref = [&](json& parent, const char* key) {
        if (parent.is_object() && parent.contains(key) && parent[key].is_number_integer()) f(parent[key]);
    };
    auto each_value = [&](json& object) {
        if (!object.is_object()) return;
        for (auto& item : object.items())
            if (item.value().is_number_integer()) f(item.value());
    };
    if (doc.contains("meshes") && doc["meshes"].is_array())
        for (json& mesh : doc["meshes"])
            if (mesh.contains("primitives") && mesh["primitives"].is_array())
                for (json& prim : mesh["primitives"]) {
                    if (prim.contains("attributes")) each_value(prim["attributes"]);
                    ref(prim, "indices");
                    if (prim.contains("targets") && prim["targets"].is_array())
                        for (json& t : prim["targets"])
                            each_value(t);
                }
    if (doc.contains("skins") && doc["skins"].is_array())
        for (json& skin : doc["skins"])
            ref(skin, "inverseBindMatrices");
    if (doc.contains("animations") && doc["animations"].is_array())
        for (json& anim : doc["animations"])
            if (anim.contains("samplers") && anim["samplers"].is_array())
                for (json& s : anim["samplers"]) {
                    ref(s, "input");
                    ref(s, "output");
                }
    if (doc.contains("nodes") && doc["nodes"].is_array())
        for (json& node : doc["nodes"])
            if (node.contains("extensions") && node["extensions"].contains("EXT_mesh_gpu_instancing")) {
                json& inst = node["extensions"]["EXT_mesh_gpu_instancing"];
                if (inst.contains("attributes")) each_value(inst["attributes"]);
            }
}

// Every place of the document that holds a buffer view's index (accessors first, then images).
template <class F> void for_each_view_ref(json& doc, F f) {
    auto ref = [&](json& parent, const char* key) {
        if (parent.is_object() && parent.contains(key) && parent[key].is_number_integer()) f(parent[key]);
    };
    if (doc.contains("accessors") && doc["accessors"].is_array())
        for (json& a : doc["accessors"]) {
            ref(a, "bufferView");
            if (a.contains("sparse") && a["sparse"].is_object()) {
                json& sp = a["sparse"];
                if (sp.contains("indices")) ref(sp["indices"], "bufferView");
                if (sp.contains("values")) ref(sp["values"], "bufferView");
            }
        }
    if (doc.contains("images") && doc["images"].is_array())
        for (json& img : doc["images"])
            ref(img, "bufferView");
}

std::string percent_decoded(const std::string& uri) {
    std::string out;
    for (size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
            std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
            out.push_back(char(std::stoi(uri.substr(i + 1, 2), nullptr, 16)));
            i += 2;
        } else {
            out.push_back(uri[i]);
        }
    }
    return out;
}

std::string image_mime(const std::string& path) {
    std::string ext = file_extension(path);
    if (ext == "jpg" || ext == "jpeg") return "image/jpeg";
    if (ext == "png") return "image/png";
    if (ext == "webp") return "image/webp";
    if (ext == "ktx2") return "image/ktx2";
    return "";
}

// A new accessor's data, before it has a buffer view.
struct FreshAccessor {
    json meta;          // the accessor without "bufferView"
    std::string bytes;  // packed elements, each padded to `stride`
    size_t stride = 0;  // 0: tightly packed (indices), else the elements' byteStride
    int target = 34962; // ARRAY_BUFFER, or 34963 for indices
};

} // namespace

struct GltfScene::Impl {
    std::string path;
    bool companions = true; // read from a file: its .bin files and images lie beside it
    tinygltf::Model model;
    json doc;
    size_t file_size = 0;
    // per mesh: the triangle primitives gathered by mesh(k), in order
    std::vector<std::vector<size_t>> triangle_primitives;
    std::map<size_t, Mesh> levels;
    struct Chain {
        std::vector<Mesh> levels;
        std::vector<double> screen_coverage;
    };
    std::map<size_t, Chain> chains;

    detail::AccessorReader reader() const {
        return detail::AccessorReader(model, path, detail::gltf_data_size(model, file_size));
    }
};

GltfScene::GltfScene(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GltfScene::GltfScene(GltfScene&&) noexcept = default;
GltfScene& GltfScene::operator=(GltfScene&&) noexcept = default;
GltfScene::~GltfScene() = default;

GltfScene GltfScene::read(const std::string& path, std::vector<std::string>* warnings) {
    std::string ext = file_extension(path);
    if (ext != "gltf" && ext != "glb") throw InputError(path, "a scene is read from .gltf or .glb");
    return from_bytes(read_file(path), path, true, warnings);
}

GltfScene GltfScene::parse(const std::string& bytes, const std::string& name, std::vector<std::string>* warnings) {
    return from_bytes(bytes, name, false, warnings);
}

GltfScene GltfScene::from_bytes(const std::string& bytes, const std::string& path, bool companions,
                                std::vector<std::string>* warnings) {
    auto impl = std::make_unique<Impl>();
    impl->path = path;
    impl->companions = companions;
    impl->file_size = bytes.size();
    std::vector<std::string> w;
    detail::ReadContext context;
    context.read_companions = companions;
    detail::load_gltf_model(bytes, path, context, &impl->model, &w);
    // the JSON as the file holds it (tinygltf has checked the container already)
    std::string text = bytes;
    if (bytes.compare(0, 4, "glTF") == 0) {
        uint32_t length = 0;
        if (bytes.size() < 20) throw InputError(path, "truncated .glb header");
        std::memcpy(&length, bytes.data() + 12, 4);
        if (length > bytes.size() - 20) throw InputError(path, "the .glb's JSON chunk runs past the file");
        text = bytes.substr(20, length);
    }
    try {
        impl->doc = json::parse(text);
    } catch (const std::exception& e) {
        throw InputError(path, std::string("cannot parse the glTF JSON: ") + e.what());
    }
    const tinygltf::Model& m = impl->model;
    impl->triangle_primitives.resize(m.meshes.size());
    for (size_t k = 0; k < m.meshes.size(); ++k)
        for (size_t j = 0; j < m.meshes[k].primitives.size(); ++j)
            if (detail::PrimitiveGatherer::is_triangles(m.meshes[k].primitives[j]))
                impl->triangle_primitives[k].push_back(j);
    if (warnings) warnings->insert(warnings->end(), w.begin(), w.end());
    return GltfScene(std::move(impl));
}

size_t GltfScene::mesh_count() const { return impl_->model.meshes.size(); }

SceneSummary GltfScene::summary() const {
    const tinygltf::Model& m = impl_->model;
    SceneSummary out;
    out.meshes = m.meshes.size();
    out.nodes = m.nodes.size();
    out.skins = m.skins.size();
    out.animations = m.animations.size();
    out.cameras = m.cameras.size();
    out.materials = m.materials.size();
    out.images = m.images.size();
    for (const tinygltf::Node& n : m.nodes)
        if (n.mesh >= 0) ++out.instances;
    for (size_t k = 0; k < m.meshes.size(); ++k) {
        if (has_triangles(k) && instance_count(k) > 0) ++out.meshes_drawn;
        for (const tinygltf::Primitive& p : m.meshes[k].primitives) {
            if (!p.targets.empty()) ++out.morph_primitives;
            if (!detail::PrimitiveGatherer::is_triangles(p)) ++out.point_line_primitives;
        }
    }
    return out;
}

size_t GltfScene::instance_count(size_t k) const {
    size_t n = 0;
    for (const tinygltf::Node& node : impl_->model.nodes)
        if (node.mesh >= 0 && size_t(node.mesh) == k) ++n;
    return n;
}

bool GltfScene::skinned_or_morphed(size_t k) const {
    const tinygltf::Model& m = impl_->model;
    if (k >= m.meshes.size()) return false;
    for (const tinygltf::Primitive& p : m.meshes[k].primitives)
        if (!p.targets.empty()) return true;
    for (const tinygltf::Node& node : m.nodes)
        if (node.mesh >= 0 && size_t(node.mesh) == k && node.skin >= 0) return true;
    return false;
}

bool GltfScene::has_triangles(size_t k) const {
    return k < impl_->triangle_primitives.size() && !impl_->triangle_primitives[k].empty();
}

size_t GltfScene::triangle_count(size_t k) const {
    if (!has_triangles(k)) return 0;
    const tinygltf::Mesh& mesh = impl_->model.meshes[k];
    detail::AccessorReader reader = impl_->reader();
    size_t n = 0;
    for (size_t j : impl_->triangle_primitives[k]) {
        const tinygltf::Primitive& p = mesh.primitives[j];
        auto pos = p.attributes.find("POSITION");
        size_t count =
            p.indices >= 0 ? reader.count(p.indices) : (pos == p.attributes.end() ? 0 : reader.count(pos->second));
        int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
        n += mode == TINYGLTF_MODE_TRIANGLES ? count / 3 : (count >= 3 ? count - 2 : 0);
    }
    return n;
}

std::string GltfScene::mesh_name(size_t k) const {
    const std::string& name = impl_->model.meshes.at(k).name;
    return name.empty() ? "mesh " + std::to_string(k) : name;
}

Mesh GltfScene::mesh(size_t k, FilterReport* report) const {
    const Impl& s = *impl_;
    if (!has_triangles(k)) throw InputError(s.path, "mesh " + std::to_string(k) + " holds no triangles");
    const tinygltf::Model& m = s.model;
    const tinygltf::Mesh& gm = m.meshes[k];
    detail::AccessorReader reader = s.reader();
    RawMesh raw;
    detail::PrimitiveGatherer gather(&raw, reader, s.path, true);
    std::vector<uint32_t> sources;
    for (size_t slot = 0; slot < s.triangle_primitives[k].size(); ++slot) {
        const tinygltf::Primitive& prim = gm.primitives[s.triangle_primitives[k][slot]];
        Material mat;
        if (prim.material >= 0 && size_t(prim.material) < m.materials.size()) {
            const tinygltf::Material& g = m.materials[size_t(prim.material)];
            mat.name = g.name;
            for (size_t c = 0; c < 4 && c < g.pbrMetallicRoughness.baseColorFactor.size(); ++c)
                mat.base_color[c] = float(g.pbrMetallicRoughness.baseColorFactor[c]);
            mat.double_sided = g.doubleSided;
        }
        if (mat.name.empty()) mat.name = "primitive " + std::to_string(s.triangle_primitives[k][slot]);
        raw.materials.push_back(mat);
        size_t corner0 = raw.face_indices.size();
        uint32_t base = gather.append(prim, nullptr, uint32_t(slot));
        // one wedge per distinct file vertex: vertices alike in every attribute (morph
        // targets too) are one, any difference (a tangent, a skin weight) keeps them apart
        size_t nv = raw.positions.size() / 3 - base;
        std::vector<std::string> columns;
        std::vector<size_t> sizes;
        auto add_column = [&](int accessor) {
            size_t e = 0;
            columns.push_back(reader.raw_elements(accessor, &e));
            sizes.push_back(e);
            if (columns.back().size() != nv * e)
                throw InputError(s.path, "an attribute's count differs from POSITION's in mesh " + std::to_string(k));
        };
        for (const auto& [name, accessor] : prim.attributes)
            add_column(accessor);
        for (const auto& target : prim.targets)
            for (const auto& [name, accessor] : target)
                add_column(accessor);
        std::unordered_map<std::string, uint32_t> first;
        std::vector<uint32_t> canonical(nv);
        std::string key;
        for (size_t i = 0; i < nv; ++i) {
            key.clear();
            for (size_t c = 0; c < columns.size(); ++c)
                key.append(columns[c], i * sizes[c], sizes[c]);
            canonical[i] = first.emplace(key, uint32_t(i)).first->second;
        }
        for (size_t c = corner0; c < raw.face_indices.size(); ++c)
            sources.push_back(base + canonical[raw.face_indices[c] - base]);
    }
    gather.finish();
    raw.face_source_ids = std::move(sources);
    FilterOptions options;
    options.keep_double_sided = true;
    options.keep_attributes = true;
    try {
        return filter_mesh(raw, s.path + " (" + mesh_name(k) + ")", report, options);
    } catch (const InputError&) {
        return Mesh{}; // no valid triangle left: the file's mesh stays as it is
    }
}

void GltfScene::set_level(size_t k, const Mesh& level) {
    if (!has_triangles(k)) throw InputError(impl_->path, "mesh " + std::to_string(k) + " holds no triangles");
    const Wedges& w = level.wedges;
    if (w.source.size() != w.count() || w.corner.size() != level.indices.size() || w.material.size() != w.count() ||
        level.materials.size() != impl_->triangle_primitives[k].size())
        throw InputError(impl_->path, "the level given for mesh " + std::to_string(k) + " is not one of its levels");
    impl_->levels[k] = level;
}

void GltfScene::set_lod_chain(size_t k, std::vector<Mesh> coarser, std::vector<double> screen_coverage) {
    if (!screen_coverage.empty() && screen_coverage.size() != coarser.size() + 1)
        throw InputError(impl_->path, "screen coverage needs one value per level");
    for (const Mesh& level : coarser) {
        const Wedges& w = level.wedges;
        if (!has_triangles(k) || w.source.size() != w.count() || w.corner.size() != level.indices.size() ||
            w.material.size() != w.count() || level.materials.size() != impl_->triangle_primitives[k].size())
            throw InputError(impl_->path, "a level given for mesh " + std::to_string(k) + " is not one of its levels");
    }
    impl_->chains[k] = {std::move(coarser), std::move(screen_coverage)};
}

std::vector<std::string> GltfScene::write(const std::string& path) const {
    std::vector<std::string> warnings;
    detail::write_output_files(encode(path, &warnings), &warnings);
    return warnings;
}

std::string GltfScene::to_glb(std::vector<std::string>* warnings) const {
    std::vector<std::string> w;
    std::vector<detail::OutputFile> files = encode("memory.glb", &w);
    if (warnings) warnings->insert(warnings->end(), w.begin(), w.end());
    return files.back().bytes;
}

std::vector<detail::OutputFile> GltfScene::encode(const std::string& path,
                                                  std::vector<std::string>* warnings_out) const {
    std::vector<std::string>& warnings = *warnings_out;
    const Impl& s = *impl_;
    const std::string ext = file_extension(path);
    if (ext != "gltf" && ext != "glb") throw InputError(path, "a scene is written as .gltf or .glb");
    const bool glb = ext == "glb";
    const tinygltf::Model& model = s.model;
    detail::AccessorReader reader = s.reader();
    json doc = s.doc;
    if (!doc.contains("accessors")) doc["accessors"] = json::array();
    const size_t old_accessors = doc["accessors"].size();
    std::vector<FreshAccessor> fresh;
    auto add_fresh = [&](FreshAccessor a) {
        fresh.push_back(std::move(a));
        return old_accessors + fresh.size() - 1;
    };

    // mesh k's primitives with `level` in place of its triangle primitives; null when none of
    // its triangles is left
    auto level_primitives = [&](size_t k, const Mesh& level) -> json {
        const tinygltf::Mesh& gm = model.meshes[k];
        const std::vector<size_t>& slots = s.triangle_primitives[k];
        // the raw vertex where each slot's vertices begin, as mesh(k) gathered them
        std::vector<uint32_t> base(slots.size() + 1, 0);
        for (size_t slot = 0; slot < slots.size(); ++slot) {
            auto pos = gm.primitives[slots[slot]].attributes.find("POSITION");
            base[slot + 1] = base[slot] + uint32_t(reader.count(pos->second));
        }
        const Wedges& w = level.wedges;
        std::vector<std::vector<uint32_t>> corners(slots.size());      // file vertex per corner
        std::vector<std::vector<const float*>> position(slots.size()); // per file vertex: its level position
        std::vector<std::vector<uint32_t>> wedge_of(slots.size());     // per file vertex: its level wedge
        for (size_t slot = 0; slot < slots.size(); ++slot) {
            position[slot].assign(base[slot + 1] - base[slot], nullptr);
            wedge_of[slot].assign(base[slot + 1] - base[slot], 0);
        }
        for (size_t t = 0; t < level.triangle_count(); ++t) {
            uint32_t slot = level.triangle_material(t);
            if (slot >= slots.size()) throw InputError(path, "a level names a primitive its mesh lacks");
            for (int c = 0; c < 3; ++c) {
                uint32_t wedge = w.corner[3 * t + size_t(c)];
                uint32_t src = w.source[wedge];
                if (src < base[slot] || src >= base[slot + 1])
                    throw InputError(path, "a level's triangle uses a vertex of another primitive");
                corners[slot].push_back(src - base[slot]);
                position[slot][src - base[slot]] = &level.positions[3 * size_t(w.vertex[wedge])];
                wedge_of[slot][src - base[slot]] = wedge;
            }
        }
        json primitives = s.doc["meshes"][k]["primitives"];
        std::vector<size_t> empty;
        for (size_t slot = 0; slot < slots.size(); ++slot) {
            const tinygltf::Primitive& prim = gm.primitives[slots[slot]];
            json& jp = primitives[slots[slot]];
            if (corners[slot].empty()) {
                empty.push_back(slots[slot]);
                continue;
            }
            // the file vertices the level uses, in the file's order
            std::vector<uint32_t> used, renumber(position[slot].size(), 0);
            for (uint32_t v = 0; v < uint32_t(position[slot].size()); ++v)
                if (position[slot][v]) {
                    renumber[v] = uint32_t(used.size());
                    used.push_back(v);
                }
            // moved: a level whose positions are not the file's own (QEM's optimal placement)
            std::vector<double> file_pos = reader.read(prim.attributes.at("POSITION"), 3, "POSITION");
            bool moved = false;
            for (uint32_t v : used)
                for (int c = 0; c < 3; ++c)
                    if (float(file_pos[3 * v + size_t(c)]) != position[slot][v][c]) moved = true;

            auto copy_accessor = [&](int accessor, bool is_position) {
                const tinygltf::Accessor& a = model.accessors[size_t(accessor)];
                FreshAccessor f;
                const json& old = doc["accessors"][size_t(accessor)];
                if (is_position && moved) {
                    f.meta = {{"componentType", 5126}, {"type", "VEC3"}, {"count", used.size()}};
                    std::vector<float> lo(3, INFINITY), hi(3, -INFINITY);
                    f.bytes.resize(12 * used.size());
                    for (size_t i = 0; i < used.size(); ++i) {
                        const float* p = position[slot][used[i]];
                        std::memcpy(&f.bytes[12 * i], p, 12);
                        for (size_t c = 0; c < 3; ++c) {
                            lo[c] = std::min(lo[c], p[c]);
                            hi[c] = std::max(hi[c], p[c]);
                        }
                    }
                    f.meta["min"] = lo;
                    f.meta["max"] = hi;
                    return add_fresh(std::move(f));
                }
                size_t e = 0;
                std::string packed = reader.raw_elements(accessor, &e);
                const size_t stride = (e + 3) / 4 * 4;
                f.meta = {
                    {"componentType", a.componentType}, {"type", old.value("type", "SCALAR")}, {"count", used.size()}};
                if (a.normalized) f.meta["normalized"] = true;
                f.stride = stride;
                f.bytes.assign(stride * used.size(), '\0');
                for (size_t i = 0; i < used.size(); ++i)
                    std::memcpy(&f.bytes[stride * i], &packed[e * size_t(used[i])], e);
                if (is_position || old.contains("min") || old.contains("max")) {
                    int n = tinygltf::GetNumComponentsInType(uint32_t(a.type));
                    std::vector<double> lo(size_t(n), INFINITY), hi(size_t(n), -INFINITY);
                    for (uint32_t v : used)
                        for (int c = 0; c < n; ++c) {
                            double x = detail::AccessorReader::raw_value(packed, e, v, c, a.componentType);
                            lo[size_t(c)] = std::min(lo[size_t(c)], x);
                            hi[size_t(c)] = std::max(hi[size_t(c)], x);
                        }
                    f.meta["min"] = lo;
                    f.meta["max"] = hi;
                }
                return add_fresh(std::move(f));
            };
            // A moved level's normals, texture coordinates and colours are the attribute quadric's
            // (QEM; docs/attributes.md): written from the level's wedges as floats. Every other
            // attribute (tangents, skin weights) is the file vertex's own.
            auto fitted_accessor = [&](const std::string& name) -> long long {
                const std::vector<float>* values = name == "NORMAL"       ? &w.normal
                                                   : name == "TEXCOORD_0" ? &w.uv
                                                   : name == "COLOR_0"    ? &w.color
                                                                          : nullptr;
                if (!moved || !values || values->empty()) return -1;
                const size_t n = name == "NORMAL" ? 3 : name == "TEXCOORD_0" ? 2 : 4;
                FreshAccessor f;
                f.meta = {{"componentType", 5126},
                          {"type", n == 2   ? "VEC2"
                                   : n == 3 ? "VEC3"
                                            : "VEC4"},
                          {"count", used.size()}};
                f.bytes.resize(4 * n * used.size());
                for (size_t i = 0; i < used.size(); ++i)
                    std::memcpy(&f.bytes[4 * n * i], &(*values)[n * size_t(wedge_of[slot][used[i]])], 4 * n);
                return (long long)add_fresh(std::move(f));
            };
            json attributes = json::object();
            for (const auto& [name, accessor] : prim.attributes) {
                long long fitted = fitted_accessor(name);
                attributes[name] = fitted >= 0 ? json(fitted) : json(copy_accessor(accessor, name == "POSITION"));
            }
            jp["attributes"] = attributes;
            if (!prim.targets.empty()) {
                json targets = json::array();
                for (const auto& target : prim.targets) {
                    json t = json::object();
                    for (const auto& [name, accessor] : target)
                        t[name] = copy_accessor(accessor, false);
                    targets.push_back(t);
                }
                jp["targets"] = targets;
            }
            // indices: 16-bit where they fit (65535 is the restart value, left unused)
            FreshAccessor f;
            f.target = 34963;
            const bool small = used.size() < 65535;
            f.meta = {{"componentType", small ? 5123 : 5125}, {"type", "SCALAR"}, {"count", corners[slot].size()}};
            f.bytes.resize((small ? 2 : 4) * corners[slot].size());
            for (size_t i = 0; i < corners[slot].size(); ++i) {
                uint32_t x = renumber[corners[slot][i]];
                if (small) {
                    uint16_t y = uint16_t(x);
                    std::memcpy(&f.bytes[2 * i], &y, 2);
                } else {
                    std::memcpy(&f.bytes[4 * i], &x, 4);
                }
            }
            jp["indices"] = add_fresh(std::move(f));
            if (jp.contains("mode")) jp["mode"] = 4; // strips and fans are now triangle lists
        }
        if (empty.size() == primitives.size()) return json();
        for (auto it = empty.rbegin(); it != empty.rend(); ++it)
            primitives.erase(size_t(*it));
        return primitives;
    };
    for (const auto& [k, level] : s.levels) {
        json primitives = level_primitives(k, level);
        if (primitives.is_null())
            warnings.push_back(mesh_name(k) + ": no triangle is left; written as it was");
        else
            doc["meshes"][k]["primitives"] = primitives;
    }
    // LOD chains: a mesh per coarser level, and on every node that draws mesh k, MSFT_lod naming
    // a node per level (with the node's skin) and the screen-coverage hints in its extras
    const size_t node_count = doc.contains("nodes") ? doc["nodes"].size() : 0;
    for (const auto& [k, chain] : s.chains) {
        std::vector<size_t> meshes;
        std::vector<double> coverage = {chain.screen_coverage.empty() ? 0.0 : chain.screen_coverage[0]};
        for (size_t j = 0; j < chain.levels.size(); ++j) {
            json primitives = level_primitives(k, chain.levels[j]);
            if (primitives.is_null()) continue;
            json m = s.doc["meshes"][k];
            m["primitives"] = primitives;
            m["name"] = mesh_name(k) + " LOD" + std::to_string(meshes.size() + 1);
            doc["meshes"].push_back(m);
            meshes.push_back(doc["meshes"].size() - 1);
            if (j + 1 < chain.screen_coverage.size()) coverage.push_back(chain.screen_coverage[j + 1]);
        }
        if (meshes.empty()) continue;
        for (size_t n = 0; n < node_count; ++n) {
            const json node = doc["nodes"][n]; // a copy: the array grows below
            if (!node.contains("mesh") || !node["mesh"].is_number_integer() || node["mesh"].get<size_t>() != k)
                continue;
            json ids = json::array();
            for (size_t j = 0; j < meshes.size(); ++j) {
                json lod = {{"mesh", meshes[j]},
                            {"name", node.value("name", mesh_name(k)) + " LOD" + std::to_string(j + 1)}};
                if (node.contains("skin")) lod["skin"] = node["skin"];
                doc["nodes"].push_back(lod);
                ids.push_back(doc["nodes"].size() - 1);
            }
            json& again = doc["nodes"][n];
            again["extensions"]["MSFT_lod"] = {{"ids", ids}};
            if (!chain.screen_coverage.empty() && (!again.contains("extras") || again["extras"].is_object()))
                again["extras"]["MSFT_screencoverage"] = coverage;
        }
        if (!doc.contains("extensionsUsed")) doc["extensionsUsed"] = json::array();
        bool listed = false;
        for (const json& e : doc["extensionsUsed"])
            listed = listed || e == "MSFT_lod";
        if (!listed) doc["extensionsUsed"].push_back("MSFT_lod");
    }

    // which old accessors and views are still referred to (all of them where an extension lodlab
    // does not know is in use)
    bool renumber = true;
    if (doc.contains("extensionsUsed") && doc["extensionsUsed"].is_array())
        for (const json& e : doc["extensionsUsed"])
            if (e.is_string() && !renumbering_safe(e.get<std::string>())) renumber = false;
    std::vector<char> keep_accessor(old_accessors, renumber ? 0 : 1);
    for_each_accessor_ref(doc, [&](json& ref) {
        size_t i = ref.get<size_t>();
        if (i < old_accessors) keep_accessor[i] = 1;
    });
    std::vector<int64_t> accessor_id(old_accessors + fresh.size(), -1);
    json accessors = json::array();
    for (size_t i = 0; i < old_accessors; ++i)
        if (keep_accessor[i]) {
            accessor_id[i] = int64_t(accessors.size());
            accessors.push_back(doc["accessors"][i]);
        }
    for (size_t i = 0; i < fresh.size(); ++i)
        accessor_id[old_accessors + i] = int64_t(accessors.size() + i);
    for_each_accessor_ref(doc, [&](json& ref) {
        size_t i = ref.get<size_t>();
        if (i < accessor_id.size() && accessor_id[i] >= 0) ref = accessor_id[i];
    });
    doc["accessors"] = accessors;

    const size_t old_views = doc.contains("bufferViews") ? doc["bufferViews"].size() : 0;
    std::vector<char> keep_view(old_views, renumber ? 0 : 1);
    for_each_view_ref(doc, [&](json& ref) {
        size_t i = ref.get<size_t>();
        if (i < old_views) keep_view[i] = 1;
    });
    std::string blob;
    auto align = [&] {
        while (blob.size() % 4)
            blob.push_back('\0');
    };
    std::vector<int64_t> view_id(old_views, -1);
    json views = json::array();
    for (size_t i = 0; i < old_views; ++i) {
        if (!keep_view[i]) continue;
        const tinygltf::BufferView& bv = model.bufferViews[i];
        if (bv.buffer < 0 || size_t(bv.buffer) >= model.buffers.size() ||
            bv.byteOffset > model.buffers[size_t(bv.buffer)].data.size() ||
            bv.byteLength > model.buffers[size_t(bv.buffer)].data.size() - bv.byteOffset)
            throw InputError(s.path, "buffer view " + std::to_string(i) + " runs past its buffer");
        align();
        json v = doc["bufferViews"][i];
        v["buffer"] = 0;
        v["byteOffset"] = blob.size();
        const auto& data = model.buffers[size_t(bv.buffer)].data;
        blob.append(reinterpret_cast<const char*>(data.data()) + bv.byteOffset, bv.byteLength);
        view_id[i] = int64_t(views.size());
        views.push_back(v);
    }
    for_each_view_ref(doc, [&](json& ref) {
        size_t i = ref.get<size_t>();
        if (i < old_views && view_id[i] >= 0) ref = view_id[i];
    });

    std::vector<detail::OutputFile> files;
    const std::string dir = detail::directory_of(path), in_dir = detail::directory_of(s.path);
    // external images: embedded in a .glb, copied beside a .gltf
    if (doc.contains("images") && doc["images"].is_array()) {
        detail::TextureNames names;
        for (size_t i = 0; i < doc["images"].size(); ++i) {
            json& img = doc["images"][i];
            if (!img.contains("uri") || !img["uri"].is_string()) continue;
            std::string uri = img["uri"].get<std::string>();
            if (uri.compare(0, 5, "data:") == 0) {
                // a data URI stays in a .gltf; a .glb holds the image in its buffer instead
                size_t semi = uri.find(';');
                const std::vector<unsigned char>& bytes =
                    i < model.images.size() ? model.images[i].image : std::vector<unsigned char>();
                if (glb && semi != std::string::npos && semi > 5 && !bytes.empty()) {
                    align();
                    views.push_back({{"buffer", 0}, {"byteOffset", blob.size()}, {"byteLength", bytes.size()}});
                    blob.append(reinterpret_cast<const char*>(bytes.data()), bytes.size());
                    img.erase("uri");
                    img["bufferView"] = views.size() - 1;
                    img["mimeType"] = uri.substr(5, semi - 5);
                }
                continue;
            }
            std::string source = in_dir + uri;
            if (!detail::is_regular_file(source)) source = in_dir + percent_decoded(uri);
            if (!s.companions || !detail::is_regular_file(source)) {
                warnings.push_back("image " + in_dir + uri + " is missing: not copied");
                continue;
            }
            if (glb) {
                std::string bytes;
                std::string mime = image_mime(source);
                if (!mime.empty() && detail::read_regular_file(source, size_t(1) << 30, &bytes)) {
                    align();
                    views.push_back({{"buffer", 0}, {"byteOffset", blob.size()}, {"byteLength", bytes.size()}});
                    blob += bytes;
                    img.erase("uri");
                    img["bufferView"] = views.size() - 1;
                    img["mimeType"] = mime;
                    continue;
                }
            }
            bool first = false;
            std::string name = names.for_file(source, &first);
            if (first) files.push_back({dir + name, "", source});
            img["uri"] = name;
        }
    }
    for (const FreshAccessor& f : fresh) {
        align();
        json v = {{"buffer", 0}, {"byteOffset", blob.size()}, {"byteLength", f.bytes.size()}, {"target", f.target}};
        if (f.stride) v["byteStride"] = f.stride;
        blob += f.bytes;
        json a = f.meta;
        a["bufferView"] = views.size();
        views.push_back(v);
        doc["accessors"].push_back(a);
    }
    align();
    if (views.empty())
        doc.erase("bufferViews");
    else
        doc["bufferViews"] = views;
    if (blob.empty()) {
        doc.erase("buffers");
    } else {
        json buffer = {{"byteLength", blob.size()}};
        if (!glb) {
            std::string bin = detail::file_stem(path) + ".bin";
            buffer["uri"] = bin;
            files.push_back({dir + bin, blob, ""});
        }
        doc["buffers"] = json::array({buffer});
    }
    if (doc["accessors"].empty()) doc.erase("accessors");

    std::string text = doc.dump(glb ? -1 : 1);
    if (!glb) {
        files.push_back({path, text + "\n", ""});
    } else {
        files.push_back({path, detail::glb_container(std::move(text), blob, !blob.empty()), ""});
    }
    return files;
}

} // namespace lod
