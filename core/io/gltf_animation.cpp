// lodlab core: a glTF file's skins and node animations bound to its flattened mesh
// (lodlab/animation.h; docs/viewer.md, animation).
//
// Binding reads the file again and flattens it the way read_mesh does (flatten_gltf), keeping
// where each primitive's vertices went; each wedge of the mesh is then matched to the file
// vertex with its exact position and attributes (the flattened values are bit-for-bit those the
// reader gave the filter), or, failing that, at its position. Sampling follows glTF 2.0 §3.11
// (animations): STEP, LINEAR (spherical for rotations) and CUBICSPLINE (a cubic Hermite spline
// over in-tangent, value, out-tangent triples, tangents scaled by the key interval). Morph
// targets (glTF 2.0 §3.7.2.2) are bound per element as deltas moved into the flattened mesh's
// world space at rest, so that rest + sum_i w_i * delta_i is the morphed shape in that space,
// which the palette then poses.
#include "lodlab/animation.h"

#include "io/gltf_model.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

namespace lod {

using detail::GltfMatrix;

namespace {

enum class Path : uint8_t { Translation, Rotation, Scale, Weights };
enum class Interpolation : uint8_t { Step, Linear, Cubic };

struct Channel {
    size_t node;
    Path path;
    Interpolation interpolation;
    size_t components; // 3, 4 for a rotation, the node's morph target count for weights
    std::vector<double> times;
    std::vector<double> values; // components per element; CUBICSPLINE: 3 elements per key
};

struct Clip {
    std::string name;
    double duration = 0;
    std::vector<Channel> channels;
};

struct Trs {
    double t[3] = {0, 0, 0}, r[4] = {0, 0, 0, 1}, s[3] = {1, 1, 1};
    bool matrix = false; // the node gives a matrix: not animated (glTF forbids animating it)
    GltfMatrix m{};
};

// The inverse of an invertible 4x4 (cofactors); false for a singular one.
bool invert(const GltfMatrix& a, GltfMatrix* out) {
    const double* m = a.data();
    double inv[16];
    inv[0] = m[5] * m[10] * m[15] - m[5] * m[11] * m[14] - m[9] * m[6] * m[15] + m[9] * m[7] * m[14] +
             m[13] * m[6] * m[11] - m[13] * m[7] * m[10];
    inv[4] = -m[4] * m[10] * m[15] + m[4] * m[11] * m[14] + m[8] * m[6] * m[15] - m[8] * m[7] * m[14] -
             m[12] * m[6] * m[11] + m[12] * m[7] * m[10];
    inv[8] = m[4] * m[9] * m[15] - m[4] * m[11] * m[13] - m[8] * m[5] * m[15] + m[8] * m[7] * m[13] +
             m[12] * m[5] * m[11] - m[12] * m[7] * m[9];
    inv[12] = -m[4] * m[9] * m[14] + m[4] * m[10] * m[13] + m[8] * m[5] * m[14] - m[8] * m[6] * m[13] -
              m[12] * m[5] * m[10] + m[12] * m[6] * m[9];
    inv[1] = -m[1] * m[10] * m[15] + m[1] * m[11] * m[14] + m[9] * m[2] * m[15] - m[9] * m[3] * m[14] -
             m[13] * m[2] * m[11] + m[13] * m[3] * m[10];
    inv[5] = m[0] * m[10] * m[15] - m[0] * m[11] * m[14] - m[8] * m[2] * m[15] + m[8] * m[3] * m[14] +
             m[12] * m[2] * m[11] - m[12] * m[3] * m[10];
    inv[9] = -m[0] * m[9] * m[15] + m[0] * m[11] * m[13] + m[8] * m[1] * m[15] - m[8] * m[3] * m[13] -
             m[12] * m[1] * m[11] + m[12] * m[3] * m[9];
    inv[13] = m[0] * m[9] * m[14] - m[0] * m[10] * m[13] - m[8] * m[1] * m[14] + m[8] * m[2] * m[13] +
              m[12] * m[1] * m[10] - m[12] * m[2] * m[9];
    inv[2] = m[1] * m[6] * m[15] - m[1] * m[7] * m[14] - m[5] * m[2] * m[15] + m[5] * m[3] * m[14] +
             m[13] * m[2] * m[7] - m[13] * m[3] * m[6];
    inv[6] = -m[0] * m[6] * m[15] + m[0] * m[7] * m[14] + m[4] * m[2] * m[15] - m[4] * m[3] * m[14] -
             m[12] * m[2] * m[7] + m[12] * m[3] * m[6];
    inv[10] = m[0] * m[5] * m[15] - m[0] * m[7] * m[13] - m[4] * m[1] * m[15] + m[4] * m[3] * m[13] +
              m[12] * m[1] * m[7] - m[12] * m[3] * m[5];
    inv[14] = -m[0] * m[5] * m[14] + m[0] * m[6] * m[13] + m[4] * m[1] * m[14] - m[4] * m[2] * m[13] -
              m[12] * m[1] * m[6] + m[12] * m[2] * m[5];
    inv[3] = -m[1] * m[6] * m[11] + m[1] * m[7] * m[10] + m[5] * m[2] * m[11] - m[5] * m[3] * m[10] -
             m[9] * m[2] * m[7] + m[9] * m[3] * m[6];
    inv[7] = m[0] * m[6] * m[11] - m[0] * m[7] * m[10] - m[4] * m[2] * m[11] + m[4] * m[3] * m[10] +
             m[8] * m[2] * m[7] - m[8] * m[3] * m[6];
    inv[11] = -m[0] * m[5] * m[11] + m[0] * m[7] * m[9] + m[4] * m[1] * m[11] - m[4] * m[3] * m[9] -
              m[8] * m[1] * m[7] + m[8] * m[3] * m[5];
    inv[15] = m[0] * m[5] * m[10] - m[0] * m[6] * m[9] - m[4] * m[1] * m[10] + m[4] * m[2] * m[9] + m[8] * m[1] * m[6] -
              m[8] * m[2] * m[5];
    double det = m[0] * inv[0] + m[1] * inv[4] + m[2] * inv[8] + m[3] * inv[12];
    double scale = 0;
    for (int i = 0; i < 16; ++i)
        scale = std::max(scale, std::fabs(m[i]));
    if (!std::isfinite(det) || std::fabs(det) <= 1e-12 * scale * scale * scale * scale) return false;
    for (int i = 0; i < 16; ++i)
        (*out)[size_t(i)] = inv[i] / det;
    return true;
}

void normalise(double q[4]) {
    double l = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (l > 0 && std::isfinite(l)) {
        for (int k = 0; k < 4; ++k)
            q[k] /= l;
    } else {
        q[0] = q[1] = q[2] = 0;
        q[3] = 1;
    }
}

// Spherical linear interpolation of unit quaternions along the shorter arc.
void slerp(const double* a, const double* b_in, double s, double out[4]) {
    double b[4] = {b_in[0], b_in[1], b_in[2], b_in[3]};
    double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    if (d < 0) {
        d = -d;
        for (double& x : b)
            x = -x;
    }
    double wa = 1 - s, wb = s;
    if (d < 0.9995) {
        double angle = std::acos(std::min(1.0, d)), sin_angle = std::sin(angle);
        wa = std::sin((1 - s) * angle) / sin_angle;
        wb = std::sin(s * angle) / sin_angle;
    }
    for (int k = 0; k < 4; ++k)
        out[k] = wa * a[k] + wb * b[k];
    normalise(out);
}

// The channel's value at `time` (clamped to its keys), c.components values.
void sample(const Channel& c, double time, double* out) {
    const size_t n = c.components;
    const size_t keys = c.times.size();
    const bool cubic = c.interpolation == Interpolation::Cubic;
    auto value = [&](size_t k) { return &c.values[(cubic ? 3 * k + 1 : k) * n]; };
    size_t k = size_t(std::upper_bound(c.times.begin(), c.times.end(), time) - c.times.begin());
    if (k == 0 || keys == 1) {
        std::copy(value(0), value(0) + n, out);
    } else if (k >= keys) {
        std::copy(value(keys - 1), value(keys - 1) + n, out);
    } else {
        const size_t a = k - 1, b = k;
        const double dt = c.times[b] - c.times[a];
        const double s = dt > 0 ? (time - c.times[a]) / dt : 0;
        if (c.interpolation == Interpolation::Step) {
            std::copy(value(a), value(a) + n, out);
        } else if (!cubic) {
            if (c.path == Path::Rotation) {
                slerp(value(a), value(b), s, out);
            } else {
                for (size_t i = 0; i < n; ++i)
                    out[i] = (1 - s) * value(a)[i] + s * value(b)[i];
            }
        } else {
            // glTF 2.0 Appendix C: p(s) = (2s^3 - 3s^2 + 1) v_a + (s^3 - 2s^2 + s) dt b_a
            //                             + (-2s^3 + 3s^2) v_b + (s^3 - s^2) dt a_b
            const double s2 = s * s, s3 = s2 * s;
            const double* out_tangent = &c.values[(3 * a + 2) * n];
            const double* in_tangent = &c.values[(3 * b) * n];
            for (size_t i = 0; i < n; ++i)
                out[i] = (2 * s3 - 3 * s2 + 1) * value(a)[i] + (s3 - 2 * s2 + s) * dt * out_tangent[i] +
                         (-2 * s3 + 3 * s2) * value(b)[i] + (s3 - s2) * dt * in_tangent[i];
        }
    }
    if (c.path == Path::Rotation) normalise(out);
}

struct Binding {
    uint32_t joints[4] = {0, 0, 0, 0};
    float weights[4] = {1, 0, 0, 0};
};

// A clip's time: looped over its duration.
double clip_time(const Clip& c, double time) {
    double t = std::isfinite(time) ? time : 0.0;
    if (c.duration > 0) {
        t = std::fmod(t, c.duration);
        if (t < 0) t += c.duration;
    }
    return t;
}

// The morph targets a mesh's primitives have (glTF asks all of them for the same number; the
// most is taken); 0 for a mesh that does not exist.
size_t target_count(const tinygltf::Model& model, int mesh) {
    size_t count = 0;
    if (mesh >= 0 && size_t(mesh) < model.meshes.size())
        for (const tinygltf::Primitive& p : model.meshes[size_t(mesh)].primitives)
            count = std::max(count, p.targets.size());
    return count;
}

// The upper 3x3 of a column-major 4x4 applied to a direction.
void apply_linear(const GltfMatrix& m, const double d[3], double out[3]) {
    for (int r = 0; r < 3; ++r)
        out[r] = m[size_t(r)] * d[0] + m[size_t(4 + r)] * d[1] + m[size_t(8 + r)] * d[2];
}

} // namespace

struct SceneAnimation::Impl {
    std::vector<Trs> rest;   // per node
    std::vector<int> parent; // per node, -1 for a root
    std::vector<Clip> clips;
    // palette: entry 0 the identity, then per instance a rigid entry, and for a skinned
    // instance one entry per joint after it
    struct Instance {
        int node;
        uint32_t first;
        GltfMatrix rest_inverse;
        int skin = -1; // index into skins
        // morph targets: its weights' slots first_slot .. + rest_weights.size() (the node's
        // weights, else the mesh's, else 0, one per target)
        uint32_t first_slot = 0;
        std::vector<double> rest_weights;
    };
    struct Skin {
        std::vector<int> joints;
        std::vector<GltfMatrix> inverse_bind;
    };
    std::vector<Instance> instances;
    std::vector<Skin> skins;
    size_t palette = 0, skinned = 0, unmatched = 0, morph_slots = 0;
    std::vector<uint32_t> joints;
    std::vector<float> weights;
    std::vector<uint32_t> morph_offsets;
    std::vector<MorphDelta> morph_deltas;

