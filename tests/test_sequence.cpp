// Progressive sequence layout, replay and the .lodseq format (SPEC §5), and the CLI.
#include "parallel.h"
#include "sequence.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <stdexcept>

using namespace lod;
using lodtest::asset;

namespace {

struct Built {
    Mesh mesh;
    ProgressiveSequence seq;
};

Built build(const std::string& name, const MethodDescriptor& m) {
    Built b;
    b.mesh = read_mesh(asset(name));
    SimplifyOptions o;
    o.method = m;
    b.seq = build_sequence(b.mesh, o);
    return b;
}

// Same triangles (as position triples), whatever the vertex numbering.
std::vector<std::array<float, 9>> triangle_soup(const Mesh& m) {
    std::vector<std::array<float, 9>> soup;
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        std::array<std::array<float, 3>, 3> c;
        for (int k = 0; k < 3; ++k)
            for (int j = 0; j < 3; ++j)
                c[k][j] = m.positions[3 * m.indices[3 * t + k] + j];
        // rotate so the smallest corner comes first (keeps orientation)
        int s = 0;
        for (int k = 1; k < 3; ++k)
            if (c[k] < c[s]) s = k;
        std::array<float, 9> f;
        for (int k = 0; k < 3; ++k)
            for (int j = 0; j < 3; ++j)
                f[3 * k + j] = c[(s + k) % 3][j];
        soup.push_back(f);
    }
    std::sort(soup.begin(), soup.end());
    return soup;
}

} // namespace

TEST(Sequence, LayoutIsPrefixAndLevelsAreConsistent) {
    Built b = build("cow.off", MethodDescriptor::single(Measure::DCLOD));
    const ProgressiveSequence& s = b.seq;
    Replayer r(b.mesh, s);
    for (size_t k = 0; k <= s.collapse_count(); k += 97) {
        r.set_level(k);
        uint32_t nv = r.vertex_count(), nt = r.triangle_count();
        for (size_t i = 0; i < 3 * size_t(nt); ++i)
            ASSERT_LT(r.indices()[i], nv) << "level " << k;
        for (size_t t = 0; t < nt; ++t) {
            const uint32_t* c = &r.indices()[3 * t];
            ASSERT_TRUE(c[0] != c[1] && c[1] != c[2] && c[0] != c[2]) << "level " << k;
        }
    }
}

TEST(Sequence, ExtractEqualsSimplifyForEveryMethod) {
    Mesh cow = read_mesh(asset("cow.off"));
    for (int k = 0; k < kMeasureCount; ++k) {
        MethodDescriptor m = MethodDescriptor::single(Measure(k));
        SimplifyOptions o;
        o.method = m;
        ProgressiveSequence full = build_sequence(cow, o);
        for (double percent : {30.0, 90.0}) {
            SimplifyOptions part = o;
            part.max_collapses = size_t(percent * cow.vertex_count() / 100);
            ProgressiveSequence direct = build_sequence(cow, simplify(cow, part), m);
            Mesh a = extract_level(cow, direct, direct.collapse_count());
            Mesh b = extract_level(cow, full, full.level_for_percent(percent));
            EXPECT_EQ(triangle_soup(a), triangle_soup(b)) << measure_info(Measure(k)).name << " " << percent;
        }
    }
}

TEST(Sequence, ReplayPathDoesNotMatter) {
    for (Measure k : {Measure::PVLOD, Measure::QEM}) {
        Built b = build("bunny_holes.ply", MethodDescriptor::single(k));
        const ProgressiveSequence& s = b.seq;
        Replayer walk(b.mesh, s), direct(b.mesh, s);
        size_t l95 = s.level_for_percent(95), l30 = s.level_for_percent(30);
        EXPECT_EQ(walk.set_level(l95), l95);
        EXPECT_EQ(walk.set_level(l30), l95 - l30);
        direct.set_level(l30);
        EXPECT_EQ(walk.indices(), direct.indices());
        EXPECT_EQ(walk.positions(), direct.positions());
        // back to full resolution restores level 0 exactly
        walk.set_level(0);
        std::vector<float> p0;
        std::vector<uint32_t> i0;
        initial_buffers(b.mesh, s, &p0, &i0);
        EXPECT_EQ(walk.indices(), i0);
        EXPECT_EQ(walk.positions(), p0);
    }
}

TEST(Sequence, DirtyRangeCoversEveryChange) {
    Built b = build("cow.off", MethodDescriptor::single(Measure::TCLOD));
    Replayer r(b.mesh, b.seq);
    r.set_level(1000);
    std::vector<uint32_t> before = r.indices();
    r.clear_dirty();
    r.set_level(1100);
    for (size_t i = 0; i < before.size(); ++i)
        if (before[i] != r.indices()[i]) {
            ASSERT_GE(i, r.dirty_index_begin());
            ASSERT_LT(i, r.dirty_index_end());
        }
}

TEST(Sequence, LevelForPercentAndFaces) {
    Built b = build("cow.off", MethodDescriptor::single(Measure::DCLOD));
    EXPECT_EQ(b.seq.level_for_percent(90), 2612u);
    EXPECT_EQ(b.seq.level_for_percent(0), 0u);
    EXPECT_EQ(b.seq.level_for_percent(100), b.seq.collapse_count());
    size_t k = b.seq.level_for_faces(1000);
    EXPECT_LE(b.seq.level_triangle_count(k), 1000u);
    EXPECT_GT(b.seq.level_triangle_count(k - 1), 1000u);
    EXPECT_EQ(b.seq.level_for_faces(1000000), 0u);
}

