// glTF scenes kept whole (lodlab/scene.h; docs/formats.md, "Scenes kept whole"): lodlab
// simplify from glTF to glTF keeps the nodes, instancing, skins, animations, morph targets,
// cameras, lights, points and every vertex attribute, byte for byte, and only the triangle
// primitives' indices and vertex sets change. The scene is built here, so that it holds every
// kind of object the writer has to carry through.
#include "gltf_test_util.h"
#include "lodlab/io.h"
#include "lodlab/scene.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

using namespace lod;
using namespace lodtest;
using nlohmann::json;

namespace {

size_t element_size(const json& a) {
    static const std::map<std::string, size_t> n = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT4", 16}};
    int ct = a["componentType"].get<int>();
    size_t c = ct == 5126 || ct == 5125 ? 4 : ct == 5123 || ct == 5122 ? 2 : 1;
    return c * n.at(a["type"].get<std::string>());
}

// Element i of accessor `index` as its bytes (a plain accessor on a view of the binary chunk).
std::string element(const Glb& g, size_t index, size_t i) {
    const json& a = g.doc["accessors"][index];
    const json& v = g.doc["bufferViews"][a["bufferView"].get<size_t>()];
    size_t e = element_size(a);
    size_t stride = v.value("byteStride", e);
    size_t at = v.value("byteOffset", size_t(0)) + a.value("byteOffset", size_t(0)) + i * stride;
    return g.bin.substr(at, e);
}

uint32_t index_at(const Glb& g, size_t accessor, size_t i) {
    std::string b = element(g, accessor, i);
    if (b.size() == 2) {
        uint16_t x;
        std::memcpy(&x, b.data(), 2);
        return x;
    }
    if (b.size() == 1) return uint8_t(b[0]);
    uint32_t x;
    std::memcpy(&x, b.data(), 4);
    return x;
}

// Every vertex of a primitive as the bytes of all its attributes and morph targets, in name order.
std::vector<std::string> vertex_records(const Glb& g, const json& prim) {
    std::vector<size_t> accessors;
    for (auto& item : prim["attributes"].items())
        accessors.push_back(item.value().get<size_t>());
    if (prim.contains("targets"))
        for (const json& t : prim["targets"])
            for (auto& item : t.items())
                accessors.push_back(item.value().get<size_t>());
    size_t n = g.doc["accessors"][prim["attributes"]["POSITION"].get<size_t>()]["count"].get<size_t>();
    std::vector<std::string> out(n);
    for (size_t i = 0; i < n; ++i)
        for (size_t a : accessors)
            out[i] += element(g, a, i);
    return out;
}

// A skinned, animated, morphing sheet drawn twice (two nodes, one mesh), its two halves two
// primitives with materials of their own on vertex arrays of their own (the middle column in
// both), every attribute glTF has plus a custom one; beside it a camera with a light, and a
// point cloud that is no triangle primitive.
void write_scene(const std::string& path) {
    const int n = 16; // quads per side
    BinWriter w;
    json prims = json::array();
    for (int half = 0; half < 2; ++half) {
        const int c0 = half * n / 2, c1 = c0 + n / 2; // columns of this half
        const int cols = c1 - c0 + 1, rows = n + 1;
        std::vector<float> pos, nrm, uv0, uv1, tan, wgt, temp, delta;
        std::vector<uint8_t> joints;
        for (int r = 0; r < rows; ++r)
            for (int c = c0; c <= c1; ++c) {
                float x = float(c) / n, y = float(r) / n;
                float z = 0.05f * std::sin(6.0f * x) * std::cos(5.0f * y);
                pos.insert(pos.end(), {x, y, z});
                nrm.insert(nrm.end(), {0.0f, 0.0f, 1.0f});
                uv0.insert(uv0.end(), {x, 1.0f - y});
                uv1.insert(uv1.end(), {0.5f * x + 0.25f * float(half), y});
                tan.insert(tan.end(), {1.0f, 0.0f, 0.0f, half ? -1.0f : 1.0f});
                joints.insert(joints.end(), {0, 1, 0, 0});
                wgt.insert(wgt.end(), {0.9f - 0.8f * y, 0.1f + 0.8f * y, 0.0f, 0.0f});
                temp.push_back(20.0f + float(r * 3 + c));
                delta.insert(delta.end(), {0.0f, 0.0f, 0.1f * x * y});
            }
        std::vector<uint16_t> idx;
        for (int r = 0; r < n; ++r)
            for (int c = 0; c + 1 < cols; ++c) {
                uint16_t a = uint16_t(r * cols + c), b = uint16_t(a + 1), d = uint16_t(a + cols), e = uint16_t(d + 1);
                idx.insert(idx.end(), {a, b, e, a, e, d});
            }
        size_t count = pos.size() / 3;
        json attributes = {
            {"POSITION", w.add(pos, 5126, "VEC3", count, 34962, true)},
            {"NORMAL", w.add(nrm, 5126, "VEC3", count, 34962)},
            {"TEXCOORD_0", w.add(uv0, 5126, "VEC2", count, 34962)},
            {"TEXCOORD_1", w.add(uv1, 5126, "VEC2", count, 34962)},
            {"TANGENT", w.add(tan, 5126, "VEC4", count, 34962)},
            {"JOINTS_0", w.add(joints, 5121, "VEC4", count, 34962)},
            {"WEIGHTS_0", w.add(wgt, 5126, "VEC4", count, 34962)},
            {"_TEMPERATURE", w.add(temp, 5126, "SCALAR", count, 34962)},
        };
        json targets = json::array({{{"POSITION", w.add(delta, 5126, "VEC3", count, 34962, true)}}});
        prims.push_back({{"attributes", attributes},
                         {"indices", w.add(idx, 5123, "SCALAR", idx.size(), 34963)},
                         {"material", half},
                         {"targets", targets}});
    }
    std::vector<float> cloud = {0, 0, 1, 1, 0, 1, 0, 1, 1};
    json points = {{"attributes", {{"POSITION", w.add(cloud, 5126, "VEC3", 3, 34962, true)}}}, {"mode", 0}};
    std::vector<float> ibm = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0,  0, 1,
                              1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1};
    size_t ibm_acc = w.add(ibm, 5126, "MAT4", 2);
    std::vector<float> times = {0, 1}, turns = {0, 0, 0, 1, 0, 0, 0.3826834f, 0.9238795f};
    size_t t_acc = w.add(times, 5126, "SCALAR", 2, 0, true);
    size_t q_acc = w.add(turns, 5126, "VEC4", 2);
    std::vector<float> morph_w = {0, 1};
    size_t w_acc = w.add(morph_w, 5126, "SCALAR", 2);
    json doc = {
        {"asset", {{"version", "2.0"}, {"generator", "lodlab tests"}, {"extras", {{"kept", true}}}}},
        {"extensionsUsed", {"KHR_lights_punctual"}},
        {"extensions",
         {{"KHR_lights_punctual", {{"lights", {{{"type", "directional"}, {"color", {1.0, 0.9, 0.8}}}}}}}}},
        {"scene", 0},
        {"scenes", {{{"nodes", {0, 5, 6}}}}},
        {"nodes",
         {{{"name", "armature"}, {"children", {1, 2, 3, 4}}},
          {{"name", "sheet"}, {"mesh", 0}, {"skin", 0}},
          {{"name", "sheet again"}, {"mesh", 0}, {"skin", 0}},
          {{"name", "root bone"}, {"children", {7}}},
          {{"name", "camera"},
           {"camera", 0},
           {"translation", {0.5, 0.5, 3}},
           {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},
          {{"name", "cloud"}, {"mesh", 1}},
          {{"name", "empty"}, {"extras", {{"note", "a node with nothing"}}}},
          {{"name", "tip bone"}, {"translation", {0, 1, 0}}}}},
        {"skins", {{{"joints", {3, 7}}, {"inverseBindMatrices", ibm_acc}, {"skeleton", 3}}}},
        {"animations",
         {{{"name", "bend"},
           {"samplers", {{{"input", t_acc}, {"output", q_acc}}, {{"input", t_acc}, {"output", w_acc}}}},
           {"channels",
            {{{"sampler", 0}, {"target", {{"node", 7}, {"path", "rotation"}}}},
             {{"sampler", 1}, {"target", {{"node", 1}, {"path", "weights"}}}}}}}}},
        {"cameras", {{{"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.01}}}}}},
        {"materials",
         {{{"name", "left"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.2, 0.2, 1.0}}}}},
          {{"name", "right"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.2, 0.2, 0.8, 1.0}}}}}}},
        {"meshes",
         {{{"name", "sheet"}, {"primitives", prims}, {"weights", {0.0}}},
          {{"name", "cloud"}, {"primitives", {points}}}}},
        {"accessors", w.accessors},
        {"bufferViews", w.views},
        {"buffers", {{{"byteLength", w.bin.size()}}}},
    };
    write_glb(path, doc, w.bin);
}