    std::vector<GltfMatrix> worlds(const std::vector<Trs>& local) const {
        const size_t n = local.size();
        std::vector<GltfMatrix> world(n);
        std::vector<uint8_t> done(n, 0);
        std::vector<size_t> chain;
        for (size_t i = 0; i < n; ++i) {
            // the chain up to a node already done (or a root), then down again
            chain.clear();
            for (int at = int(i); at >= 0 && !done[size_t(at)]; at = parent[size_t(at)])
                chain.push_back(size_t(at));
            for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
                const Trs& l = local[*it];
                GltfMatrix m = l.matrix ? l.m : detail::trs_matrix(l.t, l.r, l.s);
                int p = parent[*it];
                world[*it] = p >= 0 ? detail::matrix_multiply(world[size_t(p)], m) : m;
                done[*it] = 1;
            }
        }
        return world;
    }
};

SceneAnimation::SceneAnimation() : impl_(std::make_unique<Impl>()) {}
SceneAnimation::SceneAnimation(SceneAnimation&&) noexcept = default;
SceneAnimation& SceneAnimation::operator=(SceneAnimation&&) noexcept = default;
SceneAnimation::~SceneAnimation() = default;

bool SceneAnimation::empty() const { return impl_->palette == 0; }
size_t SceneAnimation::clip_count() const { return impl_->clips.size(); }
const std::string& SceneAnimation::clip_name(size_t clip) const { return impl_->clips.at(clip).name; }
double SceneAnimation::clip_duration(size_t clip) const { return impl_->clips.at(clip).duration; }
size_t SceneAnimation::skinned_instances() const { return impl_->skinned; }
size_t SceneAnimation::palette_size() const { return impl_->palette; }
const std::vector<uint32_t>& SceneAnimation::joints() const { return impl_->joints; }
const std::vector<float>& SceneAnimation::weights() const { return impl_->weights; }
size_t SceneAnimation::unmatched() const { return impl_->unmatched; }
size_t SceneAnimation::morph_slots() const { return impl_->morph_slots; }
const std::vector<uint32_t>& SceneAnimation::morph_offsets() const { return impl_->morph_offsets; }
const std::vector<SceneAnimation::MorphDelta>& SceneAnimation::morph_deltas() const { return impl_->morph_deltas; }

