// lodview's window (docs/viewer.md), started under Xvfb with --screenshot-after and driven by
// --events scripts: each defect a user met, and each habit users bring, with its test.
#include "viewer_test_util.h"

#include <cctype>
#include <fstream>

using namespace viewertest;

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
    // 50 % of its 2079 vertices (1887 and the copies its 69 back faces are kept on)
    EXPECT_EQ(json["viewports"][0]["level"], 1039) << json;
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

TEST(Window, MovingABlendWeightBuildsAndShowsTheBlend) {
    // the blend's sliders are live: opening the Blend section and clicking the DCLOD weight's
    // slider builds the blend it names and puts it on screen, with no button to press
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    // the section's header, then its first slider (DCLOD, 0-100) a little right of its middle
    std::ofstream(dir + "/blend.txt") << "1 move 100 116\n2 button left press\n3 button left release\n"
                                         "5 move 200 139\n6 button left press\n7 button left release\n";
    auto r = window(lodtest::asset("cow.off") + " --percent 90 --events " + dir + "/blend.txt", dir + "/blend.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json json = read_json(dir + "/blend.json");
    const Json& view = json["viewports"][0];
    EXPECT_EQ(view["label"], "blend 1") << json;
    // the other weights as they open (TCLOD 20, VolLOD 60, PVLOD 95), DCLOD where it was clicked
    const std::string method = view["method"].get<std::string>();
    EXPECT_EQ(method.rfind("blend(dclod=0.", 0), 0u) << method;
    EXPECT_NE(method.find("pvlod="), std::string::npos) << method;
    EXPECT_EQ(method.find("dclod=0.204545"), std::string::npos) << "the weight did not move: " << method;
    // "blend 1 built in T s", or, when the release moved the slider to other weights and back
    // (the scripted release can), "blend 1 (built earlier in this session)"; never "building"
    const std::string status = json["status"].get<std::string>();
    EXPECT_EQ(status.rfind("blend 1 ", 0), 0u) << status;
    EXPECT_LT(view.at("faces").get<long long>(), 5804 / 5) << json; // 90 % of the vertices removed
    // its measured error came after it, before the capture: the label reads "err", not "bound"
    EXPECT_EQ(view["measured"], true) << json;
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

TEST(Window, StatusKeepsTheReadersWarnings) {
    // bunny_holes has stray back faces: kept, and the status line says so once the builds end
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    auto r = window(lodtest::asset("bunny_holes.ply") + " --up z", dir + "/w.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json json = read_json(dir + "/w.json");
    EXPECT_NE(json.at("status").get<std::string>().find("warning: 69 triangles are the back of double-sided"),
              std::string::npos)
        << json;
}

TEST(Window, AGeomorphTakesMoreThanOneFrame) {
    // Zooming the field's camera out coarsens the instances. With geomorphs they are still on
    // their way three frames later (a scripted run's clock steps 1/60 s a frame; a transition
    // takes 250 ms), while with none they are there at once; 45 frames on, every morph is over
    // and the field draws just what it draws without them.
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    std::ofstream(dir + "/zoom.txt") << "1 move 1100 420\n2 scroll -5\n";
    std::ofstream(dir + "/wait.txt") << "1 move 1100 420\n2 scroll -5\n48 move 1101 420\n";
    auto field = [&](const std::string& transition, const std::string& script) {
        std::string png = dir + "/" + transition + "_" + script + ".png";
        auto r = window(lodtest::asset("cow.off") + " --mode field --transition " + transition + " --events " + dir +
                            "/" + script + ".txt",
                        png);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return read_json(png.substr(0, png.size() - 4) + ".json");
    };
    Json still =
        read_json((window(lodtest::asset("cow.off") + " --mode field", dir + "/still.png"), dir + "/still.json"));
    Json at_once = field("none", "zoom"), morphing = field("geomorph", "zoom"), settled = field("geomorph", "wait");
    EXPECT_EQ(at_once["transition"], "none");
    EXPECT_EQ(morphing["transition"], "geomorph");
    EXPECT_NE(at_once["level_histogram"], still["level_histogram"]) << "the zoom changes the levels";
    EXPECT_EQ(at_once["morphing_instances"], 0) << at_once;
    EXPECT_GE(morphing["morphing_instances"].get<long long>(), 5) << morphing;
    EXPECT_EQ(settled["morphing_instances"], 0) << settled;
    EXPECT_EQ(settled["triangles_drawn"], at_once["triangles_drawn"]) << settled;
}

// --normal-map in the window: the spider's map is baked and drawn, and the status says that
// its legs share one chart (docs/viewer.md, normal map); the cow has no texture coordinates to
// bake over, and says so.
TEST(Window, NormalMapIsBakedAndItsLimitsShown) {
    if (!have_xvfb()) GTEST_SKIP() << "xvfb-run missing (bootstrap installs it)";
    std::string dir = lodtest::temp_dir();
    auto r =
        window(lodtest::asset("spider.obj") + " --normal-map --normal-map-size 256 --percent 50", dir + "/spider.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json json = read_json(dir + "/spider.json");
    EXPECT_EQ(json["normal_map"], true) << json;
    EXPECT_NE(json.at("status").get<std::string>().find("under two charts"), std::string::npos) << json;
    r = window(lodtest::asset("cow.off") + " --normal-map", dir + "/cow.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    json = read_json(dir + "/cow.json");
    EXPECT_EQ(json["normal_map"], false) << json;
    EXPECT_NE(json.at("status").get<std::string>().find("no texture coordinates"), std::string::npos) << json;
}