json run_json(const std::string& command) {
    auto r = run(command);
    EXPECT_EQ(r.exit_code, 0) << command << ": " << r.err;
    return r.exit_code == 0 ? json::parse(r.out) : json();
}

} // namespace

// Simplified from glTF to glTF, the scene is the same scene: every object but the sheet's
// primitives comes out as it went in, the points untouched; each primitive keeps every
// attribute and its morph target, and each of its vertices is one of the file's own, byte for
// byte (skin weights, tangents, the custom attribute), on fewer triangles.
TEST(Scene, SimplifyKeepsNodesSkinsAnimationsAndEveryAttribute) {
    std::string dir = temp_dir();
    write_scene(dir + "/scene.glb");
    json j = run_json(lodlab() + " simplify " + dir + "/scene.glb -o " + dir + "/out.glb --percent 75 --json");
    ASSERT_FALSE(j.is_null());
    EXPECT_EQ(j["scene"], "kept");
    EXPECT_EQ(j["method"], "vollod") << "a skinned, morphed mesh keeps the file's vertices by default";
    EXPECT_EQ(j["meshes"], 1);
    EXPECT_EQ(j["input_faces"], 2 * 16 * 16);
    EXPECT_LT(j["output_faces"].get<int>(), 2 * 16 * 16 / 2);
    Glb in = read_glb(dir + "/scene.glb"), out = read_glb(dir + "/out.glb");
    ASSERT_FALSE(out.doc.is_null());
    for (const char* key :
         {"asset", "extensionsUsed", "extensions", "scene", "scenes", "nodes", "cameras", "materials"})
        EXPECT_EQ(out.doc[key], in.doc[key]) << key;
    EXPECT_EQ(out.doc["skins"][0]["joints"], in.doc["skins"][0]["joints"]);
    EXPECT_EQ(out.doc["animations"][0]["channels"], in.doc["animations"][0]["channels"]);
    EXPECT_EQ(out.doc["meshes"][0]["weights"], in.doc["meshes"][0]["weights"]);
    // the accessors of the skin and the animation carry the same data
    auto same_data = [&](size_t a, size_t b) {
        const json& x = in.doc["accessors"][a];
        const json& y = out.doc["accessors"][b];
        ASSERT_EQ(x["count"], y["count"]);
        for (size_t i = 0; i < x["count"].get<size_t>(); ++i)
            EXPECT_EQ(element(in, a, i), element(out, b, i));
    };
    same_data(in.doc["skins"][0]["inverseBindMatrices"].get<size_t>(),
              out.doc["skins"][0]["inverseBindMatrices"].get<size_t>());
    for (size_t s = 0; s < 2; ++s)
        for (const char* k : {"input", "output"})
            same_data(in.doc["animations"][0]["samplers"][s][k].get<size_t>(),
                      out.doc["animations"][0]["samplers"][s][k].get<size_t>());
    // the points pass through
    const json& pin = in.doc["meshes"][1]["primitives"][0];
    const json& pout = out.doc["meshes"][1]["primitives"][0];
    EXPECT_EQ(pout["mode"], 0);
    same_data(pin["attributes"]["POSITION"].get<size_t>(), pout["attributes"]["POSITION"].get<size_t>());

    ASSERT_EQ(out.doc["meshes"][0]["primitives"].size(), 2u);
    size_t triangles = 0;
    for (size_t p = 0; p < 2; ++p) {
        const json& a = in.doc["meshes"][0]["primitives"][p];
        const json& b = out.doc["meshes"][0]["primitives"][p];
        EXPECT_EQ(b["material"], a["material"]);
        std::set<std::string> names_in, names_out;
        for (auto& item : a["attributes"].items())
            names_in.insert(item.key());
        for (auto& item : b["attributes"].items())
            names_out.insert(item.key());
        EXPECT_EQ(names_out, names_in);
        ASSERT_EQ(b["targets"].size(), 1u);
        std::vector<std::string> rin = vertex_records(in, a), rout = vertex_records(out, b);
        std::set<std::string> own(rin.begin(), rin.end());
        EXPECT_LT(rout.size(), rin.size());
        for (size_t v = 0; v < rout.size(); ++v)
            EXPECT_TRUE(own.count(rout[v])) << "vertex " << v << " of primitive " << p << " is not one of the file's";
        std::set<std::string> distinct(rout.begin(), rout.end());
        EXPECT_EQ(distinct.size(), rout.size()) << "a vertex written twice";
        size_t ia = b["indices"].get<size_t>();
        size_t count = out.doc["accessors"][ia]["count"].get<size_t>();
        std::vector<char> used(rout.size(), 0);
        for (size_t i = 0; i < count; ++i) {
            uint32_t x = index_at(out, ia, i);
            ASSERT_LT(x, rout.size());
            used[x] = 1;
        }
        EXPECT_EQ(std::count(used.begin(), used.end(), 1), long(rout.size())) << "an unused vertex written";
        triangles += count / 3;
    }
    EXPECT_EQ(triangles, j["output_faces"].get<size_t>());
    // nothing of the input's primitives is left behind in the file
    EXPECT_LT(out.bin.size(), in.bin.size());

    // the library reads it back as the same kind of scene
    std::vector<std::string> warnings;
    GltfScene back = GltfScene::read(dir + "/out.glb", &warnings);
    EXPECT_EQ(back.mesh_count(), 2u);
    EXPECT_EQ(back.instance_count(0), 2u);
    EXPECT_FALSE(back.has_triangles(1));
    EXPECT_EQ(back.triangle_count(0), triangles);
}

