// A glTF's skins and animations bound to its flattened mesh (lodlab/animation.h; docs/viewer.md,
// animation): every pose of a scene whose poses are known in closed form (gltf_test_util.h)
// puts each vertex where the formulas do; a damaged animation is left out with a warning.
#include "gltf_test_util.h"
#include "lodlab/animation.h"
#include "lodlab/io.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <functional>

using namespace lod;
using namespace lodtest;

namespace {

// The largest distance from a posed vertex of `mesh` (read from the animated file) to the
// nearest vertex of `expected` (the same scene written posed), and the other way round.
double pose_error(const SceneAnimation& a, const Mesh& mesh, const std::vector<float>& palette, const Mesh& expected,
                  const std::vector<float>* morph_weights = nullptr) {
    const bool per_wedge = mesh.has_attributes();
    const size_t n = per_wedge ? mesh.wedges.count() : mesh.vertex_count();
    std::vector<std::array<float, 3>> posed(n);
    for (size_t e = 0; e < n; ++e)
        posed[e] = a.posed(palette, e, &mesh.positions[3 * (per_wedge ? mesh.wedges.vertex[e] : e)], morph_weights);
    auto nearest = [](const float* p, const std::vector<std::array<float, 3>>& set) {
        double best = INFINITY;
        for (const auto& q : set)
            best = std::min(best, std::hypot(double(p[0]) - q[0], double(p[1]) - q[1], double(p[2]) - q[2]));
        return best;
    };
    std::vector<std::array<float, 3>> want(expected.vertex_count());
    for (size_t v = 0; v < want.size(); ++v)
        want[v] = {expected.positions[3 * v], expected.positions[3 * v + 1], expected.positions[3 * v + 2]};
    double worst = 0;
    for (const auto& p : posed)
        worst = std::max(worst, nearest(p.data(), want));
    for (const auto& q : want)
        worst = std::max(worst, nearest(q.data(), posed));
    return worst;
}

} // namespace

TEST(Animation, EveryPoseIsWhereTheFormulasPutIt) {
    std::string dir = temp_dir();
    write_bending_scene(dir + "/bend.glb");
    for (bool attributes : {true, false}) {
        FilterOptions fo;
        fo.keep_attributes = attributes;
        Mesh mesh = read_mesh(dir + "/bend.glb", nullptr, fo);
        std::vector<std::string> warnings;
        SceneAnimation a = SceneAnimation::bind(dir + "/bend.glb", mesh, &warnings);
        EXPECT_TRUE(warnings.empty()) << warnings.front();
        ASSERT_FALSE(a.empty());
        ASSERT_EQ(a.clip_count(), 1u);
        EXPECT_EQ(a.clip_name(0), "bend");
        EXPECT_EQ(a.find_clip("bend"), 0u);
        EXPECT_EQ(a.find_clip("0"), 0u);
        EXPECT_EQ(a.find_clip("walk"), 1u);
        EXPECT_DOUBLE_EQ(a.clip_duration(0), 1.0);
        EXPECT_EQ(a.skinned_instances(), 1u);
        EXPECT_EQ(a.unmatched(), 0u) << "every wedge is one of the file's vertices";
        // the weights of each element sum to 1
        for (size_t e = 0; e < a.weights().size() / 4; ++e) {
            float s = 0;
            for (int k = 0; k < 4; ++k)
                s += a.weights()[4 * e + size_t(k)];
            ASSERT_NEAR(s, 1.0f, 1e-6f);
        }
        // at these times (the clip loops: 1.3 is 0.3; 0.5 is past the STEP key at 0.4)
        for (double t : {0.0, 0.25, 0.5, 0.9, 0.999, 1.3}) {
            std::string posed = dir + "/posed.glb";
            write_bending_scene(posed, std::fmod(t, 1.0));
            Mesh expected = read_mesh(posed);
            EXPECT_LT(pose_error(a, mesh, a.pose(0, t), expected), 1e-5)
                << "t = " << t << ", attributes " << attributes;
        }
        // the rest pose skins too: the sheet without its node's translation, which skinning ignores
        write_bending_scene(dir + "/rest.glb", 0);
        EXPECT_LT(pose_error(a, mesh, a.pose(a.clip_count(), 0), read_mesh(dir + "/rest.glb")), 1e-5);
        // and is not the flattened mesh
        EXPECT_GT(pose_error(a, mesh, a.pose(a.clip_count(), 0), mesh), 0.2);
    }
}

