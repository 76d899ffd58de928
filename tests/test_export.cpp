// lodlab export end to end (docs/formats.md, LOD chains): the MSFT_lod file's structure and
// hints, the shared vertex buffer of half-edge levels, one file per level with --split, the
// usage errors, and the real clients that read what it writes: the Khronos glTF-Validator and
// three.js's GLTFLoader drawing in Debian's chromium (npm packages, scripts/bootstrap.sh).
#include "lodlab/io.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

using namespace lod;
using namespace lodtest;

namespace {

// The JSON chunk of a .glb.
nlohmann::json glb_json(const std::string& path) {
    std::string b = slurp(path);
    if (b.size() < 20 || b.compare(0, 4, "glTF") != 0) return nullptr;
    uint32_t length = 0;
    std::memcpy(&length, b.data() + 12, 4);
    return nlohmann::json::parse(b.substr(20, length));
}

nlohmann::json run_json(const std::string& command) {
    auto r = run(command);
    EXPECT_EQ(r.exit_code, 0) << command << ": " << r.err;
    return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
}

} // namespace

// A half-edge method's chain: one node per level, MSFT_lod on the scene's node naming the others
// in order, the hints in its extras (decreasing, the coarsest's at a half-pixel sphere), every
// level's primitive on the same vertex accessors with its own indices, each level at or under
// its target with a non-decreasing measured error. Read back, the file is the finest level.
TEST(Export, MsftLodChainOfAHalfEdgeMethodSharesOneVertexBuffer) {
    std::string dir = temp_dir();
    nlohmann::json j = run_json(lodlab() + " export " + asset("cow.off") + " --method pvlod --levels 100,40,10 -o " +
                                dir + "/cow.glb --json");
    ASSERT_FALSE(j.is_null());
    EXPECT_EQ(j["vertices"], "shared");
    const nlohmann::json& levels = j["levels"];
    ASSERT_EQ(levels.size(), 3u);
    size_t input = j["input_faces"].get<size_t>();
    EXPECT_EQ(levels[0]["faces"].get<size_t>(), input);
    EXPECT_EQ(levels[0]["error"].get<double>(), 0.0);
    for (size_t k = 1; k < 3; ++k) {
        EXPECT_LE(levels[k]["faces"].get<size_t>(), levels[k]["target_faces"].get<size_t>());
        EXPECT_GE(levels[k]["faces"].get<size_t>(), levels[k]["target_faces"].get<size_t>() - 2)
            << "a collapse takes two";
        EXPECT_GT(levels[k]["error"].get<double>(), 0.0);
        EXPECT_GE(levels[k]["error"].get<double>(), levels[k - 1]["error"].get<double>());
        EXPECT_LT(levels[k]["screen_coverage"].get<double>(), levels[k - 1]["screen_coverage"].get<double>());
    }
    const double pi = 3.14159265358979323846;
    EXPECT_NEAR(levels[2]["screen_coverage"].get<double>(), pi * 0.25 / (1920.0 * 1080.0), 1e-12);

    nlohmann::json g = glb_json(dir + "/cow.glb");
    ASSERT_FALSE(g.is_null());
    EXPECT_EQ(g["extensionsUsed"], nlohmann::json::array({"MSFT_lod"}));
    EXPECT_FALSE(g.contains("extensionsRequired")) << "an engine without MSFT_lod draws the finest level";
    EXPECT_EQ(g["scenes"][0]["nodes"], nlohmann::json::array({0}));
    ASSERT_EQ(g["nodes"].size(), 3u);
    EXPECT_EQ(g["nodes"][0]["extensions"]["MSFT_lod"]["ids"], nlohmann::json::array({1, 2}));
    const nlohmann::json& hints = g["nodes"][0]["extras"]["MSFT_screencoverage"];
    ASSERT_EQ(hints.size(), 3u);
    for (size_t k = 0; k < 3; ++k) {
        EXPECT_DOUBLE_EQ(hints[k].get<double>(), levels[k]["screen_coverage"].get<double>());
        int mesh = g["nodes"][k]["mesh"].get<int>();
        const nlohmann::json& prims = g["meshes"][size_t(mesh)]["primitives"];
        ASSERT_EQ(prims.size(), 1u);
        EXPECT_EQ(prims[0]["attributes"]["POSITION"], g["meshes"][0]["primitives"][0]["attributes"]["POSITION"]);
        size_t idx = prims[0]["indices"].get<size_t>();
        EXPECT_EQ(g["accessors"][idx]["count"].get<size_t>(), 3 * levels[k]["faces"].get<size_t>());
    }
    Mesh back = read_mesh(dir + "/cow.glb");
    EXPECT_EQ(back.triangle_count(), input);
}