// QEM places vertices anew: the positions are written as floats, every other attribute is the
// source vertex's. --flatten gives the one mesh in world space as before; --faces shares the
// target among the meshes by their triangles.
TEST(Scene, QemFlattenAndFaces) {
    std::string dir = temp_dir();
    write_scene(dir + "/scene.glb");
    json q =
        run_json(lodlab() + " simplify " + dir + "/scene.glb -o " + dir + "/qem.glb --method qem --percent 60 --json");
    ASSERT_FALSE(q.is_null());
    Glb in = read_glb(dir + "/scene.glb"), out = read_glb(dir + "/qem.glb");
    const json& b = out.doc["meshes"][0]["primitives"][0];
    EXPECT_EQ(out.doc["accessors"][b["attributes"]["POSITION"].get<size_t>()]["componentType"], 5126);
    std::set<std::string> weights;
    const json& a = in.doc["meshes"][0]["primitives"][0];
    for (size_t i = 0; i < in.doc["accessors"][a["attributes"]["WEIGHTS_0"].get<size_t>()]["count"].get<size_t>(); ++i)
        weights.insert(element(in, a["attributes"]["WEIGHTS_0"].get<size_t>(), i));
    size_t wa = b["attributes"]["WEIGHTS_0"].get<size_t>();
    for (size_t i = 0; i < out.doc["accessors"][wa]["count"].get<size_t>(); ++i)
        EXPECT_TRUE(weights.count(element(out, wa, i))) << "skin weight " << i << " invented";

    json f = run_json(lodlab() + " simplify " + dir + "/scene.glb -o " + dir + "/flat.glb --flatten --json");
    ASSERT_FALSE(f.is_null());
    EXPECT_FALSE(f.contains("scene"));
    Glb flat = read_glb(dir + "/flat.glb");
    EXPECT_FALSE(flat.doc.contains("skins"));
    EXPECT_EQ(flat.doc["meshes"].size(), 1u);

    json n = run_json(lodlab() + " simplify " + dir + "/scene.glb -o " + dir + "/faces.gltf --faces 100 --json");
    ASSERT_FALSE(n.is_null());
    EXPECT_LE(n["output_faces"].get<int>(), 104);
    EXPECT_GE(n["output_faces"].get<int>(), 90);
    EXPECT_TRUE(file_exists(dir + "/faces.bin"));
    json g = json::parse(slurp(dir + "/faces.gltf"));
    EXPECT_EQ(g["buffers"][0]["uri"], "faces.bin");
    EXPECT_EQ(g["nodes"], in.doc["nodes"]);
}