TEST(LodSeq, RoundTripsAndRefusesDamage) {
    LodFile f;
    f.base = read_mesh(asset("spider.obj"), &f.filter);
    f.source_name = "spider.obj";
    for (Measure k : {Measure::DCLOD, Measure::QEM}) {
        SimplifyOptions o;
        o.method = MethodDescriptor::single(k);
        f.sequences.push_back(build_sequence(f.base, o));
    }
    std::string bytes = encode_lodseq(f);
    LodFile g = decode_lodseq(bytes, "x.lodseq");
    ASSERT_EQ(g.sequences.size(), 2u);
    EXPECT_EQ(g.base.indices, f.base.indices);
    EXPECT_EQ(g.filter.welded_vertex_count, f.filter.welded_vertex_count);
    for (size_t i = 0; i < 2; ++i) {
        EXPECT_EQ(g.sequences[i].method.name(), f.sequences[i].method.name());
        EXPECT_EQ(g.sequences[i].corners, f.sequences[i].corners);
        EXPECT_EQ(g.sequences[i].positions_after, f.sequences[i].positions_after);
        Mesh a = extract_level(f.base, f.sequences[i], 500), b = extract_level(g.base, g.sequences[i], 500);
        EXPECT_EQ(a.indices, b.indices);
        EXPECT_EQ(a.positions, b.positions);
    }
    auto refuses = [&](const std::string& damaged, const char* what) {
        try {
            decode_lodseq(damaged, "x.lodseq");
            ADD_FAILURE() << "accepted damaged file: " << what;
        } catch (const InputError& e) {
            EXPECT_EQ(std::string(e.what()).rfind("x.lodseq: ", 0), 0u);
        }
    };
    refuses("", "empty");
    refuses(bytes.substr(0, bytes.size() / 2), "truncated");
    refuses(bytes.substr(0, 30), "truncated header");
    for (size_t at : {size_t(9), size_t(40), bytes.size() / 3, bytes.size() - 20}) {
        std::string flipped = bytes;
        flipped[at] ^= 0x5a;
        refuses(flipped, "flipped byte");
    }
    std::string version = bytes;
    version[8] = 7; // neither 1 nor the current 2
    try {
        decode_lodseq(version, "x.lodseq");
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("version 7"), std::string::npos) << e.what();
    }
}

// ===========================================================================================
// The CLI, end to end
// ===========================================================================================

TEST(Cli, CowReferenceSummary) {
    std::string dir = lodtest::temp_dir();
    auto r =
        lodtest::run(lodtest::lodlab() + " simplify " + asset("cow.off") + " -o " + dir + "/cow90.obj --percent 90");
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
}

TEST(Cli, JsonAndBlend) {
    std::string dir = lodtest::temp_dir();
    auto r = lodtest::run(lodtest::lodlab() + " simplify " + asset("cow.off") + " -o " + dir +
                          "/b.ply --blend dclod=95,tclod=60,vollod=20,pvlod=45 --ratios auto --faces 1000 --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* key : {"\"method\"", "\"input_vertices\": 2903", "\"input_faces\": 5804", "\"removed_vertices\"",
                            "\"output_vertices\"", "\"output_faces\"", "\"seconds\""})
        EXPECT_NE(r.out.find(key), std::string::npos) << key << " in " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1);
    EXPECT_LE(read_mesh(dir + "/b.ply").triangle_count(), 1000u);
}

TEST(Cli, BuildExtractInfo) {
    std::string dir = lodtest::temp_dir();
    std::string seq = dir + "/cow.lodseq";
    auto b = lodtest::run(lodtest::lodlab() + " build " + asset("cow.off") + " -o " + seq +
                          " --methods all --blend pvlod=95,vollod=60,tclod=20,dclod=45");
    ASSERT_EQ(b.exit_code, 0) << b.err;
    auto i = lodtest::run(lodtest::lodlab() + " info " + seq);
    ASSERT_EQ(i.exit_code, 0) << i.err;
    for (const char* m : {"dclod", "tclod", "vollod", "pvlod", "fmlod", "melod", "fmslod", "qem", "blend("})
        EXPECT_NE(i.out.find(m), std::string::npos) << m;
    for (const char* m : {"pvlod", "qem", "blend"}) {
        auto e = lodtest::run(lodtest::lodlab() + " extract " + seq + " --method " + m + " --percent 90 -o " + dir +
                              "/e.off --json");
        ASSERT_EQ(e.exit_code, 0) << e.err;
        EXPECT_NE(e.out.find("\"output_vertices\": 291"), std::string::npos) << e.out;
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

TEST(Parallel, EveryIndexOnceAndTheLowestFailureRethrown) {
    for (unsigned threads : {1u, 2u, 5u}) {
        std::vector<std::atomic<int>> runs(37);
        parallel_for(runs.size(), threads, [&](size_t i) { ++runs[i]; });
        for (auto& r : runs)
            EXPECT_EQ(r.load(), 1) << threads;
        try {
            parallel_for(20, threads, [&](size_t i) {
                if (i == 3 || i == 11) throw std::runtime_error("job " + std::to_string(i));
            });
            ADD_FAILURE() << "no exception";
        } catch (const std::runtime_error& e) {
            // with one thread, job 3 stops the loop; with more, job 3 fails before or after 11
            // starts, and the lower index wins either way
            EXPECT_EQ(std::string(e.what()), "job 3") << threads;
        }
    }
}

TEST(Cli, BuildIsByteIdenticalWhateverTheThreadCount) {
    // issue 11 §3: each method is built by one thread from start to end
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