// QEM moves vertices: each level has its own vertex accessors.
TEST(Export, QemLevelsEachHaveTheirOwnVertices) {
    std::string dir = temp_dir();
    nlohmann::json j = run_json(lodlab() + " export " + asset("cow.off") + " --method qem --levels 100,25 -o " + dir +
                                "/q.gltf --json");
    ASSERT_FALSE(j.is_null());
    EXPECT_EQ(j["vertices"], "per level");
    nlohmann::json g = nlohmann::json::parse(slurp(dir + "/q.gltf"));
    ASSERT_EQ(g["meshes"].size(), 2u);
    EXPECT_NE(g["meshes"][0]["primitives"][0]["attributes"]["POSITION"],
              g["meshes"][1]["primitives"][0]["attributes"]["POSITION"]);
    EXPECT_TRUE(file_exists(dir + "/q.bin"));
}

// --split: one file per level, each a whole mesh with its materials (the spider's MTL and
// textures beside each OBJ); a level the seams stop short of is reported, and a repeat left out.
TEST(Export, SplitWritesOneFilePerLevel) {
    std::string dir = temp_dir();
    auto r =
        run(lodlab() + " export " + asset("spider.obj") + " --levels 100,50,25,10 --split -o " + dir + "/s.obj --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    nlohmann::json j = nlohmann::json::parse(r.out);
    const nlohmann::json& levels = j["levels"];
    ASSERT_GE(levels.size(), 2u);
    EXPECT_EQ(j["vertices"], "per level");
    const size_t materials = read_mesh(asset("spider.obj")).materials.size();
    for (size_t k = 0; k < levels.size(); ++k) {
        std::string file = dir + "/s_lod" + std::to_string(k) + ".obj";
        EXPECT_EQ(levels[k]["file"], file);
        Mesh m = read_mesh(file);
        EXPECT_EQ(m.triangle_count(), levels[k]["faces"].get<size_t>()) << file;
        EXPECT_EQ(m.materials.size(), materials) << file;
        EXPECT_TRUE(file_exists(dir + "/s_lod" + std::to_string(k) + ".mtl"));
    }
    EXPECT_TRUE(file_exists(dir + "/SpiderTex.jpg"));
    if (levels.size() < 4) {
        EXPECT_NE(r.err.find("left out, it would repeat the level before"), std::string::npos) << r.err;
    }
}

TEST(Export, UsageErrorsWriteNothing) {
    std::string dir = temp_dir();
    const std::string in = " " + asset("cow.off");
    for (const std::string& args :
         {in + " -o " + dir + "/a.obj", in + " --levels 50,100 -o " + dir + "/a.glb",
          in + " --levels 100,x -o " + dir + "/a.glb", in + " --levels 0 -o " + dir + "/a.glb",
          in + " --screen 100 -o " + dir + "/a.glb", in + " --pixel-error 0 -o " + dir + "/a.glb"}) {
        auto r = run(lodlab() + " export" + args);
        EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    }
    auto r = run(lodlab() + " export " + dir + "/missing.obj -o " + dir + "/a.glb");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_FALSE(file_exists(dir + "/a.glb"));
    EXPECT_FALSE(file_exists(dir + "/a.obj"));
}

// The Khronos validator finds no error or warning in a chain; three.js's GLTFLoader loads and
// draws each file: the finest level of a chain (MSFT_lod is optional, so a client without it
// draws node 0), every texture decoded, and the frame not empty; Babylon.js's loader, which
// knows MSFT_lod, loads every level of a chain and keeps the finest.
TEST(Export, RealClientsReadTheChains) {
    const std::string npm = LODLAB_NPM_DIR;
    for (const char* package : {"gltf-validator", "three", "puppeteer-core", "babylonjs", "babylonjs-loaders"})
        ASSERT_TRUE(file_exists(npm + "/node_modules/" + package + "/package.json"))
            << package << " is not installed in " << npm
            << " (scripts/bootstrap.sh test installs it from npm; was the npm registry reachable?)";
    std::string dir = temp_dir();
    nlohmann::json spider =
        run_json(lodlab() + " export " + asset("spider.obj") + " --levels 100,50 -o " + dir + "/spider.glb --json");
    nlohmann::json cow =
        run_json(lodlab() + " export " + asset("cow.off") + " --levels 100,30,5 -o " + dir + "/cow.gltf --json");
    nlohmann::json split = run_json(lodlab() + " export " + asset("spider.obj") + " --levels 100,50 --split -o " + dir +
                                    "/sp.gltf --json");
    ASSERT_FALSE(spider.is_null() || cow.is_null() || split.is_null());
    std::vector<std::string> files = {dir + "/spider.glb", dir + "/cow.gltf", dir + "/sp_lod1.gltf"};
    std::string list;
    for (const std::string& f : files)
        list += " " + f;
    const std::string node = "NODE_PATH=" + npm + "/node_modules node " + std::string(LODLAB_SCRIPTS);

    auto v = run(node + "/validate-gltf.js" + list);
    ASSERT_EQ(v.exit_code, 0) << v.err;
    std::istringstream vl(v.out);
    std::string line;
    size_t validated = 0;
    while (std::getline(vl, line)) {
        nlohmann::json j = nlohmann::json::parse(line);
        EXPECT_EQ(j["errors"].get<int>(), 0) << line;
        EXPECT_EQ(j["warnings"].get<int>(), 0) << line;
        ++validated;
    }
    EXPECT_EQ(validated, files.size()) << v.out;

    auto load = [&](const std::string& client) {
        auto t = run(node + "/browser-load.js " + client + list);
        EXPECT_EQ(t.exit_code, 0) << t.err;
        std::istringstream tl(t.out);
        std::vector<nlohmann::json> loaded;
        while (std::getline(tl, line))
            loaded.push_back(nlohmann::json::parse(line));
        EXPECT_EQ(loaded.size(), files.size()) << t.out << t.err;
        return loaded;
    };
    std::vector<nlohmann::json> loaded = load("three");
    ASSERT_EQ(loaded.size(), files.size());
    for (const nlohmann::json& j : loaded) {
        EXPECT_FALSE(j.contains("error")) << j.dump();
        EXPECT_GT(j.value("covered", 0.0), 0.02) << j.dump();
    }
    EXPECT_EQ(loaded[0]["triangles"].get<size_t>(), spider["levels"][0]["faces"].get<size_t>());
    EXPECT_EQ(loaded[0]["lod_nodes"].get<int>(), 1);
    EXPECT_EQ(loaded[0]["materials"].get<int>(), 4);
    ASSERT_EQ(loaded[0]["textures"].size(), 4u) << loaded[0].dump();
    for (const nlohmann::json& size : loaded[0]["textures"])
        EXPECT_GT(size[0].get<int>(), 0);
    EXPECT_GT(loaded[0]["colours"].get<int>(), 256) << "the textures are drawn";
    EXPECT_EQ(loaded[1]["triangles"].get<size_t>(), cow["levels"][0]["faces"].get<size_t>());
    EXPECT_EQ(loaded[2]["triangles"].get<size_t>(), split["levels"][1]["faces"].get<size_t>());
    EXPECT_EQ(loaded[2]["lod_nodes"].get<int>(), 0);

    loaded = load("babylon");
    ASSERT_EQ(loaded.size(), files.size());
    for (const nlohmann::json& j : loaded) {
        EXPECT_FALSE(j.contains("error")) << j.dump();
        EXPECT_GT(j.value("covered", 0.0), 0.02) << j.dump();
    }
    EXPECT_EQ(loaded[0]["lods_loaded"].size(), spider["levels"].size()) << loaded[0].dump();
    EXPECT_EQ(loaded[1]["lods_loaded"].size(), cow["levels"].size()) << loaded[1].dump();
    EXPECT_EQ(loaded[0]["triangles"].get<size_t>(), spider["levels"][0]["faces"].get<size_t>());
    EXPECT_EQ(loaded[1]["triangles"].get<size_t>(), cow["levels"][0]["faces"].get<size_t>());
    EXPECT_EQ(loaded[0]["textures"].size(), 4u) << loaded[0].dump();
    EXPECT_EQ(loaded[2]["lods_loaded"].size(), 0u);
}