// A primitive's triangles as the bytes of their vertices' records, each rotated to start at its
// least record, sorted: the same for two files that hold the same triangles in another order.
std::vector<std::string> triangle_records(const Glb& g, const json& prim) {
    std::vector<std::string> v = vertex_records(g, prim);
    size_t ia = prim["indices"].get<size_t>();
    size_t count = g.doc["accessors"][ia]["count"].get<size_t>();
    std::vector<std::string> out;
    for (size_t i = 0; i + 2 < count; i += 3) {
        std::string c[3] = {v.at(index_at(g, ia, i)), v.at(index_at(g, ia, i + 1)), v.at(index_at(g, ia, i + 2))};
        size_t first = std::min_element(c, c + 3) - c;
        out.push_back(c[first] + "|" + c[(first + 1) % 3] + "|" + c[(first + 2) % 3]);
    }
    std::sort(out.begin(), out.end());
    return out;
}

// lodlab build keeps a glTF scene whole beside the flattened asset (docs/lodseq.md, "Scenes"):
// lodlab extract to a .glb writes a level of every mesh back into the source, the same triangles
// as lodlab simplify gives at the same percentage, with the nodes, skins and animations; it finds
// the source beside the .lodseq or through --source, refuses one whose meshes changed and warns
// about one that changed elsewhere.
TEST(Scene, BuildAndExtractKeepTheScene) {
    std::string dir = temp_dir();
    write_scene(dir + "/scene.glb");
    json b = run_json(lodlab() + " build " + dir + "/scene.glb -o " + dir + "/s.lodseq --methods vollod,qem --json");
    ASSERT_FALSE(b.is_null());
    EXPECT_EQ(b["scene"], "kept");
    EXPECT_EQ(b["scene_meshes"], 1);
    json info = run_json(lodlab() + " info " + dir + "/s.lodseq --json");
    ASSERT_FALSE(info.is_null());
    ASSERT_EQ(info["scene"]["meshes"].size(), 1u);
    EXPECT_EQ(info["scene"]["meshes"][0]["faces"], 2 * 16 * 16);
    EXPECT_EQ(info["scene"]["source_bytes"].get<size_t>(), slurp(dir + "/scene.glb").size());

    Glb in = read_glb(dir + "/scene.glb");
    for (const char* method : {"vollod", "qem"}) {
        std::string m = method;
        json e = run_json(lodlab() + " extract " + dir + "/s.lodseq -o " + dir + "/e_" + m + ".glb --method " + m +
                          " --percent 75 --json");
        json s = run_json(lodlab() + " simplify " + dir + "/scene.glb -o " + dir + "/s_" + m + ".glb --method " + m +
                          " --percent 75 --json");
        ASSERT_FALSE(e.is_null() || s.is_null());
        EXPECT_EQ(e["scene"], "kept");
        EXPECT_EQ(e["output_faces"], s["output_faces"]) << m;
        EXPECT_LT(e["output_faces"].get<int>(), 2 * 16 * 16 / 2) << m;
        Glb ex = read_glb(dir + "/e_" + m + ".glb"), si = read_glb(dir + "/s_" + m + ".glb");
        ASSERT_FALSE(ex.doc.is_null());
        EXPECT_EQ(ex.doc["nodes"], in.doc["nodes"]) << m;
        EXPECT_EQ(ex.doc["skins"].size(), 1u) << m;
        EXPECT_EQ(ex.doc["animations"][0]["channels"], in.doc["animations"][0]["channels"]) << m;
        ASSERT_EQ(ex.doc["meshes"][0]["primitives"].size(), si.doc["meshes"][0]["primitives"].size());
        for (size_t p = 0; p < si.doc["meshes"][0]["primitives"].size(); ++p)
            EXPECT_EQ(triangle_records(ex, ex.doc["meshes"][0]["primitives"][p]),
                      triangle_records(si, si.doc["meshes"][0]["primitives"][p]))
                << m << ", primitive " << p;
    }
    json faces = run_json(lodlab() + " extract " + dir + "/s.lodseq -o " + dir + "/f.glb --faces 100 --json");
    ASSERT_FALSE(faces.is_null());
    EXPECT_LE(faces["output_faces"].get<int>(), 104);
    EXPECT_GE(faces["output_faces"].get<int>(), 90);
    json flat =
        run_json(lodlab() + " extract " + dir + "/s.lodseq -o " + dir + "/flat.glb --percent 50 --flatten --json");
    ASSERT_FALSE(flat.is_null());
    EXPECT_FALSE(flat.contains("scene"));
    EXPECT_FALSE(read_glb(dir + "/flat.glb").doc.contains("skins"));

    // moved: found beside the .lodseq, or through --source; else one line and nothing written
    std::string other = temp_dir();
    ASSERT_EQ(std::rename((dir + "/s.lodseq").c_str(), (other + "/s.lodseq").c_str()), 0);
    ASSERT_EQ(std::rename((dir + "/scene.glb").c_str(), (other + "/moved.glb").c_str()), 0);
    auto missing = run(lodlab() + " extract " + other + "/s.lodseq -o " + other + "/x.glb --percent 50");
    EXPECT_EQ(missing.exit_code, 1);
    EXPECT_NE(missing.err.find("not found"), std::string::npos) << missing.err;
    EXPECT_EQ(std::count(missing.err.begin(), missing.err.end(), '\n'), 1) << missing.err;
    EXPECT_FALSE(file_exists(other + "/x.glb"));
    json found = run_json(lodlab() + " extract " + other + "/s.lodseq -o " + other + "/x.glb --percent 50 --source " +
                          other + "/moved.glb --json");
    ASSERT_FALSE(found.is_null());
    EXPECT_EQ(found["scene"], "kept");

    // changed beside its meshes (a node renamed): a warning, the levels go in
    Glb renamed = in;
    renamed.doc["nodes"][0]["name"] = "renamed";
    write_glb(other + "/renamed.glb", renamed.doc, renamed.bin);
    auto r = run(lodlab() + " extract " + other + "/s.lodseq -o " + other + "/y.glb --percent 50 --source " + other +
                 "/renamed.glb");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("changed since"), std::string::npos) << r.err;
    EXPECT_EQ(read_glb(other + "/y.glb").doc["nodes"][0]["name"], "renamed");
    // a mesh changed (one position moved): refused
    Glb moved = in;
    size_t pa = in.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<size_t>();
    const json& view = in.doc["bufferViews"][in.doc["accessors"][pa]["bufferView"].get<size_t>()];
    size_t at = view.value("byteOffset", size_t(0)) + in.doc["accessors"][pa].value("byteOffset", size_t(0)) + 8;
    float z;
    std::memcpy(&z, &moved.bin[at], 4);
    z += 0.25f;
    std::memcpy(&moved.bin[at], &z, 4);
    write_glb(other + "/edited.glb", moved.doc, moved.bin);
    auto refused = run(lodlab() + " extract " + other + "/s.lodseq -o " + other + "/z.glb --percent 50 --source " +
                       other + "/edited.glb");
    EXPECT_EQ(refused.exit_code, 1);
    EXPECT_NE(refused.err.find("is not the mesh"), std::string::npos) << refused.err;
    EXPECT_FALSE(file_exists(other + "/z.glb"));
}