// Morph targets: every pose of a scene whose poses are known in closed form
// (write_morphing_scene: a dense target with normals and a sparse one, one mesh drawn by two
// nodes, one of them turned and scaled, with its own weights animated and the other keeping the
// mesh's) puts each vertex, and each normal, where the formulas do.
TEST(Animation, MorphTargetsPoseWhereTheirWeightsPutThem) {
    std::string dir = temp_dir();
    write_morphing_scene(dir + "/wave.glb");
    for (bool attributes : {true, false}) {
        FilterOptions fo;
        fo.keep_attributes = attributes;
        Mesh mesh = read_mesh(dir + "/wave.glb", nullptr, fo);
        std::vector<std::string> warnings;
        SceneAnimation a = SceneAnimation::bind(dir + "/wave.glb", mesh, &warnings);
        EXPECT_TRUE(warnings.empty()) << warnings.front();
        ASSERT_FALSE(a.empty());
        ASSERT_EQ(a.clip_count(), 1u);
        EXPECT_EQ(a.skinned_instances(), 0u);
        ASSERT_EQ(a.morph_slots(), 4u) << "two targets on each of two instances";
        const size_t elements = attributes ? mesh.wedges.count() : mesh.vertex_count();
        ASSERT_EQ(a.morph_offsets().size(), elements + 1);
        // the file's own weights: the node's, else the mesh's; the clip's over them
        EXPECT_EQ(a.morph_weights(a.clip_count(), 0), (std::vector<float>{0.25f, 0, 1, 1}));
        EXPECT_EQ(a.morph_weights(0, 0.5), (std::vector<float>{0.5f, 0.25f, 1, 1}));
        EXPECT_EQ(a.morph_weights(0, 1.5), a.morph_weights(0, 0.5)) << "the clip loops";
        for (double t : {0.0, 0.3, 0.75, 0.999, 1.6}) {
            write_morphing_scene(dir + "/posed.glb", std::fmod(t, 1.0));
            const Mesh expected = read_mesh(dir + "/posed.glb");
            const std::vector<float> weights = a.morph_weights(0, t);
            EXPECT_LT(pose_error(a, mesh, a.pose(0, t), expected, &weights), 1e-5)
                << "t = " << t << ", attributes " << attributes;
            if (t == 0.75) {
                EXPECT_GT(pose_error(a, mesh, a.pose(0, t), expected), 0.05) << "unmorphed";
            }
            if (!attributes) continue;
            // each wedge's normal, morphed, along the posed file's normal at that point
            double worst = 0;
            size_t compared = 0;
            for (size_t e = 0; e < mesh.wedges.count(); ++e) {
                const float* n = &mesh.wedges.normal[3 * e];
                if (n[0] == 0 && n[1] == 0 && n[2] == 0) continue; // the markers have none
                double m[3] = {n[0], n[1], n[2]};
                for (uint32_t k = a.morph_offsets()[e]; k < a.morph_offsets()[e + 1]; ++k) {
                    const auto& d = a.morph_deltas()[k];
                    for (int c = 0; c < 3; ++c)
                        m[c] += double(weights[d.slot]) * d.normal[c];
                }
                double l = std::hypot(m[0], m[1], m[2]);
                auto p = a.posed(a.pose(0, t), e, &mesh.positions[3 * mesh.wedges.vertex[e]], &weights);
                for (size_t f = 0; f < expected.wedges.count(); ++f) {
                    const float* q = &expected.positions[3 * expected.wedges.vertex[f]];
                    if (std::hypot(double(p[0]) - q[0], double(p[1]) - q[1], double(p[2]) - q[2]) > 1e-5) continue;
                    const float* want = &expected.wedges.normal[3 * f];
                    double dot = (m[0] * want[0] + m[1] * want[1] + m[2] * want[2]) / l;
                    worst = std::max(worst, std::acos(std::min(1.0, dot)));
                    ++compared;
                    break;
                }
            }
            EXPECT_GT(compared, 150u);
            EXPECT_LT(worst, 1e-3) << "t = " << t << ": the largest angle, radians";
        }
        write_morphing_scene(dir + "/rest.glb", 2);
        const std::vector<float> rest = a.morph_weights(a.clip_count(), 0);
        EXPECT_LT(pose_error(a, mesh, a.pose(a.clip_count(), 0), read_mesh(dir + "/rest.glb"), &rest), 1e-5);
    }
    // a target whose count differs from its primitive's is left out with a warning
    const Glb wave = read_glb(dir + "/wave.glb");
    nlohmann::json doc = wave.doc;
    const int bulge = doc["meshes"][0]["primitives"][0]["targets"][0]["POSITION"];
    doc["accessors"][size_t(bulge)]["count"] = 10;
    write_glb(dir + "/short.glb", doc, wave.bin);
    Mesh mesh = read_mesh(dir + "/short.glb");
    std::vector<std::string> warnings;
    SceneAnimation a = SceneAnimation::bind(dir + "/short.glb", mesh, &warnings);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("morph targets are not drawn"), std::string::npos) << warnings[0];
    EXPECT_NE(warnings[0].find("has 10 elements, POSITION 81"), std::string::npos) << warnings[0];
    EXPECT_TRUE(a.morph_deltas().empty());
    EXPECT_EQ(a.clip_count(), 1u) << "the clip still plays";
}

