// The command-line tools end to end: lodlab's commands, its exit codes and messages, the
// reference summary of the paper's cow, byte-identical builds whatever the thread count, and
// lodlab bench. These run the executables; the core tests (lodlab_core_tests) do not.
#include "lodlab/io.h"
#include "lodlab/level_error.h"
#include "lodlab/lodseq.h"
#include "lodlab/metro.h"
#include "lodlab/sequence.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

using namespace lod;
using namespace lodtest;

TEST(Cli, CowReferenceSummary) {
    std::string dir = lodtest::temp_dir();
    auto r =
        // the paper's Fig. 17 run, as the paper reads it: no fold budget
        lodtest::run(lodtest::lodlab() + " simplify " + asset("cow.off") + " -o " + dir +
                     "/cow90.obj --percent 90 --fold-budget off");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("Total vertices used : 2903"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("Total faces displayed : 5804"), std::string::npos);
    EXPECT_NE(r.out.find("Simplified 90% which is 2612 vertices."), std::string::npos);
    EXPECT_NE(r.out.find("Amount of time used was "), std::string::npos);
    size_t at = r.out.find("Faces left is : ");
    ASSERT_NE(at, std::string::npos);
    int faces = std::atoi(r.out.c_str() + at + 16);
    EXPECT_NEAR(faces, 581, 4);
    Mesh out = read_mesh(dir + "/cow90.obj");
    EXPECT_EQ(out.vertex_count(), 291u);
    EXPECT_EQ(int(out.triangle_count()), faces);
    // no method named: the default measure (docs/measures.md), the same level as naming it
    EXPECT_NE(r.out.find("Method : VolLOD"), std::string::npos) << r.out;
    auto named = lodtest::run(lodtest::lodlab() + " simplify " + asset("cow.off") + " -o " + dir +
                              "/named.obj --percent 90 --fold-budget off --method vollod");
    ASSERT_EQ(named.exit_code, 0) << named.err;
    EXPECT_EQ(lod::read_file(dir + "/named.obj"), lod::read_file(dir + "/cow90.obj"));
}

TEST(Cli, JsonAndBlend) {
    std::string dir = lodtest::temp_dir();
    auto r = lodtest::run(lodtest::lodlab() + " simplify " + asset("cow.off") + " -o " + dir +
                          "/b.ply --blend dclod=95,tclod=60,vollod=20,pvlod=45 --ratios auto --faces 1000 --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    nlohmann::json json = nlohmann::json::parse(r.out);
    for (const char* key : {"method", "removed_vertices", "output_vertices", "output_faces", "seconds"})
        EXPECT_TRUE(json.contains(key)) << key << " in " << r.out;
    EXPECT_EQ(json["input_vertices"], 2903);
    EXPECT_EQ(json["input_faces"], 5804);
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1);
    EXPECT_LE(read_mesh(dir + "/b.ply").triangle_count(), 1000u);
}

// How far a mesh can go at all, beside how far a criterion lets it.
TEST(Cli, InfoGivesTheReachBound) {
    auto i = lodtest::run(lodtest::lodlab() + " info " + asset("spider.obj"));
    ASSERT_EQ(i.exit_code, 0) << i.err;
    EXPECT_NE(i.out.find("reach bound   : at most 89.8 % of the vertices can go (18 pieces, 74 vertices must stay)"),
              std::string::npos)
        << i.out;
    // the scan's stray back faces dropped, as the paper's filter does
    auto j = lodtest::run(lodtest::lodlab() + " info --json --double-sided drop " + asset("bunny_holes.ply"));
    ASSERT_EQ(j.exit_code, 0) << j.err;
    nlohmann::json json = nlohmann::json::parse(j.out);
    EXPECT_EQ(json["pieces"], 1) << j.out;
    EXPECT_EQ(json["floor_vertices"], 166) << j.out;
    EXPECT_NEAR(json.at("max_reach_percent").get<double>(), 91.2, 0.05) << j.out;
    // kept (the default): counted, and said on stderr
    auto k = lodtest::run(lodtest::lodlab() + " info --json " + asset("bunny_holes.ply"));
    ASSERT_EQ(k.exit_code, 0) << k.err;
    nlohmann::json kept = nlohmann::json::parse(k.out);
    EXPECT_EQ(kept["filter"]["double_sided_triangles"], 69) << k.out;
    EXPECT_NE(k.err.find("bunny_holes.ply: warning: 69 triangles are the back of double-sided geometry"),
              std::string::npos)
        << k.err;
}