// A material's alpha mode and cutoff go through the flattened path (lod::Material) as through the
// scene: a flattened .glb, a .lodseq and its extracted level keep MASK with its cutoff and BLEND,
// an opaque material stays opaque whatever its factor's alpha, and the MTL writes d for BLEND only.
TEST(Scene, AlphaModesGoThroughTheFlattenedPath) {
    std::string dir = temp_dir();
    write_scene(dir + "/plain.glb");
    Glb g = read_glb(dir + "/plain.glb");
    ASSERT_GE(g.doc["materials"].size(), 2u);
    g.doc["materials"][0]["alphaMode"] = "MASK";
    g.doc["materials"][0]["alphaCutoff"] = 0.25;
    g.doc["materials"][1]["alphaMode"] = "BLEND";
    g.doc["materials"][1]["pbrMetallicRoughness"]["baseColorFactor"] = {1, 1, 1, 0.5};
    write_glb(dir + "/scene.glb", g.doc, g.bin);
    auto modes = [](const json& doc) {
        std::multiset<std::string> out;
        for (const json& m : doc["materials"])
            out.insert(m.value("alphaMode", std::string("OPAQUE")) + "@" + std::to_string(m.value("alphaCutoff", 0.5)));
        return out;
    };
    std::multiset<std::string> want = modes(g.doc);
    ASSERT_FALSE(
        run_json(lodlab() + " simplify " + dir + "/scene.glb --flatten -o " + dir + "/flat.glb --json").is_null());
    EXPECT_EQ(modes(read_glb(dir + "/flat.glb").doc), want);
    ASSERT_FALSE(
        run_json(lodlab() + " build " + dir + "/scene.glb --flatten --methods vollod -o " + dir + "/s.lodseq --json")
            .is_null());
    ASSERT_FALSE(
        run_json(lodlab() + " extract " + dir + "/s.lodseq --percent 50 -o " + dir + "/level.glb --json").is_null());
    EXPECT_EQ(modes(read_glb(dir + "/level.glb").doc), want);
    // opaque with a factor's alpha under 1: still opaque
    g.doc["materials"][1].erase("alphaMode");
    write_glb(dir + "/opaque.glb", g.doc, g.bin);
    ASSERT_FALSE(
        run_json(lodlab() + " simplify " + dir + "/opaque.glb --flatten -o " + dir + "/o.glb --json").is_null());
    EXPECT_EQ(modes(read_glb(dir + "/o.glb").doc).count("OPAQUE@" + std::to_string(0.5)),
              g.doc["materials"].size() - 1);
    ASSERT_FALSE(
        run_json(lodlab() + " simplify " + dir + "/scene.glb --flatten -o " + dir + "/flat.obj --json").is_null());
    std::string mtl = slurp(dir + "/flat.mtl");
    EXPECT_NE(mtl.find("d 0.5"), std::string::npos) << mtl;
}