size_t SceneAnimation::find_clip(const std::string& name) const {
    for (size_t c = 0; c < impl_->clips.size(); ++c)
        if (impl_->clips[c].name == name) return c;
    if (!name.empty() && name.find_first_not_of("0123456789") == std::string::npos && name.size() < 9) {
        size_t k = size_t(std::stoul(name));
        if (k < impl_->clips.size()) return k;
    }
    return impl_->clips.size();
}

SceneAnimation SceneAnimation::bind(const std::string& path, const Mesh& mesh, std::vector<std::string>* warnings) {
    SceneAnimation out;
    const std::string ext = file_extension(path);
    if (ext != "gltf" && ext != "glb") return out;
    std::vector<std::string> ignored;
    std::vector<std::string>& warn = warnings ? *warnings : ignored;
    const std::string bytes = read_file(path);
    tinygltf::Model model;
    std::vector<std::string> reader_warnings; // read_mesh gave these already
    detail::ReadContext context;
    context.read_companions = true;
    detail::load_gltf_model(bytes, path, context, &model, &reader_warnings);
    bool targets = false;
    for (size_t m = 0; m < model.meshes.size(); ++m)
        targets |= target_count(model, int(m)) > 0;
    if (model.skins.empty() && model.animations.empty() && !targets) return out;
    const size_t data_size = detail::gltf_data_size(model, bytes.size());
    detail::FlattenTrace trace;
    RawMesh raw = detail::flatten_gltf(model, path, data_size, context, {}, &trace);
    detail::AccessorReader reader(model, path, data_size);
    const std::vector<detail::GltfInstance>& instances = trace.instances;
    Impl& im = *out.impl_;

    // the node graph at rest
    const size_t nodes = model.nodes.size();
    im.rest.resize(nodes);
    im.parent.assign(nodes, -1);
    for (size_t i = 0; i < nodes; ++i) {
        const tinygltf::Node& n = model.nodes[i];
        Trs& r = im.rest[i];
        if (n.matrix.size() == 16) {
            r.matrix = true;
            r.m = detail::node_matrix(n);
        }
        detail::node_trs(n, r.t, r.r, r.s);
        for (int c : n.children)
            if (c >= 0 && size_t(c) < nodes && c != int(i) && im.parent[size_t(c)] < 0) im.parent[size_t(c)] = int(i);
    }
    // a cycle among nodes the scene does not reach (scene_instances refuses one it reaches):
    // its nodes become roots
    for (size_t i = 0; i < nodes; ++i) {
        size_t steps = 0;
        for (int at = im.parent[i]; at >= 0; at = im.parent[size_t(at)])
            if (++steps > nodes) {
                im.parent[i] = -1;
                warn.push_back("the node hierarchy has a cycle outside the scene: it is drawn unparented");
                break;
            }
    }

    // skins
    for (size_t s = 0; s < model.skins.size(); ++s) {
        const tinygltf::Skin& gs = model.skins[s];
        Impl::Skin skin;
        try {
            for (int j : gs.joints) {
                if (j < 0 || size_t(j) >= nodes) throw InputError(path, "names a joint node that does not exist");
                skin.joints.push_back(j);
            }
            skin.inverse_bind.assign(skin.joints.size(), detail::matrix_identity());
            if (gs.inverseBindMatrices >= 0) {
                if (reader.count(gs.inverseBindMatrices) < skin.joints.size())
                    throw InputError(path, "has fewer inverse bind matrices than joints");
                std::vector<double> m = reader.read(gs.inverseBindMatrices, 16, "inverseBindMatrices");
                for (size_t j = 0; j < skin.joints.size(); ++j)
                    std::copy(&m[16 * j], &m[16 * j + 16], skin.inverse_bind[j].begin());
            }
        } catch (const InputError& e) {
            warn.push_back(std::string("skin ") + std::to_string(s) + " is not drawn skinned: " + e.what());
            skin.joints.clear();
        }
        im.skins.push_back(std::move(skin));
    }

    // the palette's layout, instance by instance
    im.palette = 1;
    for (const detail::GltfInstance& gi : instances) {
        Impl::Instance in;
        in.node = gi.node;
        in.first = uint32_t(im.palette);
        if (!invert(gi.world, &in.rest_inverse)) in.rest_inverse = detail::matrix_identity();
        im.palette += 1;
        if (gi.node >= 0) {
            int skin = model.nodes[size_t(gi.node)].skin;
            if (skin >= 0 && size_t(skin) < im.skins.size() && !im.skins[size_t(skin)].joints.empty()) {
                in.skin = skin;
                im.palette += im.skins[size_t(skin)].joints.size();
                ++im.skinned;
            }
        }
        const size_t count = target_count(model, gi.mesh);
        if (count > 0) {
            const tinygltf::Mesh& gm = model.meshes[size_t(gi.mesh)];
            const std::vector<double>& given = gi.node >= 0 && !model.nodes[size_t(gi.node)].weights.empty()
                                                   ? model.nodes[size_t(gi.node)].weights
                                                   : gm.weights;
            in.rest_weights.assign(count, 0.0);
            for (size_t k = 0; k < count && k < given.size(); ++k)
                in.rest_weights[k] = std::isfinite(given[k]) ? given[k] : 0.0;
        }
        in.first_slot = uint32_t(im.morph_slots);
        im.morph_slots += count;
        im.instances.push_back(in);
    }

    // each file vertex's binding
    std::vector<Binding> binding(raw.vertex_count());
    bool second_set = false, bad_joint = false;
    for (const detail::GatheredPrimitive& gp : trace.primitives) {
        const Impl::Instance& in = im.instances[gp.instance];
        const size_t nv = reader.count(gp.primitive->attributes.at("POSITION"));
        for (size_t v = 0; v < nv; ++v)
            binding[gp.first_vertex + v].joints[0] = in.first;
        if (in.skin < 0) continue;
        auto attr = [&](const char* key) {
            auto it = gp.primitive->attributes.find(key);
            return it == gp.primitive->attributes.end() ? -1 : it->second;
        };
        int ja = attr("JOINTS_0"), wa = attr("WEIGHTS_0");
        second_set |= attr("JOINTS_1") >= 0;
        if (ja < 0 || wa < 0) continue; // drawn with the node, rigidly
        try {
            if (reader.count(ja) != nv || reader.count(wa) != nv)
                throw InputError(path, "JOINTS_0 or WEIGHTS_0 has another count than POSITION");
            std::vector<double> j = reader.read(ja, 4, "JOINTS_0"), w = reader.read(wa, 4, "WEIGHTS_0");
            const size_t count = im.skins[size_t(in.skin)].joints.size();
            for (size_t v = 0; v < nv; ++v) {
                Binding b;
                b.weights[0] = 0;
                double sum = 0;
                for (int k = 0; k < 4; ++k) {
                    double jk = j[4 * v + size_t(k)], wk = w[4 * v + size_t(k)];
                    if (!(wk > 0)) continue;
                    if (!(jk >= 0) || jk >= double(count)) {
                        bad_joint = true;
                        continue;
                    }
                    b.joints[k] = in.first + 1 + uint32_t(jk);
                    b.weights[k] = float(wk);
                    sum += wk;
                }
                if (sum > 0) {
                    for (float& x : b.weights)
                        x = float(double(x) / sum);
                    binding[gp.first_vertex + v] = b;
                }
            }
        } catch (const InputError& e) {
            warn.push_back(std::string("a skinned primitive is drawn rigidly: ") + e.what());
        }
    }
    if (second_set) warn.push_back("JOINTS_1/WEIGHTS_1 are not drawn: four joints per vertex are");
    if (bad_joint) warn.push_back("a vertex names a joint its skin does not have: that weight is left out");

    // each file vertex's morph deltas, in world space at rest: a position delta by the upper
    // 3x3 of its instance's transform; a normal delta by the normal matrix, scaled as the
    // reader scaled the normal to unit length, so that normal + sum w_i delta_i points where the
    // morphed normal does
    std::vector<uint32_t> file_offsets(raw.vertex_count() + 1, 0);
    std::vector<MorphDelta> file_deltas;
    {
        std::vector<std::vector<MorphDelta>> per_primitive(trace.primitives.size());
        for (size_t p = 0; p < trace.primitives.size(); ++p) {
            const detail::GatheredPrimitive& gp = trace.primitives[p];
            const Impl::Instance& in = im.instances[gp.instance];
            const auto& targets_of = gp.primitive->targets;
            if (targets_of.empty() || in.rest_weights.empty()) continue;
            const size_t nv = reader.count(gp.primitive->attributes.at("POSITION"));
            try {
                auto attribute = [&](const std::map<std::string, int>& m, const char* key) {
                    auto it = m.find(key);
                    if (it == m.end()) return std::vector<double>();
                    if (reader.count(it->second) != nv)
                        throw InputError(path, std::string("a morph target's ") + key + " has " +
                                                   std::to_string(reader.count(it->second)) + " elements, POSITION " +
                                                   std::to_string(nv));
                    return reader.read(it->second, 3, key);
                };
                const std::vector<double> normals = attribute(gp.primitive->attributes, "NORMAL");
                std::vector<std::vector<double>> dp, dn;
                for (const auto& t : targets_of) {
                    dp.push_back(attribute(t, "POSITION"));
                    dn.push_back(normals.empty() ? std::vector<double>() : attribute(t, "NORMAL"));
                }
                const GltfMatrix& world = trace.instances[gp.instance].world;
                const std::array<double, 9> normal_matrix = detail::normal_matrix(world);
                std::vector<MorphDelta>& out_deltas = per_primitive[p];
                for (size_t v = 0; v < nv; ++v) {
                    double scale = 0;
                    if (!normals.empty()) {
                        double n[3];
                        detail::apply_normal_matrix(normal_matrix, &normals[3 * v], n);
                        double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
                        scale = l > 0 && std::isfinite(l) ? 1.0 / l : 0.0;
                    }
                    for (size_t t = 0; t < targets_of.size() && t < in.rest_weights.size(); ++t) {
                        MorphDelta d{};
                        d.slot = in.first_slot + uint32_t(t);
                        double a[3];
                        bool any = false;
                        if (!dp[t].empty()) {
                            apply_linear(world, &dp[t][3 * v], a);
                            for (int c = 0; c < 3; ++c) {
                                d.position[c] = float(a[c]);
                                any |= d.position[c] != 0;
                            }
                        }
                        if (!dn[t].empty() && scale > 0) {
                            detail::apply_normal_matrix(normal_matrix, &dn[t][3 * v], a);
                            for (int c = 0; c < 3; ++c) {
                                d.normal[c] = float(a[c] * scale);
                                any |= d.normal[c] != 0;
                            }
                        }
                        if (!any) continue;
                        out_deltas.push_back(d);
                        ++file_offsets[gp.first_vertex + v + 1];
                    }
                }
            } catch (const InputError& e) {
                // once for a primitive drawn by several nodes
                std::string line = std::string("a primitive's morph targets are not drawn: ") + e.what();
                if (std::find(warn.begin(), warn.end(), line) == warn.end()) warn.push_back(line);
                for (size_t v = 0; v < nv; ++v)
                    file_offsets[gp.first_vertex + v + 1] = 0;
                per_primitive[p].clear();
            }
        }
        for (size_t g = 0; g < raw.vertex_count(); ++g)
            file_offsets[g + 1] += file_offsets[g];
        file_deltas.reserve(file_offsets.back());
        for (auto& d : per_primitive) // primitives are in vertex order
            file_deltas.insert(file_deltas.end(), d.begin(), d.end());
    }

    // the mesh's wedges (or vertices) matched to file vertices: exactly, then by position
    auto bits = [](float x) {
        uint32_t u;
        std::memcpy(&u, &x, 4);
        return u;
    };
    using Key = std::array<uint32_t, 8>;
    struct KeyHash {
        size_t operator()(const Key& k) const {
            uint64_t h = 1469598103934665603ull;
            for (uint32_t x : k)
                h = (h ^ x) * 1099511628211ull;
            return size_t(h);
        }
    };
    const bool with_normal = !mesh.wedges.normal.empty() && !raw.normals.empty();
    const bool with_uv = !mesh.wedges.uv.empty() && !raw.uvs.empty();
    auto raw_key = [&](size_t g, bool full) {
        Key k{};
        for (int c = 0; c < 3; ++c)
            k[size_t(c)] = bits(raw.positions[3 * g + size_t(c)]);
        if (full && with_normal)
            for (int c = 0; c < 3; ++c)
                k[size_t(3 + c)] = bits(raw.normals[3 * g + size_t(c)]);
        if (full && with_uv)
            for (int c = 0; c < 2; ++c)
                k[size_t(6 + c)] = bits(raw.uvs[2 * g + size_t(c)]);
        return k;
    };
    std::unordered_map<Key, uint32_t, KeyHash> exact, at_position;
    for (size_t g = 0; g < raw.vertex_count(); ++g) {
        exact.emplace(raw_key(g, true), uint32_t(g));
        at_position.emplace(raw_key(g, false), uint32_t(g));
    }
    const bool per_wedge = mesh.has_attributes();
    const size_t elements = per_wedge ? mesh.wedges.count() : mesh.vertex_count();
    im.joints.assign(4 * elements, 0);
    im.weights.assign(4 * elements, 0.0f);
    bool morphed = !file_deltas.empty();
    if (morphed) im.morph_offsets.assign(elements + 1, 0);
    for (size_t e = 0; e < elements; ++e) {
        const size_t v = per_wedge ? mesh.wedges.vertex[e] : e;
        Key k{};
        for (int c = 0; c < 3; ++c)
            k[size_t(c)] = bits(mesh.positions[3 * v + size_t(c)]);
        Key p = k;
        if (per_wedge && with_normal)
            for (int c = 0; c < 3; ++c)
                k[size_t(3 + c)] = bits(mesh.wedges.normal[3 * e + size_t(c)]);
        if (per_wedge && with_uv)
            for (int c = 0; c < 2; ++c)
                k[size_t(6 + c)] = bits(mesh.wedges.uv[2 * e + size_t(c)]);
        auto it = exact.find(k);
        if (it == exact.end()) {
            ++im.unmatched;
            it = at_position.find(p);
        }
        Binding b;
        if (it != at_position.end()) b = binding[it->second];
        for (int c = 0; c < 4; ++c) {
            im.joints[4 * e + size_t(c)] = b.joints[c];
            im.weights[4 * e + size_t(c)] = b.weights[c];
        }
        if (morphed && im.morph_deltas.size() > (size_t(1) << 31)) {
            warn.push_back("the morph targets are not drawn: they hold too many deltas");
            morphed = false;
            im.morph_offsets.clear();
            im.morph_deltas.clear();
        }
        if (morphed) {
            if (it != at_position.end())
                im.morph_deltas.insert(im.morph_deltas.end(), file_deltas.begin() + file_offsets[it->second],
                                       file_deltas.begin() + file_offsets[it->second + 1]);
            im.morph_offsets[e + 1] = uint32_t(im.morph_deltas.size());
        }
    }

    // the clips
    for (size_t a = 0; a < model.animations.size(); ++a) {
        const tinygltf::Animation& ga = model.animations[a];
        Clip clip;
        clip.name = ga.name.empty() ? "animation " + std::to_string(a) : ga.name;
        for (const tinygltf::AnimationChannel& gc : ga.channels) {
            try {
                Channel c;
                if (gc.target_node < 0 || size_t(gc.target_node) >= nodes)
                    throw InputError(path, "a channel targets a node that does not exist");
                c.node = size_t(gc.target_node);
                if (gc.target_path == "translation")
                    c.path = Path::Translation;
                else if (gc.target_path == "rotation")
                    c.path = Path::Rotation;
                else if (gc.target_path == "scale")
                    c.path = Path::Scale;
                else if (gc.target_path == "weights")
                    c.path = Path::Weights;
                else
                    throw InputError(path, "a channel has the unknown path '" + gc.target_path + "'");
                if (gc.sampler < 0 || size_t(gc.sampler) >= ga.samplers.size())
                    throw InputError(path, "a channel names a sampler that does not exist");
                const tinygltf::AnimationSampler& gsm = ga.samplers[size_t(gc.sampler)];
                c.interpolation = gsm.interpolation == "STEP"          ? Interpolation::Step
                                  : gsm.interpolation == "CUBICSPLINE" ? Interpolation::Cubic
                                                                       : Interpolation::Linear;
                c.times = reader.read(gsm.input, 1, "animation input");
                if (c.times.empty()) throw InputError(path, "a sampler has no key times");
                for (size_t k = 1; k < c.times.size(); ++k)
                    if (c.times[k] < c.times[k - 1]) throw InputError(path, "a sampler's key times decrease");
                size_t targets_of_node = 0;
                if (c.path == Path::Weights) {
                    targets_of_node = target_count(model, model.nodes[c.node].mesh);
                    if (targets_of_node == 0)
                        throw InputError(path,
                                         "it animates the morph weights of a node whose mesh has no morph targets");
                }
                const int n = c.path == Path::Weights ? 1 : c.path == Path::Rotation ? 4 : 3;
                c.components = c.path == Path::Weights ? targets_of_node : size_t(n);
                if (n == 4 &&
                    tinygltf::GetNumComponentsInType(uint32_t(model.accessors.at(size_t(gsm.output)).type)) != 4)
                    throw InputError(path, "a rotation sampler's output is not VEC4");
                c.values = reader.read(gsm.output, n, "animation output");
                const size_t want = c.times.size() * (c.interpolation == Interpolation::Cubic ? 3 : 1);
                if (c.values.size() != want * c.components)
                    throw InputError(path, "a sampler has " + std::to_string(c.values.size() / c.components) +
                                               " output values for " + std::to_string(c.times.size()) + " key times" +
                                               (c.path == Path::Weights
                                                    ? " of " + std::to_string(c.components) + " morph weights each"
                                                    : std::string()));
                // glTF forbids animating a matrix (its morph weights may be)
                if (c.path != Path::Weights && model.nodes[c.node].matrix.size() == 16) continue;
                clip.duration = std::max(clip.duration, c.times.back());
                clip.channels.push_back(std::move(c));
            } catch (const std::exception& e) {
                warn.push_back("a channel of animation '" + clip.name + "' is left out: " + e.what());
            }
        }
        im.clips.push_back(std::move(clip));
    }
    return out;
}