TEST(Cli, BuildExtractInfo) {
    std::string dir = lodtest::temp_dir();
    std::string seq = dir + "/cow.lodseq";
    auto b = lodtest::run(lodtest::lodlab() + " build " + asset("cow.off") + " -o " + seq +
                          " --methods all --blend pvlod=95,vollod=60,tclod=20,dclod=45"
                          " --fold-budget off"); // what is stored, not the budget (tested on its own), is checked here
    ASSERT_EQ(b.exit_code, 0) << b.err;
    auto i = lodtest::run(lodtest::lodlab() + " info " + seq);
    ASSERT_EQ(i.exit_code, 0) << i.err;
    for (const char* m : {"dclod", "tclod", "vollod", "pvlod", "fmlod", "melod", "fmslod", "qem", "blend("})
        EXPECT_NE(i.out.find(m), std::string::npos) << m;
    for (const char* m : {"pvlod", "qem", "blend"}) {
        auto e = lodtest::run(lodtest::lodlab() + " extract " + seq + " --method " + m + " --percent 90 -o " + dir +
                              "/e.off --json");
        ASSERT_EQ(e.exit_code, 0) << e.err;
        EXPECT_EQ(nlohmann::json::parse(e.out)["output_vertices"], 291) << e.out;
    }
    // extract at P equals simplify at P, through the files
    auto s = lodtest::run(lodtest::lodlab() + " simplify " + asset("cow.off") + " --method vollod --percent 75 -o " +
                          dir + "/s.obj");
    auto e = lodtest::run(lodtest::lodlab() + " extract " + seq + " --method vollod --percent 75 -o " + dir + "/x.obj");
    ASSERT_EQ(s.exit_code | e.exit_code, 0);
    Mesh a = read_mesh(dir + "/s.obj"), c = read_mesh(dir + "/x.obj");
    EXPECT_EQ(triangle_soup(a), triangle_soup(c));
    auto missing =
        lodtest::run(lodtest::lodlab() + " extract " + seq + " --method nosuch --percent 5 -o " + dir + "/n.obj");
    EXPECT_EQ(missing.exit_code, 1);
    EXPECT_FALSE(lodtest::file_exists(dir + "/n.obj"));
}

TEST(Cli, BuildStoresTheMeasuredErrorUnlessAskedNot) {
    // automatic LOD's measured error is made at build time and kept in the file
    std::string dir = lodtest::temp_dir();
    auto b = lodtest::run(lodtest::lodlab() + " build " + asset("cow.off") + " -o " + dir +
                          "/m.lodseq --methods pvlod,qem --json --fold-budget off");
    ASSERT_EQ(b.exit_code, 0) << b.err;
    const nlohmann::json built = nlohmann::json::parse(b.out); // kept: the loop reads into it
    for (const auto& m : built.at("methods"))
        EXPECT_GT(m.at("measured_levels").get<int>(), 0) << b.out;
    LodFile f = read_lodseq(dir + "/m.lodseq");
    ASSERT_EQ(f.sequences.size(), 2u);
    derive_level_errors(&f);
    for (const ProgressiveSequence& s : f.sequences) {
        ASSERT_TRUE(s.measured()) << s.method.name();
        EXPECT_EQ(s.measured_levels.back(), s.collapse_count());
        EXPECT_EQ(s.lod_max.size(), s.collapse_count()); // derived from the stored readings
        // the measured Hausdorff distance is below the accumulated estimate at the coarser levels
        size_t below = 0;
        for (size_t j = 0; j < s.measured_levels.size(); ++j)
            below += s.measured_max[j] < s.level_deviation(s.measured_levels[j]);
        EXPECT_GE(below, s.measured_levels.size() - 1) << s.method.name();
    }
    auto i = lodtest::run(lodtest::lodlab() + " info " + dir + "/m.lodseq");
    ASSERT_EQ(i.exit_code, 0) << i.err;
    EXPECT_NE(i.out.find("measured error of pvlod"), std::string::npos) << i.out;
    auto j = lodtest::run(lodtest::lodlab() + " info --json " + dir + "/m.lodseq");
    const nlohmann::json info = nlohmann::json::parse(j.out);
    for (const auto& m : info.at("methods")) {
        ASSERT_FALSE(m.at("measured").empty()) << j.out;
        EXPECT_TRUE(m["measured"][0].contains("level")) << j.out;
        // the normal deviation beside the distance, growing with the level
        const auto& last = m["measured"].back();
        ASSERT_TRUE(last.contains("normal_mean_degrees")) << j.out;
        EXPECT_GT(last["normal_mean_degrees"].get<double>(), m["measured"][0]["normal_mean_degrees"].get<double>());
        EXPECT_LE(last["normal_mean_degrees"].get<double>(), last["normal_max_degrees"].get<double>());
    }
    EXPECT_NE(i.out.find("normals max / mean (deg)"), std::string::npos) << i.out;
    auto none = lodtest::run(lodtest::lodlab() + " build " + asset("cow.off") + " -o " + dir +
                             "/n.lodseq --methods pvlod --measure-samples 0 --fold-budget off");
    ASSERT_EQ(none.exit_code, 0) << none.err;
    EXPECT_FALSE(read_lodseq(dir + "/n.lodseq").sequences[0].measured());
    // the same sequence otherwise
    EXPECT_EQ(read_lodseq(dir + "/n.lodseq").sequences[0].corners, f.sequences[0].corners);
}