// Files without skins or animations, and files that are not glTF, bind to nothing.
TEST(Animation, AStaticFileBindsToNothing) {
    std::string dir = temp_dir();
    write_bending_scene(dir + "/still.glb", 0.5);
    Mesh mesh = read_mesh(dir + "/still.glb");
    EXPECT_TRUE(SceneAnimation::bind(dir + "/still.glb", mesh).empty());
    Mesh cow = read_mesh(asset("cow.off"));
    SceneAnimation none = SceneAnimation::bind(asset("cow.off"), cow);
    EXPECT_TRUE(none.empty());
    EXPECT_EQ(none.clip_count(), 0u);
    EXPECT_TRUE(none.pose(0, 0).empty());
}

// What cannot be posed is left out with a warning, never thrown: a channel whose output count
// does not match its keys, one naming a sampler that is not there, morph weights, a joint the
// skin does not have. The rest still poses.
TEST(Animation, ADamagedChannelIsLeftOutWithAWarning) {
    std::string dir = temp_dir();
    write_bending_scene(dir + "/bend.glb");
    const Glb bend = read_glb(dir + "/bend.glb");
    nlohmann::json doc = bend.doc;
    const std::string& bin = bend.bin;
    nlohmann::json& channels = doc["animations"][0]["channels"];
    channels.push_back({{"sampler", 7}, {"target", {{"node", 2}, {"path", "rotation"}}}});
    channels.push_back({{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}});
    // the CUBICSPLINE sampler read as LINEAR: 6 values for 2 keys
    doc["animations"][0]["samplers"][1]["interpolation"] = "LINEAR";
    write_glb(dir + "/damaged.glb", doc, bin);
    Mesh mesh = read_mesh(dir + "/damaged.glb");
    std::vector<std::string> warnings;
    SceneAnimation a = SceneAnimation::bind(dir + "/damaged.glb", mesh, &warnings);
    std::string all;
    for (const std::string& w : warnings)
        all += w + "\n";
    EXPECT_NE(all.find("names a sampler that does not exist"), std::string::npos) << all;
    EXPECT_NE(all.find("6 output values for 2 key times"), std::string::npos) << all;
    EXPECT_NE(all.find("morph weight"), std::string::npos) << all;
    ASSERT_EQ(a.clip_count(), 1u);
    // the bend and the step still pose; the slider stays at rest
    write_bending_scene(dir + "/posed.glb", 0.5);
    Mesh expected = read_mesh(dir + "/posed.glb");
    EXPECT_GT(pose_error(a, mesh, a.pose(0, 0.5), expected), 0.1);
    std::vector<float> palette = a.pose(0, 0.5);
    size_t on_sheet = 0;
    for (size_t e = 0; e < mesh.wedges.count(); ++e) {
        const float* p = &mesh.positions[3 * mesh.wedges.vertex[e]];
        if (p[0] > 1.26f || p[2] != 0) continue; // the sheet only (at rest: x in [0.25, 1.25])
        ++on_sheet;
        auto q = a.posed(palette, e, p);
        double x = p[0] - 0.25, y = p[1], w1 = std::min(1.0, std::max(0.0, y - 0.5)), c = std::sqrt(0.5);
        double tx = c * x - c * (y - 1), ty = c * x + c * (y - 1) + 1;
        EXPECT_NEAR(q[0], (1 - w1) * x + w1 * tx, 1e-5);
        EXPECT_NEAR(q[1], (1 - w1) * y + w1 * ty, 1e-5);
    }
    EXPECT_EQ(on_sheet, 7u * 17u);

    // a vertex naming joint 5 of a 2-joint skin: that weight is left out, with a warning
    doc = bend.doc;
    size_t joints = doc["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"].get<size_t>();
    size_t view = doc["accessors"][joints]["bufferView"].get<size_t>();
    size_t at = doc["bufferViews"][view]["byteOffset"].get<size_t>();
    std::string edited = bin;
    edited[at + 4 * 100 + 1] = 5; // vertex 100's second joint
    write_glb(dir + "/joint.glb", doc, edited);
    warnings.clear();
    Mesh joint_mesh = read_mesh(dir + "/joint.glb");
    SceneAnimation b = SceneAnimation::bind(dir + "/joint.glb", joint_mesh, &warnings);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("names a joint its skin does not have"), std::string::npos) << warnings[0];
    EXPECT_EQ(b.clip_count(), 1u);
}