// The flattened path keeps a material's other slots (docs/formats.md): metallic and roughness
// with their texture, the normal, occlusion and emissive textures with their scale, strength and
// factor, through simplify and through build + extract; a slot on TEXCOORD_1, which the
// flattened mesh does not keep, is left out with a warning; an MTL keeps the normal and emissive
// slots. The Khronos validator finds no error.
TEST(Scene, MaterialSlotsGoThroughTheFlattenedPath) {
    const std::string npm = LODLAB_NPM_DIR;
    ASSERT_TRUE(file_exists(npm + "/node_modules/gltf-validator/package.json"))
        << "gltf-validator is not installed in " << npm
        << " (scripts/bootstrap.sh test installs it from npm; was the npm registry reachable?)";
    std::string dir = temp_dir();
    write_scene(dir + "/plain.glb");
    Glb g = read_glb(dir + "/plain.glb");
    ASSERT_GE(g.doc["materials"].size(), 2u);
    // a 1 x 1 PNG, embedded twice (two images, so the slots can be told apart)
    const std::string png = "data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNk+"
                            "M9QDwADhgGAWjR9awAAAABJRU5ErkJggg==";
    g.doc["images"] = {{{"uri", png}}, {{"uri", png}, {"name", "second"}}};
    g.doc["textures"] = {{{"source", 0}}, {{"source", 1}}};
    json& m0 = g.doc["materials"][0];
    m0["pbrMetallicRoughness"]["metallicFactor"] = 0.25;
    m0["pbrMetallicRoughness"]["roughnessFactor"] = 0.5;
    m0["pbrMetallicRoughness"]["metallicRoughnessTexture"] = {{"index", 1}};
    m0["normalTexture"] = {{"index", 0}, {"scale", 0.5}};
    m0["occlusionTexture"] = {{"index", 1}, {"strength", 0.75}};
    m0["emissiveTexture"] = {{"index", 0}};
    m0["emissiveFactor"] = {0.5, 0.25, 0.0};
    g.doc["materials"][1]["normalTexture"] = {{"index", 0}, {"texCoord", 1}};
    write_glb(dir + "/scene.glb", g.doc, g.bin);
    auto slots = [](const json& doc) {
        std::map<std::string, std::string> out; // material name -> what it holds
        for (const json& m : doc["materials"]) {
            const json& pbr = m["pbrMetallicRoughness"];
            std::ostringstream s;
            s << "metallic " << pbr.value("metallicFactor", 1.0) << " roughness " << pbr.value("roughnessFactor", 1.0);
            s << (pbr.contains("metallicRoughnessTexture") ? " mr" : "");
            if (m.contains("normalTexture")) s << " normal " << m["normalTexture"].value("scale", 1.0);
            if (m.contains("occlusionTexture")) s << " occlusion " << m["occlusionTexture"].value("strength", 1.0);
            if (m.contains("emissiveTexture")) s << " emissive";
            if (m.contains("emissiveFactor")) s << " " << m["emissiveFactor"].dump();
            // every slot names a texture whose image is there
            for (const json* t : {&pbr, &m})
                for (const char* key : {"baseColorTexture", "metallicRoughnessTexture", "normalTexture",
                                        "occlusionTexture", "emissiveTexture"})
                    if (t->contains(key)) {
                        size_t index = (*t)[key]["index"];
                        EXPECT_LT(index, doc["textures"].size()) << key;
                        EXPECT_LT(size_t(doc["textures"][index]["source"]), doc["images"].size()) << key;
                    }
            out[m["name"]] = s.str();
        }
        return out;
    };
    const std::map<std::string, std::string> want = {
        {"left", "metallic 0.25 roughness 0.5 mr normal 0.5 occlusion 0.75 emissive [0.5,0.25,0.0]"},
        {"right", "metallic 1 roughness 1"}};
    auto flat = run(lodlab() + " simplify " + dir + "/scene.glb --flatten -o " + dir + "/flat.glb");
    ASSERT_EQ(flat.exit_code, 0) << flat.err;
    EXPECT_NE(flat.err.find("TEXCOORD_1"), std::string::npos) << flat.err;
    EXPECT_EQ(slots(read_glb(dir + "/flat.glb").doc), want);
    ASSERT_FALSE(
        run_json(lodlab() + " build " + dir + "/scene.glb --flatten --methods vollod -o " + dir + "/s.lodseq --json")
            .is_null());
    ASSERT_FALSE(
        run_json(lodlab() + " extract " + dir + "/s.lodseq --percent 50 -o " + dir + "/level.gltf --json").is_null());
    EXPECT_EQ(slots(json::parse(slurp(dir + "/level.gltf"))), want);
    // OBJ + MTL holds the normal (`norm`) and emissive (`map_Ke`, `Ke`) slots, and reads them back
    auto obj = run(lodlab() + " simplify " + dir + "/scene.glb --flatten --percent 0 -o " + dir + "/flat.obj");
    ASSERT_EQ(obj.exit_code, 0) << obj.err;
    std::string mtl = slurp(dir + "/flat.mtl");
    for (const char* line : {"\nnorm ", "\nmap_Ke ", "\nKe 0.5 0.25 0\n"})
        EXPECT_NE(mtl.find(line), std::string::npos) << line << " in\n" << mtl;
    auto back = run(lodlab() + " simplify " + dir + "/flat.obj --percent 0 -o " + dir + "/back.glb");
    ASSERT_EQ(back.exit_code, 0) << back.err;
    const std::map<std::string, std::string> from_mtl = {
        {"left", "metallic 0 roughness 1 normal 1 emissive [0.5,0.25,0.0]"}, {"right", "metallic 0 roughness 1"}};
    EXPECT_EQ(slots(read_glb(dir + "/back.glb").doc), from_mtl);
    const std::string node = "NODE_PATH=" + npm + "/node_modules node " + std::string(LODLAB_SCRIPTS);
    auto v = run(node + "/validate-gltf.js " + dir + "/flat.glb " + dir + "/level.gltf " + dir + "/back.glb");
    ASSERT_EQ(v.exit_code, 0) << v.err;
    std::istringstream lines(v.out);
    std::string line;
    int checked = 0;
    while (std::getline(lines, line)) {
        json r = json::parse(line);
        EXPECT_EQ(r["errors"], 0) << r.dump();
        ++checked;
    }
    EXPECT_EQ(checked, 3) << v.out;
}