TEST(Cli, BadInputExitsOneWithOneLineAndNoOutput) {
    std::string dir = lodtest::temp_dir();
    std::ofstream(dir + "/trunc.off") << "OFF\n10 10 0\n0 0 0\n";
    std::ofstream(dir + "/garbage.ply") << "ply\n\x01\x02\x03 nonsense";
    std::ofstream(dir + "/bad.lodseq") << "LODSEQ\r\nxxxxxxxxxxxxxxxxxxxxxxxxxx";
    for (const std::string& in : {dir + "/trunc.off", dir + "/garbage.ply", dir + "/missing.obj"}) {
        auto r = lodtest::run(lodtest::lodlab() + " simplify " + in + " -o " + dir + "/out.obj");
        EXPECT_EQ(r.exit_code, 1) << in;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_EQ(r.err.rfind(in, 0), 0u) << r.err;
        EXPECT_FALSE(lodtest::file_exists(dir + "/out.obj"));
    }
    auto r = lodtest::run(lodtest::lodlab() + " extract " + dir + "/bad.lodseq --percent 5 -o " + dir + "/out.obj");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("bad.lodseq"), std::string::npos);
    auto i = lodtest::run(lodtest::lodlab() + " info " + dir + "/bad.lodseq");
    EXPECT_EQ(i.exit_code, 1);
}

TEST(Cli, FoldBudgetReachesTheEngineAndMetroReadsIt) {
    // the same PVLOD run on the cow at 95 % with the budget off (the paper's reading), at 0.6 %,
    // at 0.6 % with no penalty, and as the command runs by default (1 %); metro's folded share
    // tells the first apart (4.6 % against under 1 %), the outputs the middle two
    std::string dir = lodtest::temp_dir();
    const char* settings[4] = {" --fold-budget off", " --fold-budget 0.6", " --fold-budget 0.6 --fold-penalty 0", ""};
    double folded[4];
    for (int budget = 0; budget < 4; ++budget) {
        std::string out = dir + "/f" + std::to_string(budget) + ".obj";
        auto s = lodtest::run(lodtest::lodlab() + " simplify " + asset("cow.off") + " -o " + out +
                              " --method pvlod --percent 95 --json" + settings[budget]);
        ASSERT_EQ(s.exit_code, 0) << s.err;
        EXPECT_EQ(nlohmann::json::parse(s.out).at("fold_budget_percent").get<double>(), budget == 0   ? 0.0
                                                                                        : budget == 3 ? 1.0
                                                                                                      : 0.6)
            << s.out;
        auto m =
            lodtest::run(lodtest::lodlab() + " metro " + asset("cow.off") + " " + out + " --samples 100000 --json");
        ASSERT_EQ(m.exit_code, 0) << m.err;
        folded[budget] = nlohmann::json::parse(m.out).at("folded_area").get<double>();
    }
    EXPECT_GT(folded[0], 0.03);
    EXPECT_LT(folded[1], 0.01);
    EXPECT_LT(folded[2], 0.01);
    EXPECT_LT(folded[3], 0.015); // the default: the engine's estimate at most 1 %, Metro's reading near it
    EXPECT_NE(read_file(dir + "/f1.obj"), read_file(dir + "/f2.obj"));
    for (const char* bad : {" --fold-budget off --fold-penalty 4", " --fold-penalty -1", " --fold-budget -1",
                            " --fold-budget 101", " --fold-budget 1x", " --fold-budget on"})
        EXPECT_EQ(
            lodtest::run(lodtest::lodlab() + " simplify " + asset("cow.off") + " -o " + dir + "/x.obj" + bad).exit_code,
            2)
            << bad;
    // one fold test at a time: --refuse-folds alone takes the default budget's place, both given
    // is an error
    EXPECT_EQ(lodtest::run(lodtest::lodlab() + " simplify " + asset("cow.off") + " -o " + dir +
                           "/x.obj --fold-budget 1 --refuse-folds")
                  .exit_code,
              2);
    auto refuse = lodtest::run(lodtest::lodlab() + " simplify " + asset("cow.off") + " -o " + dir +
                               "/x.obj --refuse-folds --json");
    ASSERT_EQ(refuse.exit_code, 0) << refuse.err;
    EXPECT_EQ(nlohmann::json::parse(refuse.out).at("fold_budget_percent").get<double>(), 0.0);
}