// Hostile edits of the skin, the node graph and the animation: binding never throws for a file
// read_mesh reads, and every pose it gives is finite.
TEST(Animation, HostileEditsNeverThrowAndPoseFinitely) {
    std::string dir = temp_dir();
    write_bending_scene(dir + "/bend.glb");
    const Glb bend = read_glb(dir + "/bend.glb");
    const nlohmann::json& doc = bend.doc;
    const std::string& bin = bend.bin;
    using Edit = std::function<void(nlohmann::json&)>;
    const std::vector<std::pair<const char*, Edit>> edits = {
        {"input out of range", [](nlohmann::json& d) { d["animations"][0]["samplers"][0]["input"] = 999; }},
        {"output negative", [](nlohmann::json& d) { d["animations"][0]["samplers"][0]["output"] = -1; }},
        {"output of indices", [](nlohmann::json& d) { d["animations"][0]["samplers"][0]["output"] = 3; }},
        {"target node missing", [](nlohmann::json& d) { d["animations"][0]["channels"][0]["target"]["node"] = 999; }},
        {"unknown path", [](nlohmann::json& d) { d["animations"][0]["channels"][1]["target"]["path"] = "colour"; }},
        {"joint missing",
         [](nlohmann::json& d) {
             d["skins"][0]["joints"] = {1, 99};
         }},
        {"no joints", [](nlohmann::json& d) { d["skins"][0]["joints"] = nlohmann::json::array(); }},
        {"bind matrices of VEC2", [](nlohmann::json& d) { d["skins"][0]["inverseBindMatrices"] = 1; }},
        {"bind matrices missing", [](nlohmann::json& d) { d["skins"][0]["inverseBindMatrices"] = 4000; }},
        {"skin missing", [](nlohmann::json& d) { d["nodes"][0]["skin"] = 7; }},
        {"joint cycle", [](nlohmann::json& d) { d["nodes"][2]["children"] = {1}; }},
        {"zero scale",
         [](nlohmann::json& d) {
             d["nodes"][0]["scale"] = {0, 0, 0};
         }},
        {"joints of floats",
         [](nlohmann::json& d) {
             auto& a = d["meshes"][0]["primitives"][0]["attributes"];
             a["JOINTS_0"] = a["WEIGHTS_0"];
         }},
        {"weights of VEC2",
         [](nlohmann::json& d) {
             auto& a = d["meshes"][0]["primitives"][0]["attributes"];
             a["WEIGHTS_0"] = a["TEXCOORD_0"];
         }},
        {"huge times", [](nlohmann::json& d) { d["animations"][0]["samplers"][0]["input"] = 0; }},
    };
    for (const auto& [what, edit] : edits) {
        nlohmann::json d = doc;
        edit(d);
        const std::string path = dir + "/edited.glb";
        write_glb(path, d, bin);
        Mesh mesh;
        try {
            mesh = read_mesh(path);
        } catch (const InputError&) {
            continue; // refused before any animation is read
        }
        std::vector<std::string> warnings;
        SceneAnimation a;
        EXPECT_NO_THROW(a = SceneAnimation::bind(path, mesh, &warnings)) << what;
        for (size_t c = 0; c <= a.clip_count(); ++c)
            for (double t : {0.0, 0.5, 1e9})
                for (float x : a.pose(c, t))
                    ASSERT_TRUE(std::isfinite(x)) << what;
    }
}