std::vector<float> SceneAnimation::pose(size_t clip, double time) const {
    const Impl& im = *impl_;
    std::vector<float> palette(16 * im.palette, 0.0f);
    if (im.palette == 0) return palette;
    std::vector<Trs> local = im.rest;
    if (clip < im.clips.size()) {
        const Clip& c = im.clips[clip];
        const double t = clip_time(c, time);
        for (const Channel& ch : c.channels) {
            if (ch.path == Path::Weights) continue;
            Trs& l = local[ch.node];
            sample(ch, t, ch.path == Path::Translation ? l.t : ch.path == Path::Rotation ? l.r : l.s);
        }
    }
    const std::vector<GltfMatrix> world = im.worlds(local);
    auto put = [&](size_t entry, const GltfMatrix& m) {
        for (int k = 0; k < 16; ++k)
            palette[16 * entry + size_t(k)] = float(m[size_t(k)]);
    };
    put(0, detail::matrix_identity());
    for (const Impl::Instance& in : im.instances) {
        GltfMatrix node_now = in.node >= 0 ? world[size_t(in.node)] : detail::matrix_identity();
        put(in.first, detail::matrix_multiply(node_now, in.rest_inverse));
        if (in.skin < 0) continue;
        const Impl::Skin& skin = im.skins[size_t(in.skin)];
        for (size_t j = 0; j < skin.joints.size(); ++j)
            put(in.first + 1 + j,
                detail::matrix_multiply(world[size_t(skin.joints[j])],
                                        detail::matrix_multiply(skin.inverse_bind[j], in.rest_inverse)));
    }
    return palette;
}