TEST(Cli, UsageErrorsExitTwo) {
    EXPECT_EQ(lodtest::run(lodtest::lodlab()).exit_code, 2);
    EXPECT_EQ(lodtest::run(lodtest::lodlab() + " simplify " + asset("cow.off")).exit_code, 2);
    EXPECT_EQ(
        lodtest::run(lodtest::lodlab() + " simplify " + asset("cow.off") + " -o /tmp/x.obj --method nosuch").exit_code,
        2);
    EXPECT_EQ(lodtest::run(lodtest::lodlab() + " simplify " + asset("cow.off") + " -o /tmp/x.xyz").exit_code, 2);
    EXPECT_EQ(
        lodtest::run(lodtest::lodlab() + " simplify " + asset("cow.off") + " -o /tmp/x.obj --percent 120").exit_code,
        2);
}

TEST(Cli, MenuDialogueFromAPipe) {
    // The paper's Fig. 17 session: combine choices 1-4 with weights 95, 60, 20, 45, 90 %.
    std::string dir = lodtest::temp_dir();
    auto r = lodtest::run(lodtest::lodlab() + " menu " + asset("cow.off") + " -o " + dir + "/m.obj",
                          "6\n4\n1 2 3 4\n1\n95\n60\n20\n45\n90\n");
    ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
    for (const char* line :
         {"choice 1 is 0.431818", "choice 2 is 0.272727", "choice 3 is 0.0909091", "choice 4 is 0.204545",
          "Simplification started!", "Total vertices used : 2903", "Simplified 90% which is 2612 vertices."})
        EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
    EXPECT_EQ(read_mesh(dir + "/m.obj").vertex_count(), 291u);
    auto fast = lodtest::run(lodtest::lodlab() + " menu " + asset("cow.off"), "5\n50\n");
    EXPECT_EQ(fast.exit_code, 0) << fast.err;
    EXPECT_NE(fast.out.find("Simplified 50% which is 1451 vertices."), std::string::npos) << fast.out;
    auto cut = lodtest::run(lodtest::lodlab() + " menu " + asset("cow.off"), "6\n");
    EXPECT_EQ(cut.exit_code, 2);
    auto bad = lodtest::run(lodtest::lodlab() + " menu " + asset("cow.off"), "9\n");
    EXPECT_EQ(bad.exit_code, 2);
}

