// lodview headless capture (docs/viewer.md), run in CI through EGL surfaceless / llvmpipe.
#include "test_util.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <unistd.h>

#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

namespace {

struct Picture {
    int w = 0, h = 0;
    std::vector<unsigned char> rgb;
    bool ok() const { return w > 0; }
    // object pixels: anything that is not the background colour
    std::vector<bool> mask() const {
        std::vector<bool> m(size_t(w) * h);
        const unsigned char* bg = &rgb[0];
        for (size_t i = 0; i < m.size(); ++i)
            m[i] =
                std::abs(rgb[3 * i] - bg[0]) + std::abs(rgb[3 * i + 1] - bg[1]) + std::abs(rgb[3 * i + 2] - bg[2]) > 12;
        return m;
    }
};

Picture load(const std::string& path) {
    Picture p;
    int n;
    unsigned char* data = stbi_load(path.c_str(), &p.w, &p.h, &n, 3);
    if (!data) return Picture();
    p.rgb.assign(data, data + size_t(p.w) * p.h * 3);
    stbi_image_free(data);
    return p;
}

double iou(const Picture& a, const Picture& b) {
    auto ma = a.mask(), mb = b.mask();
    size_t inter = 0, uni = 0;
    for (size_t i = 0; i < ma.size(); ++i) {
        inter += ma[i] && mb[i];
        uni += ma[i] || mb[i];
    }
    return uni ? double(inter) / double(uni) : 0.0;
}

double coverage(const Picture& p) {
    auto m = p.mask();
    return double(std::count(m.begin(), m.end(), true)) / double(m.size());
}

std::string lodview() { return LODVIEW_BINARY; }

lodtest::CommandResult capture(const std::string& dir, const std::string& name, const std::string& args) {
    return lodtest::run(lodview() + " --headless --mesh " + lodtest::asset("cow.off") + " --size 320x240 --out " + dir +
                        "/" + name + ".png " + args);
}

// JSON through a parser, its keys in the order written (a parse error fails the test).
using Json = nlohmann::ordered_json;
Json parse(const std::string& text) { return Json::parse(text); }
Json read_json(const std::string& path) { return Json::parse(lod::read_file(path)); }

// Every value of `key` anywhere in the document, in document order.
void collect(const Json& j, const std::string& key, std::vector<Json>* out) {
    if (j.is_object()) {
        for (auto it = j.begin(); it != j.end(); ++it) {
            if (it.key() == key) out->push_back(it.value());
            collect(it.value(), key, out);
        }
    } else if (j.is_array()) {
        for (const Json& e : j)
            collect(e, key, out);
    }
}
std::vector<Json> values_of(const Json& j, const std::string& key) {
    std::vector<Json> out;
    collect(j, key, &out);
    return out;
}

// A top-level number of a JSON object (-1 when it is missing).
double json_number(const std::string& json, const std::string& key) {
    Json j = parse(json);
    return j.contains(key) && j[key].is_number() ? j[key].get<double>() : -1.0;
}

/// A headless cow field (320x240, 2 frames) with `args`; its JSON.
std::string cow_field(const std::string& args) {
    auto r = lodtest::run(lodview() + " --headless --mesh " + lodtest::asset("cow.off") +
                          " --scene field --frames 2 --size 320x240 --json " + args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out;
}

} // namespace

TEST(Viewer, CaptureWritesPictureAndSidecar) {
    std::string dir = lodtest::temp_dir();
    auto r = capture(dir, "full", "--method pvlod --percent 0 --view angled-right");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Picture p = load(dir + "/full.png");
    ASSERT_TRUE(p.ok());
    EXPECT_EQ(p.w, 320);
    EXPECT_EQ(p.h, 240);
    double c = coverage(p);
    EXPECT_GT(c, 0.08) << c;
    EXPECT_LT(c, 0.8) << c;
    Json j = read_json(dir + "/full.json");
    for (const char* key : {"mesh", "blend", "error", "camera"})
        EXPECT_TRUE(j.contains(key)) << key << " in " << j;
    EXPECT_EQ(j["method"], "pvlod");
    EXPECT_EQ(j["level"], 0);
    EXPECT_EQ(j["faces"], 5804);
    EXPECT_EQ(j["view"], "angled-right");
}

TEST(Viewer, SilhouetteSurvivesModerateSimplification) {
    std::string dir = lodtest::temp_dir();
    ASSERT_EQ(capture(dir, "p0", "--method pvlod --percent 0").exit_code, 0);
    ASSERT_EQ(capture(dir, "p50", "--method pvlod --percent 50").exit_code, 0);
    ASSERT_EQ(capture(dir, "p99", "--method pvlod --percent 99").exit_code, 0);
    Picture full = load(dir + "/p0.png"), half = load(dir + "/p50.png"), coarse = load(dir + "/p99.png");
    double i50 = iou(full, half), i99 = iou(full, coarse);
    EXPECT_GE(i50, 0.9) << i50;
    EXPECT_LT(i99, i50) << i99 << " vs " << i50;
}

TEST(Viewer, ViewsDiffer) {
    std::string dir = lodtest::temp_dir();
    const char* views[] = {"angled-right", "right", "left", "angled-left"};
    std::vector<Picture> pics;
    for (const char* v : views) {
        ASSERT_EQ(capture(dir, v, std::string("--view ") + v).exit_code, 0);
        pics.push_back(load(dir + "/" + v + ".png"));
    }
    for (size_t i = 0; i < pics.size(); ++i)
        for (size_t j = i + 1; j < pics.size(); ++j)
            EXPECT_NE(pics[i].rgb, pics[j].rgb) << views[i] << " vs " << views[j];
}

TEST(Viewer, CompareGridLayout) {
    std::string dir = lodtest::temp_dir();
    auto r =
        lodtest::run(lodview() + " --headless --mesh " + lodtest::asset("cow.off") +
                     " --compare dclod,pvlod,qem --views all --percent 95 --size 160x120 --out " + dir + "/grid.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Picture g = load(dir + "/grid.png");
    EXPECT_EQ(g.w, 4 * 160); // four views
    EXPECT_EQ(g.h, 4 * 120); // original + three methods
    std::vector<Json> methods = values_of(read_json(dir + "/grid.json"), "method");
    EXPECT_NE(std::find(methods.begin(), methods.end(), Json("qem")), methods.end());
}

TEST(Viewer, FieldSceneAutoLodIsCoarserFarAway) {
    auto on = lodtest::run(lodview() + " --headless --mesh " + lodtest::asset("cow.off") +
                           " --scene field --grid 6 --auto-lod on --frames 3 --size 320x240 --json");
    auto off = lodtest::run(lodview() + " --headless --mesh " + lodtest::asset("cow.off") +
                            " --scene field --grid 6 --auto-lod off --frames 3 --size 320x240 --json");
    ASSERT_EQ(on.exit_code, 0) << on.err;
    ASSERT_EQ(off.exit_code, 0) << off.err;
    auto number = json_number;
    EXPECT_LT(number(on.out, "triangles_drawn"), number(off.out, "triangles_drawn"));
    auto bands =
        lodtest::run(lodview() + " --headless --mesh " + lodtest::asset("cow.off") +
                     " --scene field --grid 6 --auto-lod off --bands 0,60,90 --frames 2 --size 320x240 --json");
    ASSERT_EQ(bands.exit_code, 0) << bands.err;
    EXPECT_LT(number(bands.out, "triangles_drawn"), number(off.out, "triangles_drawn"));
    // levels per instance, row by row: the far rows are at least as coarse as the near ones
    std::vector<long> levels = parse(on.out).at("levels").get<std::vector<long>>();
    ASSERT_EQ(levels.size(), 36u);
    for (int row = 1; row < 6; ++row)
        EXPECT_GE(levels[size_t(row * 6 + 2)], levels[size_t((row - 1) * 6 + 2)]);
    EXPECT_GT(levels[35], levels[2]);
}

TEST(Viewer, BadInputExitsOne) {
    std::string dir = lodtest::temp_dir();
    std::ofstream(dir + "/bad.off") << "OFF\n3 1 0\n0 0 0\n";
    auto r = lodtest::run(lodview() + " --headless --mesh " + dir + "/bad.off --out " + dir + "/x.png");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_FALSE(lodtest::file_exists(dir + "/x.png"));
    EXPECT_EQ(lodtest::run(lodview() + " --headless --out " + dir + "/x.png --view sideways").exit_code, 2);
}

// ===========================================================================================
// The real window, under Xvfb: bootstrap installs xvfb and xauth, so CI runs it.
// --screenshot-after writes the whole window (panel and labels included) and a JSON sidecar.
// ===========================================================================================

namespace {

bool have_xvfb() { return lodtest::run("command -v xvfb-run").exit_code == 0; }

// The window under Xvfb, `cwd` its working directory (where its screenshots and saved levels go).
lodtest::CommandResult window(const std::string& args, const std::string& png, const std::string& cwd = ".") {
    // -n from the pid: two tests started at once (ctest -j) do not race for the same display
    std::string server = std::to_string(100 + ::getpid() % 700);
    // a fresh config directory: the window's imgui.ini and recent files stay out of the user's
    std::string config = lodtest::temp_dir();
    return lodtest::run("cd " + cwd + " && XDG_CONFIG_HOME=" + config + " timeout 120 xvfb-run -a -n " + server +
                        " -s '-screen 0 1280x800x24' " + std::string(LODVIEW_BINARY) + " " + args +
                        " --screenshot-after 3 --out " + png);
}

} // namespace

TEST(Window, CompareViewportsShowTheChosenMethods) {
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir(), png = dir + "/compare.png";
    auto r = window(lodtest::asset("cow.off") + " --compare pvlod,dclod,qem,pvlod-theta,fastest --percent 90", png);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Picture p = load(png);
    ASSERT_TRUE(p.ok());
    EXPECT_EQ(p.w, 1280);
    EXPECT_EQ(p.h, 800);
    Json json = read_json(dir + "/compare.json");
    EXPECT_EQ(json["mode"], "compare");
    // viewport i shows method i of --compare (it used to show measure i whatever was chosen)
    const Json& viewports = json.at("viewports");
    ASSERT_EQ(viewports.size(), 5u) << json;
    const char* methods[] = {"pvlod", "dclod", "qem", "pvlod-theta", "fastest"};
    for (size_t i = 0; i < 5; ++i) {
        EXPECT_EQ(viewports[i]["method"], methods[i]) << json;
        EXPECT_EQ(viewports[i]["faces"], 580) << json; // every viewport at 90 %: the paper's 580 faces
    }
}

TEST(Window, TakesTheCommandLineOptions) {
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    auto r = window(lodtest::asset("cow.off") + " --method fastest --wireframe --classes --view right --percent 50",
                    dir + "/single.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json json = read_json(dir + "/single.json");
    EXPECT_EQ(json["mode"], "single");
    EXPECT_EQ(json["wireframe"], true);
    EXPECT_EQ(json["classes"], true);
    EXPECT_EQ(json["viewports"][0]["method"], "fastest");
    EXPECT_EQ(json["viewports"][0]["faces"], 2902); // 5804 - 2 x 1451
    // a blend given on the command line is built and becomes a method of its own, "blend 1"
    r = window(lodtest::asset("cow.off") + " --blend pvlod=95,vollod=60,tclod=20,dclod=45 --percent 90",
               dir + "/blend.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    json = read_json(dir + "/blend.json");
    EXPECT_EQ(json["viewports"][0]["label"], "blend 1") << json;
    EXPECT_EQ(json["viewports"][0]["method"].get<std::string>().rfind("blend(dclod=0.204545", 0), 0u) << json;
}

TEST(Window, FieldModeKeepsItsMessages) {
    // field mode used to overwrite the status line every frame with its
    // triangle count, so an error or "wrote screenshot" was never seen; it has its own line now
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    auto r = window(lodtest::asset("cow.off") + " --mode field", dir + "/field.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json json = read_json(dir + "/field.json");
    EXPECT_EQ(json["mode"], "field");
    EXPECT_EQ(json["status"].get<std::string>().rfind("opened ", 0), 0u) << json;
    // and a file that cannot be read says so, in any mode
    r = window(dir + "/missing.obj --mode field", dir + "/missing.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    json = read_json(dir + "/missing.json");
    EXPECT_NE(json["status"].get<std::string>().find("missing.obj: cannot open"), std::string::npos) << json;
}

TEST(Window, OpeningDoesNotBlockTheWindow) {
    // the full-resolution mesh is on screen at once and frames keep coming while
    // the eight sequences build in the background; the capture waits for them, then shows the
    // chosen method at its level
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    auto r = window(lodtest::asset("stanford_bunny.obj") + " --method vollod --percent 90", dir + "/open.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json json = read_json(dir + "/open.json");
    EXPECT_GE(json.at("frames_while_building").get<long long>(), 3) << json; // a blocking build draws none
    EXPECT_EQ(json["viewports"][0]["method"], "vollod") << json;
    EXPECT_NE(json["status"].get<std::string>().find("8 sequences, 8 built and measured in the background"),
              std::string::npos)
        << json;
    // 90 % of the bunny's 34,834 vertices removed: about 6,970 faces, not the full 69,451
    long long faces = json["viewports"][0].at("faces").get<long long>();
    EXPECT_GT(faces, 6000) << json;
    EXPECT_LT(faces, 8000) << json;
}

TEST(Window, EveryKeyPressCountsEvenWithinOneFrame) {
    // ImGui 1.86 compares key state once per frame, so a key pressed and released
    // within one frame was lost. The events go through the same queue as GLFW's callbacks: five
    // presses in one frame are five steps.
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    std::ofstream(dir + "/keys.txt") << "# all in the same frame\n"
                                        "1 key page_down tap\n1 key page_down tap\n1 key page_down tap\n"
                                        "1 key minus tap\n1 key minus tap\n";
    auto r = window(lodtest::asset("cow.off") + " --method pvlod --percent 50 --events " + dir + "/keys.txt",
                    dir + "/keys.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json json = read_json(dir + "/keys.json");
    // 50 % of 2903 is level 1451; three times 1 % (29 collapses) coarser, two collapses finer
    EXPECT_EQ(json["viewports"][0]["level"], 1536) << json;
    // End and Home: the ends of the sequence; shift+equal is '+', one collapse coarser
    std::ofstream(dir + "/ends.txt") << "1 key end tap\n2 key home tap\n2 key shift+equal tap\n";
    r = window(lodtest::asset("cow.off") + " --events " + dir + "/ends.txt", dir + "/ends.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    json = read_json(dir + "/ends.json");
    EXPECT_EQ(json["viewports"][0]["level"], 1) << json;
    // a bad script is refused before any window opens, in one line naming the file and line
    std::ofstream(dir + "/bad.txt") << "1 key page_down tap\n2 key hyper tap\n";
    r = window(lodtest::asset("cow.off") + " --events " + dir + "/bad.txt", dir + "/bad.png");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("bad.txt:2: unknown key 'hyper'"), std::string::npos) << r.err;
    EXPECT_FALSE(lodtest::file_exists(dir + "/bad.png"));
}

TEST(Window, FieldModeHasItsOwnControlsAndStats) {
    // the percentage, the wireframe and the stats act in field mode too
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    long long drawn[2] = {0, 0};
    const char* percents[2] = {"0", "90"};
    for (int k = 0; k < 2; ++k) {
        std::string png = dir + "/field" + percents[k] + ".png";
        auto r = window(lodtest::asset("cow.off") + " --mode field --auto-lod off --wireframe --percent " + percents[k],
                        png);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        Json json = read_json(dir + "/field" + percents[k] + ".json");
        drawn[k] = json.at("triangles_drawn").get<long long>();
        EXPECT_GT(json.at("covered_pixels").get<long long>(), 10000) << json;
        EXPECT_TRUE(json.contains("triangles_per_covered_pixel"));
        EXPECT_TRUE(json.contains("field_camera"));
        // the background builds measure each sequence's error for automatic LOD
        EXPECT_EQ(json["lod_error"], "measured") << json;
        EXPECT_EQ(json["measured"], true) << json;
    }
    // the cows in view (frustum culling drops the rest) at full resolution, then the same cows
    // all at 90 %: the slider reaches field mode
    EXPECT_EQ(drawn[0] % 5804, 0) << drawn[0];
    EXPECT_EQ(drawn[1] % 580, 0) << drawn[1];
    EXPECT_EQ(drawn[0] / 5804, drawn[1] / 580);
    EXPECT_GT(drawn[0] / 5804, 30);
}

TEST(Viewer, UpAxisTurnsAZUpScanUpright) {
    // --up z turns a +z-up scan upright. The bundled assets are all +y up, so the
    // scan is made here: the holed bunny turned so that its +y points along +z.
    std::string dir = lodtest::temp_dir();
    lod::Mesh bunny = lod::read_mesh(lodtest::asset("bunny_holes.ply"));
    for (size_t i = 0; i < bunny.vertex_count(); ++i) {
        float y = bunny.positions[3 * i + 1], z = bunny.positions[3 * i + 2];
        bunny.positions[3 * i + 1] = -z; // (x, y, z) -> (x, -z, y): +y becomes +z
        bunny.positions[3 * i + 2] = y;
    }
    lod::write_mesh(dir + "/zup.off", bunny);
    auto shot = [&](const std::string& mesh, const char* up, const std::string& png) {
        auto r = lodtest::run(lodview() + " --headless --mesh " + mesh + " --size 240x240 --view right --up " + up +
                              " --out " + png);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return load(png);
    };
    Picture original = shot(lodtest::asset("bunny_holes.ply"), "y", dir + "/original.png");
    Picture upright = shot(dir + "/zup.off", "z", dir + "/upright.png");
    Picture lying = shot(dir + "/zup.off", "y", dir + "/lying.png");
    ASSERT_TRUE(original.ok() && upright.ok() && lying.ok());
    EXPECT_GT(iou(original, upright), 0.97); // the same picture as the +y original
    EXPECT_LT(iou(original, lying), 0.8);    // without --up z it lies on its back
    EXPECT_EQ(lodtest::run(lodview() + " --headless --mesh " + lodtest::asset("bunny_holes.ply") + " --up x --out " +
                           dir + "/x.png")
                  .exit_code,
              2);
}

TEST(Viewer, FieldCullsWhatIsOffScreenAndNothingElse) {
    // instances outside the view frustum are neither replayed nor drawn; the picture
    // (its covered pixels) is the same
    auto field = [&](const char* cull) {
        return lodtest::run(lodview() + " --headless --mesh " + lodtest::asset("cow.off") +
                            " --scene field --auto-lod on --frames 2 --size 320x240 --json --cull " + cull);
    };
    auto on = field("on"), off = field("off");
    ASSERT_EQ(on.exit_code, 0) << on.err;
    ASSERT_EQ(off.exit_code, 0) << off.err;
    auto number = json_number;
    EXPECT_GT(number(on.out, "culled_instances"), 10) << on.out;
    EXPECT_EQ(number(off.out, "culled_instances"), 0) << off.out;
    EXPECT_LT(number(on.out, "triangles_drawn"), 0.8 * number(off.out, "triangles_drawn"));
    EXPECT_EQ(number(on.out, "covered_pixels"), number(off.out, "covered_pixels"));
    EXPECT_GT(number(on.out, "covered_pixels"), 1000);
}

TEST(Window, RemembersRecentFilesInItsConfigDirectory) {
    // a recent-files list, kept beside imgui.ini in $XDG_CONFIG_HOME/lodlab
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir(), config = lodtest::temp_dir();
    std::string run = "XDG_CONFIG_HOME=" + config + " timeout 120 xvfb-run -a -n " +
                      std::to_string(100 + ::getpid() % 700) + " -s '-screen 0 1280x800x24' " + lodview() + " ";
    for (const char* mesh : {"cow.off", "bunny_holes.ply", "cow.off"}) {
        auto r = lodtest::run(run + lodtest::asset(mesh) + " --screenshot-after 1 --out " + dir + "/r.png");
        ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    std::string recent = lod::read_file(config + "/lodlab/recent.txt");
    // newest first, each once, as absolute paths
    EXPECT_EQ(recent.find("cow.off"), recent.rfind("cow.off")) << recent;
    EXPECT_LT(recent.find("cow.off"), recent.find("bunny_holes.ply")) << recent;
    EXPECT_EQ(recent[0], '/') << recent;
}

TEST(Window, OpenThroughThePathBoxKeepsTheOldMeshOnAnError) {
    // Through the real input path: click the path box, select all, type, Enter.
    // A file that cannot be read shows its error and leaves the cow up; a good one replaces it.
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    auto script = [&](const std::string& name, const std::string& path) {
        // the path box of a panel at its first-use place (a fresh config directory per run)
        std::ofstream(dir + "/" + name) << "1 move 120 46\n2 button left press\n3 button left release\n"
                                           "4 key ctrl+a tap\n5 text "
                                        << path << "\n6 key enter tap\n";
        return dir + "/" + name;
    };
    auto r = window(lodtest::asset("cow.off") + " --percent 50 --events " + script("bad.txt", dir + "/missing.obj"),
                    dir + "/bad.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json json = read_json(dir + "/bad.json");
    EXPECT_NE(json["status"].get<std::string>().find("missing.obj: cannot open"), std::string::npos) << json;
    EXPECT_EQ(json["viewports"][0]["faces"], 2902) << json; // still the cow, at 50 %
    r = window(lodtest::asset("cow.off") + " --percent 50 --events " +
                   script("good.txt", lodtest::asset("bunny_holes.ply")),
               dir + "/good.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    json = read_json(dir + "/good.json");
    EXPECT_NE(json["status"].get<std::string>().find("opened " + lodtest::asset("bunny_holes.ply")), std::string::npos)
        << json;
    EXPECT_EQ(json["viewports"][0]["level"], 943) << json; // 50 % of its 1887 vertices
}

TEST(Viewer, FieldBudgetAndReferenceComparison) {
    // --budget caps the triangles of a frame; --reference compares the frame with
    // every instance at full resolution (identical frames: nothing differs)
    auto field = [](const std::string& args) { return cow_field("--reference " + args); };
    auto number = json_number;
    std::string full = field("--auto-lod off");
    EXPECT_EQ(number(full, "differing_pixels_fraction"), 0.0) << full;
    std::string budget = field("--auto-lod on --budget 30000");
    EXPECT_LE(number(budget, "triangles_drawn"), 30000) << budget;
    EXPECT_GT(number(budget, "triangles_drawn"), 20000) << budget; // the smallest tau that fits
    EXPECT_GT(number(budget, "tau_used"), 1.0) << budget;
    double differ = number(budget, "differing_pixels_fraction");
    EXPECT_GT(differ, 0.0) << budget;
    EXPECT_LT(differ, 1.0) << budget;
    std::string tau = field("--auto-lod on");
    EXPECT_GT(number(tau, "triangles_drawn"), number(budget, "triangles_drawn"));
    EXPECT_LT(number(tau, "differing_pixels_fraction"), differ);
}

TEST(Viewer, FieldMeasuredErrorSupersamplingAndDifferenceImage) {
    // the measured error lets automatic LOD draw fewer triangles than the estimate
    // at the same tau; --supersample compares filtered frames; --reference with --out writes
    // where the frames differ
    std::string dir = lodtest::temp_dir();
    auto field = [](const std::string& args) { return cow_field("--auto-lod on " + args); };
    auto number = json_number;
    std::string estimate = field("--lod-error estimate");
    std::string measured = field("--reference --out " + dir + "/m.png");
    std::string mean = field("--lod-error mean");
    EXPECT_EQ(parse(estimate)["measured"], false) << estimate;
    EXPECT_EQ(parse(measured)["measured"], true) << measured;
    EXPECT_EQ(parse(measured)["lod_error"], "measured") << measured;
    EXPECT_LT(number(measured, "triangles_drawn"), 0.8 * number(estimate, "triangles_drawn")) << measured << estimate;
    EXPECT_LT(number(mean, "triangles_drawn"), number(measured, "triangles_drawn")) << mean;
    Picture diff = load(dir + "/m.diff.png");
    ASSERT_TRUE(diff.ok());
    EXPECT_EQ(diff.w, 320);
    size_t red = 0; // the differing pixels, pure red
    for (size_t i = 0; i < diff.rgb.size(); i += 3)
        red += diff.rgb[i] == 255 && diff.rgb[i + 1] == 0 && diff.rgb[i + 2] == 0;
    double covered = number(measured, "covered_pixels"), fraction = number(measured, "differing_pixels_fraction");
    EXPECT_GT(fraction, 0.0);
    EXPECT_NEAR(double(red), fraction * covered, 0.02 * covered + 2) << measured;
    // supersampled: the same levels (chosen for the display's pixels), nearly the same coverage
    std::string ss = field("--supersample 3 --reference");
    EXPECT_EQ(number(ss, "supersample"), 3.0);
    EXPECT_EQ(number(ss, "triangles_drawn"), number(measured, "triangles_drawn")) << ss;
    EXPECT_NEAR(number(ss, "covered_pixels"), covered, 0.05 * covered) << ss;
    EXPECT_GE(number(ss, "differing_pixels_fraction"), 0.0);
    auto bad = lodtest::run(lodview() + " --headless --mesh " + lodtest::asset("cow.off") +
                            " --scene field --lod-error max --frames 1");
    EXPECT_EQ(bad.exit_code, 2) << bad.err;
}

TEST(Window, ClickingTheSliderChangesTheFaceCount) {
    // the percentage slider, clicked through the real input path, sets the level
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    // the "percent removed" slider of a panel at its first-use place, clicked near its right end
    std::ofstream(dir + "/slider.txt") << "1 move 250 139\n2 button left press\n3 button left release\n";
    auto r = window(lodtest::asset("cow.off") + " --events " + dir + "/slider.txt", dir + "/slider.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json json = read_json(dir + "/slider.json");
    double percent = json.at("percent").get<double>();
    EXPECT_GT(percent, 80) << json;
    EXPECT_LT(percent, 95) << json;
    EXPECT_LT(json["viewports"][0].at("faces").get<long long>(), 5804 / 4) << json;
}

TEST(Window, FieldUsesTheMeasuredErrorAndSaysWhenASequenceHasNone) {
    // a .lodseq built with the measured error drives the field by it; one built with
    // --measure-samples 0 falls back to the estimate (more triangles), and the sidecar says so
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    long long drawn[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
        std::string seq = dir + "/cow" + std::to_string(k) + ".lodseq";
        auto b = lodtest::run(lodtest::lodlab() + " build " + lodtest::asset("cow.off") + " --methods pvlod -o " + seq +
                              (k ? " --measure-samples 0" : ""));
        ASSERT_EQ(b.exit_code, 0) << b.err;
        std::string png = dir + "/f" + std::to_string(k) + ".png";
        auto r = window(seq + " --mode field", png);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        Json json = read_json(dir + "/f" + std::to_string(k) + ".json");
        EXPECT_EQ(json["measured"], k == 0) << json;
        drawn[k] = json.at("triangles_drawn").get<long long>();
    }
    EXPECT_GT(drawn[0], 0);
    EXPECT_GT(drawn[1], drawn[0] * 3 / 2) << drawn[0] << " " << drawn[1];
}

// ===========================================================================================
// The window as a user meets it: quitting, the title, the keys users bring, typing and clicks
// ===========================================================================================

TEST(Window, EventsNeedADisplay) {
    // a script drives a window: without a display it is refused, not run as a headless capture
    std::string dir = lodtest::temp_dir();
    std::ofstream(dir + "/keys.txt") << "1 key end tap\n";
    auto r = lodtest::run("env -u DISPLAY -u WAYLAND_DISPLAY " + lodview() + " " + lodtest::asset("cow.off") +
                          " --events " + dir + "/keys.txt --screenshot-after 3 --out " + dir + "/x.png");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("--events drives a window, and there is no display"), std::string::npos) << r.err;
    EXPECT_FALSE(lodtest::file_exists(dir + "/x.png"));
}

TEST(Window, EscapeClosesTheInnermostThingBeforeQuitting) {
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    // F1 opens the help; Esc closes it and the window stays (its capture is written)
    std::ofstream(dir + "/help.txt") << "1 key f1 tap\n";
    std::ofstream(dir + "/close.txt") << "1 key f1 tap\n3 key escape tap\n";
    std::ofstream(dir + "/quit.txt") << "1 key escape tap\n";
    auto r = window(lodtest::asset("cow.off") + " --events " + dir + "/help.txt", dir + "/help.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read_json(dir + "/help.json")["help"], true);
    r = window(lodtest::asset("cow.off") + " --events " + dir + "/close.txt", dir + "/close.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json json = read_json(dir + "/close.json");
    EXPECT_EQ(json["help"], false) << json;
    EXPECT_EQ(json["quit_confirm"], false) << json;
    // with nothing open and nothing building, Esc quits: no capture is ever written
    r = window(lodtest::asset("cow.off") + " --events " + dir + "/quit.txt", dir + "/quit.png");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_FALSE(lodtest::file_exists(dir + "/quit.png"));
}

TEST(Window, TitleNamesTheOpenFile) {
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    auto r = window(lodtest::asset("bunny_holes.ply"), dir + "/t.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read_json(dir + "/t.json")["title"], "lodview - bunny_holes.ply");
}

TEST(Window, ScreenshotAndSaveKeysWriteNumberedFiles) {
    // P: the 3D view as lodview_NNNN.png, never over an earlier one; S: the level on screen as
    // a mesh, named after the file, the method and its faces
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    std::ofstream(dir + "/keys.txt") << "1 key p tap\n2 key p tap\n3 key s tap\n";
    auto r = window(lodtest::asset("cow.off") + " --method pvlod --percent 90 --events " + dir + "/keys.txt",
                    dir + "/w.png", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* shot : {"/lodview_0001.png", "/lodview_0002.png"}) {
        Picture p = load(dir + shot);
        ASSERT_TRUE(p.ok()) << shot;
        EXPECT_EQ(p.w, 1280);
        EXPECT_GT(coverage(p), 0.02) << shot; // the cow is in it
    }
    lod::Mesh saved = lod::read_mesh(dir + "/cow_PVLOD_580_0001.obj");
    EXPECT_EQ(saved.triangle_count(), 580u);
    EXPECT_EQ(saved.vertex_count(), 291u); // the paper's 90 %: 2903 - 2612
    EXPECT_NE(read_json(dir + "/w.json")["status"].get<std::string>().find("wrote cow_PVLOD_580_0001.obj"),
              std::string::npos);
}

TEST(Window, OrthographicAndAnimateKeys) {
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    std::ofstream(dir + "/keys.txt") << "1 key o tap\n2 key a tap\n";
    auto r = window(lodtest::asset("cow.off") + " --percent 0 --events " + dir + "/keys.txt", dir + "/k.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json json = read_json(dir + "/k.json");
    EXPECT_EQ(json["orthographic"], true) << json;
    EXPECT_EQ(json["animate"], true) << json;
    EXPECT_GT(json.at("percent").get<double>(), 0.0) << json; // the animation has moved the level
    EXPECT_GT(json["viewports"][0].at("level").get<long long>(), 0) << json;
    // the orthographic picture is not the perspective one
    r = window(lodtest::asset("cow.off") + " --percent 0", dir + "/p.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::ofstream(dir + "/ortho.txt") << "1 key o tap\n";
    r = window(lodtest::asset("cow.off") + " --percent 0 --events " + dir + "/ortho.txt", dir + "/o.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(load(dir + "/p.png").rgb, load(dir + "/o.png").rgb);
}

TEST(Window, AQuickPlusKeepsItsShift) {
    // Shift released in the frame that '=' is pressed: the press still meant '+'
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    std::ofstream(dir + "/plus.txt") << "1 key shift press\n2 key equal press\n2 key shift release\n"
                                        "2 key equal release\n";
    auto r = window(lodtest::asset("cow.off") + " --percent 0 --events " + dir + "/plus.txt", dir + "/plus.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read_json(dir + "/plus.json")["viewports"][0]["level"], 1);
}

TEST(Window, TypingTakesAFrameNotAFramePerKey) {
    // each typed letter is a key press, a character and a key release, as a keyboard sends
    // them, all in one frame; the path is in the box and opened within a few frames
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    std::string path = lodtest::asset("bunny_holes.ply");
    std::ofstream script(dir + "/type.txt");
    script << "1 move 120 46\n2 button left press\n3 button left release\n4 key ctrl+a tap\n";
    size_t letters = 0;
    for (char c : path) {
        bool letter = std::isalpha((unsigned char)c);
        if (letter) script << "6 key " << char(std::tolower((unsigned char)c)) << " press\n";
        script << "6 char " << c << "\n";
        if (letter) script << "6 key " << char(std::tolower((unsigned char)c)) << " release\n";
        letters += letter;
    }
    script << "7 key enter tap\n";
    script.close();
    ASSERT_GT(letters, 20u);
    auto r = window(lodtest::asset("cow.off") + " --events " + dir + "/type.txt", dir + "/type.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json json = read_json(dir + "/type.json");
    EXPECT_NE(json["status"].get<std::string>().find("opened " + path), std::string::npos) << json;
    // one frame per transition of the same key would take at least one frame per letter
    EXPECT_LE(json.at("frames_scripted").get<long long>(), 12) << json;
}

TEST(Window, AClickFollowedByAMoveLandsWhereItWasMade) {
    // the percentage slider clicked, and the cursor moved away within the same frame
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    std::ofstream(dir + "/click.txt") << "1 move 250 139\n2 button left press\n2 move 900 700\n"
                                         "3 button left release\n";
    auto r = window(lodtest::asset("cow.off") + " --events " + dir + "/click.txt", dir + "/click.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    double percent = read_json(dir + "/click.json").at("percent").get<double>();
    EXPECT_GT(percent, 80);
    EXPECT_LT(percent, 95);
}

TEST(Window, FieldHistogramCountsOnlyTheInstancesInView) {
    // under a triangle budget the instances outside the view are neither drawn nor, here,
    // counted as full resolution
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    auto r = window(lodtest::asset("cow.off") + " --mode field --budget 100000", dir + "/h.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json json = read_json(dir + "/h.json");
    long long culled = json.at("culled_instances").get<long long>();
    EXPECT_GT(culled, 10) << json;
    double counted = 0;
    for (const Json& bin : json.at("level_histogram"))
        counted += bin.get<double>();
    EXPECT_EQ(counted, double(100 - culled)) << json;
}

TEST(Window, ReadingAFileKeepsTheWindowDrawing) {
    // the file is read on a thread of its own: frames keep coming while it is read, and the
    // model arrives; a file that cannot be read says so and leaves the window up
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    auto r = window(lodtest::asset("stanford_bunny.obj") + " --percent 50", dir + "/read.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json json = read_json(dir + "/read.json");
    EXPECT_GE(json.at("frames_while_reading").get<long long>(), 1) << json;
    EXPECT_EQ(json["title"], "lodview - stanford_bunny.obj") << json;
    EXPECT_EQ(json["viewports"][0]["level"], 34834 / 2) << json; // 50 % of the bunny's vertices
    r = window(dir + "/missing.obj", dir + "/missing.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    json = read_json(dir + "/missing.json");
    EXPECT_NE(json["status"].get<std::string>().find("missing.obj: cannot open"), std::string::npos) << json;
}

namespace {

// The 3D view's centre in window pixels, from a capture's sidecar ("view": x, y, width, height).
std::array<int, 2> view_centre(const Json& json) {
    const Json& v = json.at("view");
    return {v[0].get<int>() + v[2].get<int>() / 2, v[1].get<int>() + v[3].get<int>() / 2};
}

// A left drag from (x0, y) to (x1, y) in `steps` moves, one event a frame from `frame` on.
std::string drag(int frame, int x0, int x1, int y, int steps) {
    std::string s = std::to_string(frame) + " move " + std::to_string(x0) + " " + std::to_string(y) + "\n" +
                    std::to_string(frame + 1) + " button left press\n";
    for (int i = 1; i <= steps; ++i)
        s += std::to_string(frame + 1 + i) + " move " + std::to_string(x0 + (x1 - x0) * i / steps) + " " +
             std::to_string(y) + "\n";
    return s + std::to_string(frame + 2 + steps) + " button left release\n";
}

} // namespace

TEST(Window, TrackballRollsWhereTheTurntableStaysLevel) {
    // the same drag along the top of the view: the turntable only yaws (its right axis stays
    // level), Shoemake's arcball near its rim also rolls the view
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    auto r = window(lodtest::asset("cow.off") + " --percent 0", dir + "/plain.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::array<int, 2> c = view_centre(read_json(dir + "/plain.json"));
    std::string moves = drag(3, c[0] - 150, c[0] + 150, 40, 6);
    std::ofstream(dir + "/turntable.txt") << moves;
    std::ofstream(dir + "/trackball.txt") << "1 key t tap\n" << moves;
    r = window(lodtest::asset("cow.off") + " --percent 0 --events " + dir + "/turntable.txt", dir + "/turn.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json turn = read_json(dir + "/turn.json").at("camera");
    r = window(lodtest::asset("cow.off") + " --percent 0 --events " + dir + "/trackball.txt", dir + "/ball.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json ball = read_json(dir + "/ball.json").at("camera");
    EXPECT_EQ(turn["trackball"], false);
    EXPECT_EQ(ball["trackball"], true);
    EXPECT_NE(turn.at("yaw").get<double>(), 40.0) << turn; // the drag reached the turntable
    EXPECT_LT(std::abs(turn["right"][1].get<double>()), 1e-6) << turn;
    EXPECT_GT(std::abs(ball["right"][1].get<double>()), 0.05) << ball;
    // both kept the distance to the target
    EXPECT_NEAR(ball.at("distance").get<double>(), turn.at("distance").get<double>(), 1e-6);
}

TEST(Window, DoubleClickSetsThePivotOnTheSurface) {
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    auto r = window(lodtest::asset("cow.off") + " --percent 0", dir + "/plain.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json before = read_json(dir + "/plain.json");
    std::array<int, 2> c = view_centre(before);
    auto double_click = [](int x, int y) {
        return "1 move " + std::to_string(x) + " " + std::to_string(y) +
               "\n2 button left press\n3 button left release\n4 button left press\n5 button left release\n";
    };
    // at the view's centre: the cow's body. The pivot is the surface point on the line of sight
    // through the old target (the origin), between it and the eye.
    std::ofstream(dir + "/centre.txt") << double_click(c[0], c[1]);
    r = window(lodtest::asset("cow.off") + " --percent 0 --events " + dir + "/centre.txt", dir + "/centre.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json after = read_json(dir + "/centre.json");
    Json cam = after.at("camera"), cam0 = before.at("camera");
    glm::vec3 t(cam["target"][0].get<float>(), cam["target"][1].get<float>(), cam["target"][2].get<float>());
    glm::vec3 e0(cam0["eye"][0].get<float>(), cam0["eye"][1].get<float>(), cam0["eye"][2].get<float>());
    EXPECT_NE(after.at("status").get<std::string>().find("pivot at"), std::string::npos) << after;
    EXPECT_GT(glm::length(t), 0.01f) << after;
    EXPECT_LT(glm::length(t), 0.5f) << after; // on the model, normalised to a unit diagonal
    EXPECT_LT(glm::length(glm::cross(glm::normalize(t), glm::normalize(e0))), 0.01f) << after;
    EXPECT_GT(glm::dot(t, e0), 0.0f) << after; // the near side
    EXPECT_NEAR(cam.at("distance").get<double>(), cam0.at("distance").get<double>(), 1e-6);
    // on the background (the view's top right corner): no pivot, the camera stays
    const Json& v = before.at("view");
    std::ofstream(dir + "/empty.txt") << double_click(v[0].get<int>() + v[2].get<int>() - 10, 10);
    r = window(lodtest::asset("cow.off") + " --percent 0 --events " + dir + "/empty.txt", dir + "/empty.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json missed = read_json(dir + "/empty.json");
    EXPECT_NE(missed.at("status").get<std::string>().find("no surface"), std::string::npos) << missed;
    EXPECT_EQ(missed["camera"]["target"], cam0["target"]);
}

namespace {

// Pixels whose colour is within `tolerance` of `rgb` on every channel.
size_t pixels_near(const Picture& p, int r, int g, int b, int tolerance) {
    size_t n = 0;
    for (size_t i = 0; i + 2 < p.rgb.size(); i += 3)
        n += std::abs(p.rgb[i] - r) <= tolerance && std::abs(p.rgb[i + 1] - g) <= tolerance &&
             std::abs(p.rgb[i + 2] - b) <= tolerance;
    return n;
}

// Pixels where one channel leads the other two by `margin`: 0 red, 2 blue.
size_t dominant(const Picture& p, int channel, int margin) {
    size_t n = 0;
    for (size_t i = 0; i + 2 < p.rgb.size(); i += 3) {
        int c = p.rgb[i + size_t(channel)], a = p.rgb[i + size_t((channel + 1) % 3)],
            b = p.rgb[i + size_t((channel + 2) % 3)];
        n += c > a + margin && c > b + margin;
    }
    return n;
}

} // namespace

TEST(Window, ErrorMapColoursByTheDistanceToTheOriginal) {
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    std::ofstream(dir + "/e.txt") << "1 key e tap\n";
    // full resolution: no deviation anywhere, the whole model blue
    auto r = window(lodtest::asset("cow.off") + " --percent 0 --events " + dir + "/e.txt", dir + "/full.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json full = read_json(dir + "/full.json");
    EXPECT_EQ(full["error_map"], true);
    EXPECT_EQ(full["viewports"][0].at("max_deviation").get<double>(), 0.0) << full;
    Picture blue = load(dir + "/full.png");
    EXPECT_GT(dominant(blue, 2, 60), 5000u);
    EXPECT_LT(dominant(blue, 0, 60), 200u); // the panel's few red-ish pixels at most
    // 95 % removed: a deviation, never above Metro's maximum (lodlab metro's figure for the
    // same level), and the model mostly past yellow
    r = window(lodtest::asset("cow.off") + " --percent 95 --method pvlod --events " + dir + "/e.txt",
               dir + "/coarse.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json coarse = read_json(dir + "/coarse.json");
    double worst = coarse["viewports"][0].at("max_deviation").get<double>();
    EXPECT_GT(worst, 0.001) << coarse;
    EXPECT_LT(worst, 0.2) << coarse;
    Picture hot = load(dir + "/coarse.png");
    EXPECT_GT(dominant(hot, 0, 60), dominant(blue, 0, 60) + 2000);
}

TEST(Window, OriginalOverlayDrawsTheFullResolutionEdges) {
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    std::ofstream(dir + "/v.txt") << "1 key v tap\n";
    auto r = window(lodtest::asset("cow.off") + " --percent 90", dir + "/plain.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = window(lodtest::asset("cow.off") + " --percent 90 --events " + dir + "/v.txt", dir + "/over.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read_json(dir + "/over.json")["overlay"], true);
    // the overlay's flat colour (shaders/mesh.frag mode 2: written as is) on many pixels
    size_t plain = pixels_near(load(dir + "/plain.png"), 89, 191, 255, 12);
    size_t over = pixels_near(load(dir + "/over.png"), 89, 191, 255, 12);
    EXPECT_GT(over, plain + 2000) << plain << " " << over;
}