// lodlab info names what a scene holds beside its triangles.
TEST(Scene, InfoSummarizesTheScene) {
    std::string dir = temp_dir();
    write_scene(dir + "/scene.glb");
    json j = run_json(lodlab() + " info " + dir + "/scene.glb --json");
    ASSERT_FALSE(j.is_null());
    const json& s = j["scene"];
    EXPECT_EQ(s["meshes"], 2);
    EXPECT_EQ(s["meshes_drawn"], 1);
    EXPECT_EQ(s["nodes"], 8);
    EXPECT_EQ(s["instances"], 3);
    EXPECT_EQ(s["skins"], 1);
    EXPECT_EQ(s["animations"], 1);
    EXPECT_EQ(s["morph_primitives"], 2);
    EXPECT_EQ(s["point_line_primitives"], 1);
    EXPECT_EQ(s["cameras"], 1);
    // flattened, the two instances coincide: the second is dropped as duplicate triangles
    EXPECT_EQ(j["faces"], 2 * 16 * 16);
    EXPECT_EQ(j["filter"]["duplicate_triangles"], 2 * 16 * 16);
}

// lodlab export on a kept scene: a chain per mesh, MSFT_lod on every node that draws it, each
// level node drawing its level with the node's skin; the scene otherwise as it came in.
TEST(Scene, ExportWritesAChainOnEveryNodeThatDrawsTheMesh) {
    std::string dir = temp_dir();
    write_scene(dir + "/scene.glb");
    json j = run_json(lodlab() + " export " + dir + "/scene.glb -o " + dir + "/chain.glb --levels 100,50,20 --json");
    ASSERT_FALSE(j.is_null());
    EXPECT_EQ(j["scene"], "kept");
    ASSERT_EQ(j["meshes"].size(), 1u);
    const json& levels = j["meshes"][0]["levels"];
    ASSERT_EQ(levels.size(), 3u);
    EXPECT_EQ(j["meshes"][0]["instances"], 2);
    Glb in = read_glb(dir + "/scene.glb"), out = read_glb(dir + "/chain.glb");
    ASSERT_FALSE(out.doc.is_null());
    EXPECT_EQ(out.doc["extensionsUsed"], json::array({"KHR_lights_punctual", "MSFT_lod"}));
    for (const char* key : {"scene", "scenes", "cameras", "materials", "skins", "animations"})
        EXPECT_EQ(out.doc[key].size(), in.doc[key].size()) << key;
    EXPECT_EQ(out.doc["scenes"], in.doc["scenes"]) << "the level nodes are in no scene";
    ASSERT_EQ(out.doc["meshes"].size(), 4u) << "the sheet, the points, two coarser sheets";
    ASSERT_EQ(out.doc["nodes"].size(), in.doc["nodes"].size() + 4);
    for (size_t n : {1, 2}) {
        const json& node = out.doc["nodes"][n];
        EXPECT_EQ(node["mesh"], 0);
        const json& ids = node["extensions"]["MSFT_lod"]["ids"];
        ASSERT_EQ(ids.size(), 2u);
        const json& hints = node["extras"]["MSFT_screencoverage"];
        ASSERT_EQ(hints.size(), 3u);
        for (size_t k = 0; k < 2; ++k) {
            const json& lod = out.doc["nodes"][ids[k].get<size_t>()];
            EXPECT_EQ(lod["mesh"], 2 + k);
            EXPECT_EQ(lod["skin"], 0);
            EXPECT_LT(hints[k + 1].get<double>(), hints[k].get<double>());
            size_t faces = 0;
            for (const json& p : out.doc["meshes"][2 + k]["primitives"])
                faces += out.doc["accessors"][p["indices"].get<size_t>()]["count"].get<size_t>() / 3;
            EXPECT_EQ(faces, levels[k + 1]["faces"].get<size_t>());
            EXPECT_EQ(out.doc["meshes"][2 + k]["weights"], in.doc["meshes"][0]["weights"]);
        }
    }
    // the finest level is the file's own mesh, its vertices as they were
    const json& a = in.doc["meshes"][0]["primitives"][0];
    const json& b = out.doc["meshes"][0]["primitives"][0];
    EXPECT_EQ(vertex_records(out, b), vertex_records(in, a));
}