// The same for morph targets: edits of write_morphing_scene never throw from bind, every slot's
// weight is finite, and every delta names a slot that exists.
TEST(Animation, HostileMorphEditsNeverThrowAndMorphFinitely) {
    std::string dir = temp_dir();
    write_morphing_scene(dir + "/wave.glb");
    const Glb wave = read_glb(dir + "/wave.glb");
    using Edit = std::function<void(nlohmann::json&)>;
    auto target = [](nlohmann::json& d, int t) -> nlohmann::json& {
        return d["meshes"][0]["primitives"][0]["targets"][size_t(t)];
    };
    const std::vector<std::pair<const char*, Edit>> edits = {
        {"weights of another count", [](nlohmann::json& d) { d["animations"][0]["samplers"][0]["output"] = 1; }},
        {"weights on a marker", [](nlohmann::json& d) { d["animations"][0]["channels"][0]["target"]["node"] = 2; }},
        {"more node weights than targets",
         [](nlohmann::json& d) {
             d["nodes"][0]["weights"] = {1, 2, 3, 4, 5};
         }},
        {"fewer mesh weights", [](nlohmann::json& d) { d["meshes"][0]["weights"] = {1}; }},
        {"target accessor missing", [&](nlohmann::json& d) { target(d, 0)["POSITION"] = 999; }},
        {"target of VEC2", [&](nlohmann::json& d) { target(d, 1)["POSITION"] = 2; }},
        {"target of indices", [&](nlohmann::json& d) { target(d, 0)["NORMAL"] = 3; }},
        {"sparse index out of range", [](nlohmann::json& d) { d["accessors"][8]["sparse"]["count"] = 900; }},
        {"no targets left", [](nlohmann::json& d) { d["meshes"][0]["primitives"][0].erase("targets"); }},
        {"a third target on the mesh",
         [&](nlohmann::json& d) { d["meshes"][0]["primitives"][0]["targets"].push_back({}); }},
        {"zero scale",
         [](nlohmann::json& d) {
             d["nodes"][0]["scale"] = {0, 0, 0};
         }},
    };
    for (const auto& [what, edit] : edits) {
        nlohmann::json d = wave.doc;
        edit(d);
        const std::string path = dir + "/edited.glb";
        write_glb(path, d, wave.bin);
        Mesh mesh;
        try {
            mesh = read_mesh(path);
        } catch (const InputError&) {
            continue;
        }
        std::vector<std::string> warnings;
        SceneAnimation a;
        EXPECT_NO_THROW(a = SceneAnimation::bind(path, mesh, &warnings)) << what;
        for (const auto& delta : a.morph_deltas())
            ASSERT_LT(delta.slot, a.morph_slots()) << what;
        for (size_t c = 0; c <= a.clip_count(); ++c)
            for (double t : {0.0, 0.5, 1e9}) {
                for (float x : a.morph_weights(c, t))
                    ASSERT_TRUE(std::isfinite(x)) << what;
                const std::vector<float> palette = a.pose(c, t), weights = a.morph_weights(c, t);
                for (size_t e = 0; e + 1 < a.morph_offsets().size(); ++e)
                    for (float x : a.posed(palette, e, &mesh.positions[3 * mesh.wedges.vertex[e]], &weights))
                        ASSERT_TRUE(std::isfinite(x)) << what;
            }
    }
}