std::vector<float> SceneAnimation::morph_weights(size_t clip, double time) const {
    const Impl& im = *impl_;
    std::vector<float> out(im.morph_slots, 0.0f);
    std::vector<std::vector<double>> animated(im.rest.size());
    if (clip < im.clips.size()) {
        const Clip& c = im.clips[clip];
        const double t = clip_time(c, time);
        for (const Channel& ch : c.channels)
            if (ch.path == Path::Weights) {
                animated[ch.node].assign(ch.components, 0.0);
                sample(ch, t, animated[ch.node].data());
            }
    }
    for (const Impl::Instance& in : im.instances) {
        const std::vector<double>* w = &in.rest_weights;
        if (in.node >= 0 && !animated[size_t(in.node)].empty()) w = &animated[size_t(in.node)];
        for (size_t k = 0; k < in.rest_weights.size() && k < w->size(); ++k)
            out[in.first_slot + k] = float((*w)[k]);
    }
    return out;
}

std::array<float, 3> SceneAnimation::posed(const std::vector<float>& palette, size_t element, const float rest[3],
                                           const std::vector<float>* morph_weights) const {
    float point[3] = {rest[0], rest[1], rest[2]};
    if (morph_weights && !impl_->morph_offsets.empty())
        for (uint32_t k = impl_->morph_offsets[element]; k < impl_->morph_offsets[element + 1]; ++k) {
            const MorphDelta& d = impl_->morph_deltas[k];
            const float w = d.slot < morph_weights->size() ? (*morph_weights)[d.slot] : 0.0f;
            for (int c = 0; c < 3; ++c)
                point[c] += w * d.position[c];
        }
    double out[3] = {0, 0, 0};
    for (int k = 0; k < 4; ++k) {
        const float w = impl_->weights[4 * element + size_t(k)];
        if (w == 0) continue;
        const float* m = &palette[16 * size_t(impl_->joints[4 * element + size_t(k)])];
        for (int r = 0; r < 3; ++r)
            out[r] += double(w) * (double(m[r]) * point[0] + double(m[4 + r]) * point[1] + double(m[8 + r]) * point[2] +
                                   double(m[12 + r]));
    }
    return {float(out[0]), float(out[1]), float(out[2])};
}

} // namespace lod