// The real clients see the same scene in the output as in the input: the Khronos validator no
// new error or warning, three.js's GLTFLoader (headless chromium) the same meshes, skinned and
// morphed meshes (three.js makes one per node and primitive: 2 x 2), materials, objects,
// animations and cameras, on fewer triangles.
TEST(SceneClients, ValidatorAndThreeSeeTheSameScene) {
    const std::string npm = LODLAB_NPM_DIR;
    for (const char* package : {"gltf-validator", "three", "puppeteer-core"})
        ASSERT_TRUE(file_exists(npm + "/node_modules/" + package + "/package.json"))
            << package << " is not installed in " << npm
            << " (scripts/bootstrap.sh test installs it from npm; was the npm registry reachable?)";
    std::string dir = temp_dir();
    write_scene(dir + "/scene.glb");
    json half = run_json(lodlab() + " simplify " + dir + "/scene.glb -o " + dir + "/half.glb --percent 50 --json");
    json qem = run_json(lodlab() + " simplify " + dir + "/scene.glb -o " + dir + "/qem.gltf --method qem --json");
    json built = run_json(lodlab() + " build " + dir + "/scene.glb -o " + dir + "/s.lodseq --methods vollod --json");
    json extracted =
        run_json(lodlab() + " extract " + dir + "/s.lodseq -o " + dir + "/extracted.glb --percent 60 --json");
    ASSERT_FALSE(half.is_null() || qem.is_null() || built.is_null() || extracted.is_null());
    const std::vector<std::string> files = {dir + "/scene.glb", dir + "/half.glb", dir + "/qem.gltf",
                                            dir + "/extracted.glb"};
    std::string list;
    for (const std::string& f : files)
        list += " " + f;
    const std::string node = "NODE_PATH=" + npm + "/node_modules node " + std::string(LODLAB_SCRIPTS);
    auto lines = [&](const std::string& command) {
        auto r = run(command);
        EXPECT_EQ(r.exit_code, 0) << command << ": " << r.err;
        std::vector<json> out;
        std::istringstream in(r.out);
        std::string line;
        while (std::getline(in, line))
            out.push_back(json::parse(line));
        EXPECT_EQ(out.size(), files.size()) << r.out << r.err;
        return out;
    };
    std::vector<json> v = lines(node + "/validate-gltf.js" + list);
    ASSERT_EQ(v.size(), files.size());
    EXPECT_EQ(v[0]["errors"], 0) << v[0].dump();
    for (size_t k = 1; k < files.size(); ++k) {
        EXPECT_EQ(v[k]["errors"], 0) << v[k].dump();
        EXPECT_LE(v[k]["warnings"].get<int>(), v[0]["warnings"].get<int>()) << v[k].dump();
    }
    std::vector<json> t = lines(node + "/browser-load.js three" + list);
    ASSERT_EQ(t.size(), files.size());
    EXPECT_FALSE(t[0].contains("error")) << t[0].dump();
    EXPECT_EQ(t[0]["skinned"], 4) << t[0].dump();
    EXPECT_EQ(t[0]["morphed"], 4) << t[0].dump();
    for (size_t k = 1; k < files.size(); ++k) {
        EXPECT_FALSE(t[k].contains("error")) << t[k].dump();
        for (const char* key : {"meshes", "skinned", "morphed", "materials", "objects", "animations", "cameras"})
            EXPECT_EQ(t[k][key], t[0][key]) << key << ": " << t[k].dump();
        EXPECT_LT(t[k]["triangles"].get<double>(), t[0]["triangles"].get<double>()) << t[k].dump();
        EXPECT_GT(t[k]["covered"].get<double>(), 0.5 * t[0]["covered"].get<double>()) << t[k].dump();
    }
    // Babylon.js (MSFT_lod) loads every level of both instances' chains
    json chain =
        run_json(lodlab() + " export " + dir + "/scene.glb -o " + dir + "/chain.glb --levels 100,40,10 --json");
    ASSERT_FALSE(chain.is_null());
    auto cv = run(node + "/validate-gltf.js " + dir + "/chain.glb");
    ASSERT_EQ(cv.exit_code, 0) << cv.err;
    json checked = json::parse(cv.out.substr(0, cv.out.find('\n')));
    EXPECT_EQ(checked["errors"], 0) << checked.dump();
    EXPECT_LE(checked["warnings"].get<int>(), v[0]["warnings"].get<int>()) << checked.dump();
    auto b = run(node + "/browser-load.js babylon " + dir + "/chain.glb");
    ASSERT_EQ(b.exit_code, 0) << b.err;
    json loaded = json::parse(b.out.substr(0, b.out.find('\n')));
    EXPECT_FALSE(loaded.contains("error")) << loaded.dump();
    EXPECT_EQ(loaded["lod_nodes"], 2) << loaded.dump();
    EXPECT_EQ(loaded["lods_loaded"], json::array({0, 1, 2})) << loaded.dump();
}
