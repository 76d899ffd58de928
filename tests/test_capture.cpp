// lodview headless capture (docs/viewer.md): pictures, grids and the field scene, run in CI
// through EGL surfaceless / llvmpipe.
#include "gltf_test_util.h"
#include "viewer_test_util.h"

#include <fstream>

using namespace viewertest;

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

TEST(Viewer, DefaultMethodAndALodseqOpensOnWhatItHolds) {
    std::string dir = lodtest::temp_dir();
    // a mesh, no method named: the default measure
    ASSERT_EQ(capture(dir, "default", "--percent 50").exit_code, 0);
    EXPECT_EQ(read_json(dir + "/default.json")["method"], "vollod");
    // a mesh with normals and texture coordinates: QEM with the attribute quadric
    auto t = lodtest::run(lodview() + " --headless " + lodtest::asset("spider.obj") +
                          " --size 64x48 --percent 50 --out " + dir + "/spider.png");
    ASSERT_EQ(t.exit_code, 0) << t.err;
    EXPECT_EQ(read_json(dir + "/spider.json")["method"], "qem");
    // a .lodseq holding PVLOD alone opens on it, and on what is named when something is
    auto b = lodtest::run(lodtest::lodlab() + " build " + lodtest::asset("cow.off") + " --methods pvlod -o " + dir +
                          "/cow.lodseq --measure-samples 0");
    ASSERT_EQ(b.exit_code, 0) << b.err;
    for (const char* method : {"", "dclod"}) {
        auto r = lodtest::run(lodview() + " --headless " + dir + "/cow.lodseq --size 64x48 --percent 50 --out " + dir +
                              "/seq.png" + (*method ? std::string(" --method ") + method : ""));
        ASSERT_EQ(r.exit_code, 0) << r.err;
        EXPECT_EQ(read_json(dir + "/seq.json")["method"], *method ? method : "pvlod");
    }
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
    // appearance-aware selection keeps the levels whose shading would show finer
    std::string appearance = field("--lod-error appearance --smooth --normals base");
    EXPECT_EQ(parse(appearance)["lod_error"], "appearance") << appearance;
    EXPECT_GT(number(appearance, "triangles_drawn"), 1.5 * number(measured, "triangles_drawn")) << appearance;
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

// docs/viewer.md, a camera path and popping: along one fly-through, level changes at once pop;
// geomorphs and crossfades spread the same change over frames, so no frame pops as much; with the
// levels held at full resolution nothing pops and nothing differs.
TEST(Viewer, AFieldPathMeasuresPoppingAndGeomorphsCutIt) {
    auto path = [](const std::string& args) {
        return cow_field("--auto-lod on --reference --path 90 --grid 6 " + args);
    };
    auto number = json_number;
    std::string none = path("--transition none"), morph = path("--transition geomorph"),
                fade = path("--transition crossfade");
    Json a = parse(none), b = parse(morph);
    ASSERT_EQ(a["differing"].size(), 90u) << none;
    ASSERT_EQ(a["popping"].size(), 89u) << none; // from the second frame on
    EXPECT_EQ(a["transition"], "none");
    EXPECT_EQ(number(none, "morphing_instances_mean"), 0.0);
    EXPECT_GT(number(morph, "morphing_instances_mean"), 0.1) << morph;
    // the path changes levels, and they pop
    EXPECT_GT(number(none, "popping_max"), 0.001) << none;
    EXPECT_LT(number(morph, "popping_max"), 0.5 * number(none, "popping_max")) << morph;
    // a crossfade shifts the pixels from one level to the other a share a frame
    EXPECT_EQ(parse(fade)["transition"], "crossfade");
    EXPECT_GT(number(fade, "morphing_instances_mean"), 0.1) << fade;
    EXPECT_LT(number(fade, "popping_max"), 0.5 * number(none, "popping_max")) << fade;
    EXPECT_GT(number(none, "differing_mean"), 0.0);
    // the same path at full resolution: no level changes, no difference
    std::string full = cow_field("--auto-lod off --reference --path 20 --grid 6");
    EXPECT_EQ(number(full, "popping_max"), 0.0) << full;
    EXPECT_EQ(number(full, "differing_max"), 0.0) << full;
    // a transition needs automatic LOD
    auto bad = lodtest::run(lodview() + " --headless --mesh " + lodtest::asset("cow.off") +
                            " --scene field --auto-lod off --path 5 --transition geomorph");
    EXPECT_EQ(bad.exit_code, 2) << bad.err;
}

// docs/viewer.md, shading: the textured spider shows its textures and material colours, its UV
// checker shows the checker, and a bare mesh draws the same whatever the shading asks for.
TEST(Viewer, AppearanceDrawsTheFilesTexturesAndBareGeometryIsUnchanged) {
    std::string dir = lodtest::temp_dir();
    for (const char* shading : {"appearance", "plain", "uv"}) {
        auto r = lodtest::run(lodview() + " --headless --mesh " + lodtest::asset("spider.obj") +
                              " --size 320x240 --method pvlod --percent 50 --shading " + shading + " --out " + dir +
                              "/" + shading + ".png");
        ASSERT_EQ(r.exit_code, 0) << shading << ": " << r.err;
    }
    Picture look = load(dir + "/appearance.png"), plain = load(dir + "/plain.png"), uv = load(dir + "/uv.png");
    ASSERT_TRUE(look.ok() && plain.ok() && uv.ok());
    // the same silhouette: only the colours change
    EXPECT_GT(iou(look, plain), 0.95);
    // brown and yellow of the spider's textures against the plain grey (whose channels differ by
    // little); the checker's blue cells
    auto count = [](const Picture& p, auto pred) {
        size_t n = 0;
        for (size_t i = 0; i < size_t(p.w) * p.h; ++i)
            n += pred(int(p.rgb[3 * i]), int(p.rgb[3 * i + 1]), int(p.rgb[3 * i + 2]));
        return n;
    };
    auto warm = [](int r, int, int b) { return r - b > 40; };
    auto blue = [](int r, int, int b) { return b - r > 60; };
    size_t object = size_t(coverage(look) * look.w * look.h);
    std::printf("object %zu px: warm %zu (plain %zu), checker blue %zu\n", object, count(look, warm),
                count(plain, warm), count(uv, blue));
    EXPECT_GT(count(look, warm), object / 8) << object;
    EXPECT_LT(count(plain, warm), object / 50) << object;
    EXPECT_GT(count(uv, blue), object / 5) << object;
    Json j = read_json(dir + "/uv.json");
    EXPECT_EQ(j["faces"], 590);
    // the cow has no attributes: appearance is the plain drawing, pixel for pixel
    ASSERT_EQ(capture(dir, "cow_look", "--method pvlod --percent 50 --shading appearance").exit_code, 0);
    ASSERT_EQ(capture(dir, "cow_plain", "--method pvlod --percent 50 --shading plain").exit_code, 0);
    EXPECT_EQ(load(dir + "/cow_look.png").rgb, load(dir + "/cow_plain.png").rgb);
}

// docs/viewer.md, the appearance error: --reference-mesh draws the reference and the mesh with
// one camera in the reference's frame from the six axis views, and reports the RMSE of their
// pixels over the pixels either covers.
TEST(Viewer, AppearanceErrorAgainstAReferenceMesh) {
    std::string dir = lodtest::temp_dir();
    const std::string cow = lodtest::asset("cow.off");
    auto appearance = [&](const std::string& mesh, const std::string& args, const std::string& name) {
        auto r = lodtest::run(lodview() + " --headless '" + mesh + "' --reference-mesh '" + cow +
                              "' --size 96x96 --json --out " + dir + "/" + name + ".png " + args);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return r.exit_code == 0 ? parse(r.out) : Json::object();
    };
    // the cow against itself: nothing differs, in six views
    Json same = appearance(cow, "", "same");
    ASSERT_TRUE(same.contains("rmse")) << same;
    EXPECT_EQ(same["rmse"], 0.0);
    EXPECT_EQ(same["differing_pixels_fraction"], 0.0);
    EXPECT_EQ(same["faces"], 5804);
    ASSERT_EQ(same["views"].size(), 6u);
    EXPECT_EQ(same["views"][0]["view"], "+x");
    EXPECT_EQ(same["views"][5]["view"], "-z");
    for (const Json& v : same["views"])
        EXPECT_GT(v["covered_pixels"].get<long long>(), 300) << v;
    Picture grid = load(dir + "/same.png");
    EXPECT_EQ(grid.w, 6 * 96); // the views
    EXPECT_EQ(grid.h, 3 * 96); // the reference, the mesh, their difference
    EXPECT_TRUE(read_json(dir + "/same.json").contains("rmse"));
    // coarser levels differ more
    Json half = appearance(cow, "--method pvlod --percent 50", "half");
    Json coarse = appearance(cow, "--method pvlod --percent 95", "coarse");
    EXPECT_GT(half["rmse"].get<double>(), 0.0);
    EXPECT_GT(coarse["rmse"].get<double>(), half["rmse"].get<double>());
    EXPECT_LT(half["faces"].get<long long>(), 5804);
    // the frame is the reference's: the cow scaled by 1.25 about its centre is drawn larger,
    // where a frame of its own would draw it exactly as the cow
    lod::Mesh m = lod::read_mesh(cow);
    float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
    for (size_t i = 0; i < m.positions.size(); ++i) {
        lo[i % 3] = std::min(lo[i % 3], m.positions[i]);
        hi[i % 3] = std::max(hi[i % 3], m.positions[i]);
    }
    for (size_t i = 0; i < m.positions.size(); ++i) {
        float c = 0.5f * (lo[i % 3] + hi[i % 3]);
        m.positions[i] = c + 1.25f * (m.positions[i] - c);
    }
    lod::write_mesh(dir + "/larger.off", m);
    Json larger = appearance(dir + "/larger.off", "", "larger");
    EXPECT_GT(larger["silhouette_fraction"].get<double>(), 0.2) << larger;
    EXPECT_GT(larger["covered_pixels"].get<long long>(), same["covered_pixels"].get<long long>());
    // a bad reference is an error a user can act on
    auto bad = lodtest::run(lodview() + " --headless '" + cow + "' --reference-mesh '" + dir + "/none.off'");
    EXPECT_NE(bad.exit_code, 0);
}

// QEM on a textured mesh: the viewer's replay draws the values the attribute quadric set
// (docs/attributes.md), so its picture of a level is the picture of the same level written out.
TEST(Viewer, QemLevelsDrawTheAttributeQuadricsValues) {
    std::string dir = lodtest::temp_dir();
    const std::string spider = lodtest::asset("spider.obj");
    auto w = lodtest::run(lodtest::lodlab() + " simplify '" + spider + "' --method qem --percent 60 -o " + dir +
                          "/level.obj");
    ASSERT_EQ(w.exit_code, 0) << w.err;
    auto appearance = [&](const std::string& mesh, const std::string& args) {
        auto r = lodtest::run(lodview() + " --headless '" + mesh + "' --reference-mesh '" + spider +
                              "' --size 128x128 --json " + args);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return r.exit_code == 0 ? parse(r.out) : Json::object();
    };
    Json file = appearance(dir + "/level.obj", "");
    Json replay = appearance(spider, "--method qem --percent 60");
    ASSERT_TRUE(file.contains("rmse") && replay.contains("rmse"));
    EXPECT_EQ(file["faces"], replay["faces"]);
    double a = file["rmse"].get<double>(), b = replay["rmse"].get<double>();
    EXPECT_GT(a, 0.0);
    EXPECT_NEAR(b, a, 0.03 * a) << "the replay draws other values than the level holds";
}

// The spider as glTF, written by lodlab into `dir`, for its materials to be edited.
static Json spider_gltf(const std::string& dir) {
    auto w = lodtest::run(lodtest::lodlab() + " simplify " + lodtest::asset("spider.obj") + " --percent 0 -o " + dir +
                          "/spider.gltf");
    EXPECT_EQ(w.exit_code, 0) << w.err;
    return Json::parse(lod::read_file(dir + "/spider.gltf"));
}

// glTF alphaMode BLEND: the material is drawn over what is behind it with its alpha, and at
// alpha 1 as it would be opaque.
TEST(Viewer, AlphaBlendShowsWhatIsBehind) {
    std::string dir = lodtest::temp_dir();
    Json doc = spider_gltf(dir);
    ASSERT_TRUE(doc.contains("materials"));
    std::ofstream(dir + "/opaque.gltf") << doc.dump();
    for (Json& m : doc["materials"])
        m["alphaMode"] = "BLEND";
    std::ofstream(dir + "/blend1.gltf") << doc.dump(); // alpha 1: as opaque
    for (Json& m : doc["materials"])
        m["pbrMetallicRoughness"]["baseColorFactor"][3] = 0.4;
    std::ofstream(dir + "/blend.gltf") << doc.dump();
    const char* names[3] = {"opaque", "blend1", "blend"};
    Picture pictures[3];
    for (int k = 0; k < 3; ++k) {
        auto r = lodtest::run(lodview() + " --headless --mesh " + dir + "/" + names[k] +
                              ".gltf --size 160x120 --view angled-right --out " + dir + "/" + names[k] + ".png");
        ASSERT_EQ(r.exit_code, 0) << r.err;
        pictures[k] = load(dir + "/" + names[k] + ".png");
        ASSERT_TRUE(pictures[k].ok());
    }
    // how far each picture is from the background, over the pixels the opaque one covers
    auto mask = pictures[0].mask();
    const unsigned char* bg = &pictures[0].rgb[0];
    double contrast[3] = {0, 0, 0}, differs = 0;
    size_t covered = 0;
    for (size_t i = 0; i < mask.size(); ++i) {
        if (!mask[i]) continue;
        ++covered;
        for (int k = 0; k < 3; ++k)
            for (int c = 0; c < 3; ++c)
                contrast[k] += std::abs(int(pictures[k].rgb[3 * i + c]) - bg[c]);
        for (int c = 0; c < 3; ++c)
            differs += std::abs(int(pictures[1].rgb[3 * i + c]) - pictures[0].rgb[3 * i + c]);
    }
    ASSERT_GT(covered, 500u);
    EXPECT_LT(differs / double(3 * covered), 0.5); // BLEND at alpha 1 draws as opaque
    double ratio = contrast[2] / contrast[0];
    EXPECT_GT(ratio, 0.25); // drawn ...
    EXPECT_LT(ratio, 0.8);  // ... over the background, not instead of it
}

// glTF's alphaMode MASK (docs/attributes.md, materials): the fragments whose alpha (base colour
// factor times texture times vertex colour) is under the cutoff are not drawn; the same asset
// with its materials opaque covers the picture as before.
TEST(Viewer, AlphaMaskHidesWhatIsUnderTheCutoff) {
    std::string dir = lodtest::temp_dir();
    Json doc = spider_gltf(dir);
    ASSERT_TRUE(doc.contains("materials"));
    for (Json& m : doc["materials"])
        m["pbrMetallicRoughness"]["baseColorFactor"][3] = 0.2;
    std::ofstream(dir + "/opaque.gltf") << doc.dump(); // alpha ignored
    for (Json& m : doc["materials"]) {
        m["alphaMode"] = "MASK";
        m["alphaCutoff"] = 0.3;
    }
    std::ofstream(dir + "/masked.gltf") << doc.dump(); // 0.2 under 0.3 everywhere
    doc["materials"][0]["alphaCutoff"] = 0.1;
    std::ofstream(dir + "/one.gltf") << doc.dump(); // one material's 0.2 over its 0.1
    double covered[3];
    const char* names[3] = {"opaque", "masked", "one"};
    for (int k = 0; k < 3; ++k) {
        auto r = lodtest::run(lodview() + " --headless --mesh " + dir + "/" + names[k] +
                              ".gltf --size 160x120 --view angled-right --out " + dir + "/" + names[k] + ".png");
        ASSERT_EQ(r.exit_code, 0) << r.err;
        covered[k] = coverage(load(dir + "/" + names[k] + ".png"));
    }
    EXPECT_GT(covered[0], 0.05);
    EXPECT_LT(covered[1], 0.001);
    EXPECT_GT(covered[2], 0.001);
    EXPECT_LT(covered[2], covered[0]);
}

// Morph targets are drawn as their weights put them: a capture of write_morphing_scene at a
// time of its clip is the picture of the same scene written already morphed, silhouette and
// shading (the morphed normals) alike, from the glTF and from a .lodseq built from it.
TEST(Viewer, MorphTargetsDrawTheShapeTheirWeightsGive) {
    std::string dir = lodtest::temp_dir();
    lodtest::write_morphing_scene(dir + "/wave.glb");
    lodtest::write_morphing_scene(dir + "/posed.glb", 0.5);
    lodtest::write_morphing_scene(dir + "/rest.glb", 2);
    auto shot = [&](const std::string& file, const std::string& name, const std::string& args) {
        auto r = lodtest::run(lodview() + " --headless --mesh " + dir + "/" + file +
                              " --size 240x160 --view +z --out " + dir + "/" + name + ".png " + args);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return load(dir + "/" + name + ".png");
    };
    // the mean colour difference where both cover a pixel (1e9 where they hardly overlap)
    auto overlap_shade = [](const Picture& a, const Picture& b) {
        size_t both = 0;
        double diff = shade_difference(a, b, &both);
        return both > 1000 ? diff : 1e9;
    };
    Picture animated = shot("wave.glb", "animated", "--animation wave --time 0.5 --shading normals");
    Picture posed = shot("posed.glb", "posed", "--shading normals");
    Picture base = shot("wave.glb", "base", "--shading normals"); // a capture is at rest unless asked
    Picture rest = shot("wave.glb", "rest", "--animation rest --shading normals");
    Picture rest_file = shot("rest.glb", "rest_file", "--shading normals");
    ASSERT_TRUE(animated.ok() && posed.ok() && base.ok() && rest.ok() && rest_file.ok());
    EXPECT_GT(coverage(posed), 0.05);
    EXPECT_GT(iou(animated, posed), 0.98);
    EXPECT_LT(overlap_shade(animated, posed), 2.0);
    EXPECT_GT(iou(rest, rest_file), 0.98);
    EXPECT_LT(overlap_shade(rest, rest_file), 2.0);
    // the base shape is another picture: the stretched column and the bulge's normals
    EXPECT_GT(overlap_shade(base, posed), 8.0);
    // a .lodseq built from it finds its source beside it and morphs the same way
    auto built =
        lodtest::run("cd " + dir + " && " + lodtest::lodlab() + " build wave.glb -o wave.lodseq --methods vollod");
    ASSERT_EQ(built.exit_code, 0) << built.err;
    Picture from_lodseq = shot("wave.lodseq", "lodseq", "--animation wave --time 0.5 --shading normals");
    ASSERT_TRUE(from_lodseq.ok());
    EXPECT_GT(iou(from_lodseq, posed), 0.98);
    EXPECT_LT(overlap_shade(from_lodseq, posed), 2.0);
}

// A glTF's animation (docs/viewer.md, animation): a capture at --time draws the scene where the
// clip puts it, skinned and with its nodes moved: the same picture as the scene written already
// posed there (gltf_test_util.h, both framed by the same box), and not the mesh at rest.
TEST(Viewer, AnAnimationDrawsThePoseAtItsTime) {
    std::string dir = lodtest::temp_dir();
    lodtest::write_bending_scene(dir + "/bend.glb");
    lodtest::write_bending_scene(dir + "/posed.glb", 0.5);
    auto shot = [&](const std::string& file, const std::string& name, const std::string& args) {
        auto r = lodtest::run(lodview() + " --headless --mesh " + dir + "/" + file +
                              " --size 200x200 --view +z --out " + dir + "/" + name + ".png " + args);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return load(dir + "/" + name + ".png");
    };
    Picture animated = shot("bend.glb", "animated", "--animation bend --time 0.5");
    Picture posed = shot("posed.glb", "posed", "");
    Picture at_rest = shot("bend.glb", "rest", ""); // a capture is at rest unless asked
    Picture looped = shot("bend.glb", "looped", "--animation 0 --time 2.5");
    ASSERT_TRUE(animated.ok() && posed.ok() && at_rest.ok() && looped.ok());
    EXPECT_GT(coverage(posed), 0.05);
    EXPECT_GT(iou(animated, posed), 0.97);
    EXPECT_LT(iou(at_rest, posed), 0.9);
    EXPECT_EQ(animated.rgb, looped.rgb);
    // the same colours where both cover the pixel (flat shading of the same facets)
    size_t both = 0;
    const double diff = shade_difference(animated, posed, &both);
    ASSERT_GT(both, 1000u);
    EXPECT_LT(diff, 2.0);
    Json side = read_json(dir + "/animated.json");
    EXPECT_EQ(side["animation"], "bend");
    EXPECT_EQ(side["time"], 0.5);
    // a .lodseq built from it (the source named relative to where lodlab build ran) finds its
    // source beside it and poses the same way
    auto built =
        lodtest::run("cd " + dir + " && " + lodtest::lodlab() + " build bend.glb -o bend.lodseq --methods vollod");
    ASSERT_EQ(built.exit_code, 0) << built.err;
    Picture from_lodseq = shot("bend.lodseq", "lodseq", "--animation bend --time 0.5");
    ASSERT_TRUE(from_lodseq.ok());
    EXPECT_GT(iou(from_lodseq, posed), 0.97);
    // a clip the file does not have: a usage error naming the ones it has
    auto bad =
        lodtest::run(lodview() + " --headless --mesh " + dir + "/bend.glb --animation walk --out " + dir + "/bad.png");
    EXPECT_NE(bad.exit_code, 0);
    EXPECT_NE(bad.err.find("'bend'"), std::string::npos) << bad.err;
    auto still = lodtest::run(lodview() + " --headless --mesh " + dir + "/posed.glb --animation bend --out " + dir +
                              "/still.png");
    EXPECT_NE(still.exit_code, 0);
    EXPECT_NE(still.err.find("no skins or animations"), std::string::npos) << still.err;
}

// A rippled sheet, z = 0.02 sin(20 x) cos(16 y) over [0, 1]², with planar texture coordinates
// (x, y), its analytic normals and one untextured material.
static lod::Mesh rippled_sheet() {
    lod::Mesh sheet = lodtest::textured_height_field(64, 0.02, 20, 16);
    lod::Material plain;
    plain.name = "plain";
    sheet.materials.push_back(plain);
    return sheet;
}

// The baked normal map (docs/viewer.md, baked normal map): a rippled sheet with planar texture
// coordinates and its analytic normals, drawn at a coarse level. Its own normals, interpolated
// over the coarse facets, lose the ripples; the map gives every pixel the full-resolution normal
// at its texture coordinate, so the coarse level looks like the original. At full resolution the
// map draws what the file's normals draw. A mesh without texture coordinates is drawn with its
// own normals and a warning.
TEST(Viewer, NormalMapShadesACoarseLevelLikeFullResolution) {
    std::string dir = lodtest::temp_dir();
    const std::string file = dir + "/ripples.obj";
    lod::write_mesh(file, rippled_sheet());
    // the covered pixels that differ by more than 8/255 (the field's measure)
    auto differing = [&](const std::string& args, std::string* err = nullptr) {
        auto r = lodtest::run(lodview() + " --headless '" + file + "' --reference-mesh '" + file +
                              "' --views +z,-z --size 128x128 --json " + args);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        if (err) *err = r.err;
        return r.exit_code == 0 ? parse(r.out)["differing_pixels_fraction"].get<double>() : -1.0;
    };
    std::string err;
    const double full = differing("--normal-map", &err);
    EXPECT_EQ(err, "");
    EXPECT_LT(full, 0.005);
    // 125 triangles of 8,192
    const double own = differing("--method vollod --percent 97");
    const double mapped = differing("--method vollod --percent 97 --normal-map");
    EXPECT_GT(own, 0.1);
    EXPECT_LT(mapped, 0.02) << own;
    EXPECT_GE(mapped, 0.0);
    // QEM's levels, whose texture coordinates the attribute quadric places, use the same map
    const double qem_own = differing("--method qem --percent 97");
    const double qem_mapped = differing("--method qem --percent 97 --normal-map");
    EXPECT_GT(qem_own, 0.1);
    EXPECT_LT(qem_mapped, 0.02) << qem_own;
    EXPECT_GE(qem_mapped, 0.0);
    // mirrored charts (the sheet's right half reuses the left half's coordinates): the texels
    // both hold are left off the map, so those pixels keep the file's normals instead of the
    // other half's
    lod::Mesh mirrored = rippled_sheet();
    for (size_t w = 0; w < mirrored.wedges.count(); ++w)
        if (mirrored.wedges.uv[2 * w] > 0.5f) mirrored.wedges.uv[2 * w] = 1.0f - mirrored.wedges.uv[2 * w];
    const std::string mirrored_file = dir + "/mirrored.obj";
    lod::write_mesh(mirrored_file, mirrored);
    auto m = lodtest::run(lodview() + " --headless '" + mirrored_file + "' --reference-mesh '" + mirrored_file +
                          "' --views +z,-z --size 128x128 --json --normal-map");
    ASSERT_EQ(m.exit_code, 0) << m.err;
    EXPECT_LT(parse(m.out)["differing_pixels_fraction"].get<double>(), 0.005) << m.out;
    EXPECT_NE(m.err.find("under two charts"), std::string::npos) << m.err;
    // no texture coordinates: the mesh's own normals, and a warning
    auto bare = lodtest::run(lodview() + " --headless " + lodtest::asset("cow.off") +
                             " --normal-map --size 64x64 --out " + dir + "/cow.png");
    EXPECT_EQ(bare.exit_code, 0) << bare.err;
    EXPECT_NE(bare.err.find("no texture coordinates"), std::string::npos) << bare.err;
}

// lodlab bake-normals (docs/cli.md): the map as PNG, a texel the surface's normal at its texture
// coordinate; one file a material, with the overlap said; a mesh without texture coordinates is
// an error with no output.
TEST(Viewer, BakeNormalsWritesTheMapAsPng) {
    std::string dir = lodtest::temp_dir();
    const std::string file = dir + "/ripples.obj";
    lod::write_mesh(file, rippled_sheet());
    auto r = lodtest::run(lodtest::lodlab() + " bake-normals '" + file + "' -o " + dir + "/map.png --size 64");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    Picture map = load(dir + "/map.png");
    ASSERT_EQ(map.w, 64);
    ASSERT_EQ(map.h, 64);
    for (int y : {5, 32, 50})
        for (int x : {7, 32, 60}) {
            // row y holds v = (y + 0.5) / 64, as the sampler reads it
            const double u = (x + 0.5) / 64, v = (y + 0.5) / 64;
            const double zx = 0.4 * std::cos(20 * u) * std::cos(16 * v),
                         zy = -0.32 * std::sin(20 * u) * std::sin(16 * v);
            const double len = std::sqrt(zx * zx + zy * zy + 1);
            const double n[3] = {-zx / len, -zy / len, 1 / len};
            for (int k = 0; k < 3; ++k) // the sheet's facets interpolate the normal: within 0.03
                EXPECT_NEAR(map.rgb[3 * (size_t(y) * 64 + size_t(x)) + size_t(k)], (n[k] + 1) * 127.5, 0.03 * 127.5)
                    << x << " " << y << " " << k;
        }
    auto spider = lodtest::run(lodtest::lodlab() + " bake-normals " + lodtest::asset("spider.obj") + " -o " + dir +
                               "/spider.png --size 32 --json");
    ASSERT_EQ(spider.exit_code, 0) << spider.err;
    Json j = parse(spider.out);
    ASSERT_EQ(j["files"].size(), 4u) << j;
    for (const Json& f : j["files"])
        EXPECT_TRUE(load(f["path"].get<std::string>()).ok()) << f;
    EXPECT_GT(j["overlap"].get<double>(), 0.9);
    EXPECT_NE(spider.err.find("under two charts"), std::string::npos) << spider.err;
    auto cow =
        lodtest::run(lodtest::lodlab() + " bake-normals " + lodtest::asset("cow.off") + " -o " + dir + "/cow.png");
    EXPECT_NE(cow.exit_code, 0);
    EXPECT_NE(cow.err.find("cow.off: no texture coordinates"), std::string::npos) << cow.err;
    EXPECT_FALSE(lodtest::file_exists(dir + "/cow.png"));
    auto bad = lodtest::run(lodtest::lodlab() + " bake-normals '" + file + "' -o " + dir + "/map.jpg");
    EXPECT_NE(bad.exit_code, 0);
}