TEST(Cli, BuildIsByteIdenticalWhateverTheThreadCount) {
    // each method is built by one thread from start to end
    using namespace lodtest;
    std::string dir = temp_dir();
    std::string files[3];
    unsigned threads[3] = {1, 2, 4};
    for (int k = 0; k < 3; ++k) {
        files[k] = dir + "/t" + std::to_string(threads[k]) + ".lodseq";
        CommandResult r = run(lodlab() + " build " + asset("bunny_holes.ply") +
                              " --methods dclod,qem,pvlod-theta,fastest --blend pvlod=95,vollod=60,tclod=20,dclod=45" +
                              " --threads " + std::to_string(threads[k]) + " -o " + files[k]);
        ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    std::string first = read_file(files[0]);
    EXPECT_EQ(read_lodseq(files[0]).sequences.size(), 5u);
    EXPECT_EQ(read_file(files[1]), first);
    EXPECT_EQ(read_file(files[2]), first);
}

TEST(MetroCli, JsonKeysAndErrors) {
    std::string dir = temp_dir();
    std::string simplified = dir + "/cow90.obj";
    ASSERT_EQ(run(lodlab() + " simplify " + asset("cow.off") + " -o " + simplified + " --percent 90").exit_code, 0);
    CommandResult r = run(lodlab() + " metro " + asset("cow.off") + " " + simplified + " --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    nlohmann::json json = nlohmann::json::parse(r.out);
    for (const char* key : {"mean", "max", "rms", "diagonal", "forward", "backward", "samples", "folded_area"})
        EXPECT_TRUE(json.contains(key)) << key;
    Mesh cow = read_mesh(asset("cow.off"));
    Mesh out = read_mesh(simplified);
    MetroResult expect = metro(cow, out);
    // the command prints the library's figure (to 9 significant digits)
    EXPECT_NEAR(json.at("mean").get<double>(), expect.mean, 1e-8 * expect.mean) << r.out;
    // 90 % of the cow's vertices removed: a small error, but not zero
    EXPECT_GT(expect.mean, 1e-4 * expect.diagonal);
    EXPECT_LT(expect.mean, 1e-2 * expect.diagonal);

    r = run(lodlab() + " metro " + asset("cow.off") + " " + dir + "/missing.obj");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("missing.obj"), std::string::npos);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
}

#ifdef LODLAB_HAVE_BENCH
TEST(BenchCli, SweepWritesCsvAndPeerTable) {
    std::string dir = temp_dir();
    CommandResult r =
        run(lodlab() + " bench --mesh " + asset("cow.off") +
            " --percents 50,90 --no-speed --no-scale --no-figure --no-sampling --no-folds --no-schedule --no-lod "
            "--no-attributes --no-gltfpack --no-reading --no-transitions --out " +
            dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::string csv = read_file(dir + "/sweep.csv");
    std::vector<std::string> lines;
    std::stringstream ss(csv);
    for (std::string line; std::getline(ss, line);)
        lines.push_back(line);
    // header + 2 percentages x (8 methods + meshopt) + the 4 other readings at 50, 80, 90, 95 %
    ASSERT_EQ(lines.size(), 1u + 2 * 9 + 4 * 4);
    for (const char* m : {"dclod", "tclod", "vollod", "pvlod", "fmlod", "melod", "fmslod", "qem", "meshopt"})
        EXPECT_NE(csv.find(std::string(",") + m + ",90.0,"), std::string::npos) << m;
    // each row: the same level as `lodlab simplify`, a positive error below 1 % of the diagonal
    for (size_t i = 1; i < lines.size(); ++i) {
        std::vector<std::string> f;
        std::stringstream ls(lines[i]);
        for (std::string x; std::getline(ls, x, ',');)
            f.push_back(x);
        ASSERT_EQ(f.size(), 14u) << lines[i];
        double percent = std::stod(f[2]), faces = std::stod(f[4]), mean_rel = std::stod(f[10]);
        double folded = std::stod(f[13]);
        EXPECT_GE(folded, 0.0);
        EXPECT_LE(folded, 1.0);
        if (percent != 50 && percent != 90) continue; // a reading's extra levels
        // 50 %: 1451 interior collapses, 2 triangles each, from 5804; 90 %: the paper's 580
        double expect = percent == 90 ? 580 : 5804 - 2 * 1451;
        if (f[1] != "meshopt")
            EXPECT_EQ(faces, expect) << lines[i];
        else
            EXPECT_LE(faces, expect) << lines[i];
        EXPECT_GT(mean_rel, 0) << lines[i];
        EXPECT_LT(mean_rel, 0.01) << lines[i];
    }
    EXPECT_TRUE(file_exists(dir + "/peer_table.md"));
    EXPECT_NE(read_file(dir + "/peer_table.md").find("| cow | 90 | qem | 580 |"), std::string::npos);
    // the readings table and Kendall's tau against Fig. 10's order, for every reading
    std::string readings = read_file(dir + "/readings.md");
    for (const char* reading : {"| cow | defaults |", "| cow | dclod-printed |", "| cow | tclod-printed |",
                                "| cow | pvlod-theta |", "| cow | pvlod-corner |"})
        EXPECT_NE(readings.find(reading), std::string::npos) << reading;
}
#endif

// docs/attributes.md, costs: --attributes reaches the engine (the spider's level changes, the bare
// cow's does not), a bad value is a usage error, and metro reports the appearance deviation.
TEST(Cli, AttributeTermReachesTheEngineAndMetroMeasuresAppearance) {
    std::string dir = lodtest::temp_dir();
    const std::string lodlab = lodtest::lodlab();
    auto simplify = [&](const std::string& in, const std::string& args, const std::string& out) {
        auto r = lodtest::run(lodlab + " simplify " + asset(in) + " --percent 60 " + args + " -o " + dir + "/" + out);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        std::ifstream f(dir + "/" + out, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(f), {});
    };
    EXPECT_NE(simplify("spider.obj", "", "a.obj"), simplify("spider.obj", "--attributes none", "b.obj"));
    EXPECT_EQ(simplify("spider.obj", "--attributes none", "c.obj"),
              simplify("spider.obj", "--normal-weight 0 --uv-weight 0", "c.obj"));
    EXPECT_EQ(simplify("cow.off", "--attributes all --normal-weight 5", "d.off"),
              simplify("cow.off", "--attributes none", "d.off"));
    EXPECT_EQ(
        lodtest::run(lodlab + " simplify " + asset("cow.off") + " --attributes colour -o " + dir + "/e.off").exit_code,
        2);
    auto m = lodtest::run(lodlab + " metro " + asset("spider.obj") + " " + dir + "/a.obj --json --samples 20000");
    ASSERT_EQ(m.exit_code, 0) << m.err;
    nlohmann::json j = nlohmann::json::parse(m.out);
    const nlohmann::json& a = j["appearance"];
    EXPECT_TRUE(a["shading_normals"].get<bool>());
    EXPECT_GT(a["samples"].get<int>(), 0);
    EXPECT_GT(a["normal_mean_degrees"].get<double>(), 0.0);
    EXPECT_LE(a["normal_mean_degrees"].get<double>(), a["normal_max_degrees"].get<double>());
    EXPECT_GT(a["uv_samples"].get<int>(), 0);
    EXPECT_LE(a["uv_mean"].get<double>(), a["uv_max"].get<double>());
}

// docs/attributes.md: the Khronos glTF-Validator (npm gltf-validator, installed by
// scripts/bootstrap.sh) finds neither an error nor a warning in any glTF lodlab writes: the
// textured spider simplified to .glb and .gltf, the bare cow, a .glb simplified again (by the
// default and by QEM, whose levels hold the attribute quadric's values), and a level extracted
// from a .lodseq. Without the validator the test fails and says why.
TEST(Gltf, KhronosValidatorFindsNoIssueInWhatLodlabWrites) {
    const std::string npm = LODLAB_NPM_DIR;
    ASSERT_TRUE(lodtest::file_exists(npm + "/node_modules/gltf-validator/package.json"))
        << "gltf-validator is not installed in " << npm
        << " (scripts/bootstrap.sh test installs it from npm; was the npm registry reachable?)";
    std::string dir = lodtest::temp_dir();
    const std::string lodlab = lodtest::lodlab();
    std::vector<std::string> outputs;
    auto make = [&](const std::string& command, const std::string& out) {
        auto r = lodtest::run(command);
        ASSERT_EQ(r.exit_code, 0) << command << ": " << r.err;
        outputs.push_back(out);
    };
    make(lodlab + " simplify " + asset("spider.obj") + " --percent 50 -o " + dir + "/spider.glb", dir + "/spider.glb");
    make(lodlab + " simplify " + asset("spider.obj") + " --percent 75 -o " + dir + "/spider.gltf",
         dir + "/spider.gltf");
    make(lodlab + " simplify " + asset("cow.off") + " --percent 90 -o " + dir + "/cow.glb", dir + "/cow.glb");
    make(lodlab + " simplify " + dir + "/spider.glb --percent 30 -o " + dir + "/again.glb", dir + "/again.glb");
    // the scene kept whole with QEM's fitted normals and texture coordinates in fresh accessors
    make(lodlab + " simplify " + dir + "/spider.glb --method qem --percent 40 -o " + dir + "/qem.glb",
         dir + "/qem.glb");
    make(lodlab + " build " + asset("spider.obj") + " --methods pvlod -o " + dir + "/s.lodseq", dir + "/spider.glb");
    outputs.pop_back();
    make(lodlab + " extract " + dir + "/s.lodseq --percent 60 -o " + dir + "/level.gltf", dir + "/level.gltf");
    std::string command =
        "NODE_PATH=" + npm + "/node_modules node " + std::string(LODLAB_SCRIPTS) + "/validate-gltf.js";
    for (const std::string& o : outputs)
        command += " " + o;
    auto r = lodtest::run(command);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::istringstream lines(r.out);
    std::string line;
    size_t validated = 0;
    while (std::getline(lines, line)) {
        nlohmann::json j = nlohmann::json::parse(line);
        EXPECT_EQ(j["errors"].get<int>(), 0) << line;
        EXPECT_EQ(j["warnings"].get<int>(), 0) << line;
        ++validated;
    }
    EXPECT_EQ(validated, outputs.size()) << r.out;
}

// docs/measures.md, the default measure: without --method, a mesh with attributes gets QEM with
// the attribute quadric, bare geometry VolLOD, and the choice is the named method's output.
TEST(Cli, DefaultMethodFollowsWhatTheMeshHolds) {
    std::string dir = lodtest::temp_dir();
    const std::string lodlab = lodtest::lodlab();
    auto method_of = [&](const std::string& in, const std::string& args, const std::string& out) {
        auto r =
            lodtest::run(lodlab + " simplify " + asset(in) + " --percent 60 --json " + args + " -o " + dir + "/" + out);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return r.exit_code == 0 ? nlohmann::json::parse(r.out)["method"].get<std::string>() : std::string();
    };
    EXPECT_EQ(method_of("spider.obj", "", "a.obj"), "qem");
    std::string first = read_file(dir + "/a.obj");
    EXPECT_EQ(method_of("spider.obj", "--method qem", "a.obj"), "qem");
    EXPECT_EQ(read_file(dir + "/a.obj"), first);
    EXPECT_EQ(method_of("spider.obj", "--geometry-only", "c.obj"), "vollod");
    EXPECT_EQ(method_of("cow.off", "", "d.off"), "vollod");
    EXPECT_EQ(method_of("spider.obj", "--method pvlod", "e.obj"), "pvlod");
}

TEST(Cli, AShortStopSaysWhenTheFoldCheckRefusedTheRest) {
    // the spider's legs fold long before 100 faces: with the default budget the run stops short
    // and says that the budget refused the last collapses, and what goes further; with the budget
    // off it reaches the target, and a stop that no fold check caused names none
    std::string dir = lodtest::temp_dir();
    const std::string lodlab = lodtest::lodlab();
    auto run = [&](const std::string& in, const std::string& args) {
        auto r = lodtest::run(lodlab + " simplify " + asset(in) + " --json " + args + " -o " + dir + "/out.obj");
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return r;
    };
    auto faces = [](const lodtest::CommandResult& r) {
        return nlohmann::json::parse(r.out)["output_faces"].get<int>();
    };
    auto budget = run("spider.obj", "--faces 100");
    EXPECT_GT(faces(budget), 110);
    EXPECT_NE(budget.err.find("no legal collapse left"), std::string::npos) << budget.err;
    EXPECT_NE(budget.err.find("the fold budget (1 % of the area folded) refused the last"), std::string::npos)
        << budget.err;
    EXPECT_NE(budget.err.find("--fold-budget off goes further"), std::string::npos) << budget.err;
    auto strict = run("spider.obj", "--faces 100 --refuse-folds");
    EXPECT_NE(strict.err.find("--refuse-folds refused the last"), std::string::npos) << strict.err;
    auto off = run("spider.obj", "--faces 100 --fold-budget off");
    EXPECT_EQ(faces(off), 100);
    EXPECT_EQ(off.err.find("no legal collapse left"), std::string::npos) << off.err;
    auto floor = run("cow.off", "--faces 2 --fold-budget off"); // stops at its reach, no fold check
    EXPECT_NE(floor.err.find("no legal collapse left"), std::string::npos) << floor.err;
    EXPECT_EQ(floor.err.find("refused"), std::string::npos) << floor.err;
}
