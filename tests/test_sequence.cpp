// Progressive sequence layout, replay and the .lodseq format (docs/engine.md, the sequence), and the thread pool.
#include "lodlab/classify.h"
#include "lodlab/io.h"
#include "lodlab/level_error.h"
#include "lodlab/lodseq.h"
#include "lodlab/parallel.h"
#include "lodlab/sequence.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <stdexcept>

using namespace lod;
using lodtest::asset;
using lodtest::triangle_soup;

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
            part.max_collapses = size_t(percent * double(cow.vertex_count()) / 100);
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

// A geomorph's end (Hoppe 1996, section 4.2): level F with every vertex and wedge moved onto its
// ancestor at a coarser level C is level C, slot for slot, plus triangles of zero area; with
// attributes the wedges too, for a half-edge and a QEM sequence.
TEST(Sequence, AncestorsTurnAFineLevelIntoTheCoarseOne) {
    for (const char* name : {"cow.off", "spider.obj"})
        for (Measure m : {Measure::VolLOD, Measure::QEM}) {
            Built b = build(name, MethodDescriptor::single(m));
            const ProgressiveSequence& s = b.seq;
            ASSERT_EQ(s.has_wedges(), std::string(name) == "spider.obj");
            Replayer fine(b.mesh, s), coarse(b.mesh, s);
            const size_t n = s.collapse_count();
            size_t pairs = 0, vanished = 0;
            for (size_t f : {size_t(0), n / 7, n / 2, n - 5})
                for (size_t c : {f, f + 1, f + 13, (f + n) / 2, n}) {
                    if (c > n) continue;
                    fine.set_level(f);
                    coarse.set_level(c);
                    std::vector<uint32_t> va, wa;
                    level_ancestors(s, f, c, &va, &wa);
                    ASSERT_EQ(va.size(), s.level_vertex_count(f));
                    ASSERT_EQ(wa.size(), s.level_wedge_count(f));
                    for (uint32_t v = 0; v < va.size(); ++v) {
                        ASSERT_LT(va[v], s.level_vertex_count(c));
                        if (v < s.level_vertex_count(c)) {
                            ASSERT_EQ(va[v], v);
                        }
                    }
                    for (uint32_t w = 0; w < wa.size(); ++w) {
                        ASSERT_LT(wa[w], s.level_wedge_count(c));
                        // a wedge's ancestor is a wedge of the vertex's ancestor
                        uint32_t owner = uint32_t(std::upper_bound(s.wedge_offsets.begin(), s.wedge_offsets.end(), w) -
                                                  s.wedge_offsets.begin() - 1);
                        ASSERT_GE(wa[w], s.wedge_offsets[va[owner]]);
                        ASSERT_LT(wa[w], s.wedge_offsets[va[owner] + 1]);
                    }
                    for (size_t slot = 0; slot < fine.triangle_count(); ++slot) {
                        const uint32_t* a = &fine.indices()[3 * slot];
                        uint32_t x[3] = {va[a[0]], va[a[1]], va[a[2]]};
                        if (slot < coarse.triangle_count()) {
                            for (int k = 0; k < 3; ++k) {
                                ASSERT_EQ(x[k], coarse.indices()[3 * slot + k]) << name << " " << f << "->" << c;
                                if (s.has_wedges()) {
                                    ASSERT_EQ(wa[fine.wedge_indices()[3 * slot + k]],
                                              coarse.wedge_indices()[3 * slot + k]);
                                }
                            }
                        } else {
                            ASSERT_TRUE(x[0] == x[1] || x[1] == x[2] || x[0] == x[2]) << name << " slot " << slot;
                            ++vanished;
                        }
                    }
                    ++pairs;
                }
            EXPECT_GT(pairs, 15u);
            EXPECT_GT(vanished, 1000u); // the test has looked at collapsing triangles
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

// The count of back faces kept travels in an optional section of its own, present only when
// there are any: a mesh without them gives the bytes it gave before the section existed.
TEST(LodSeq, DoubleSidedCountRoundTripsInAnOptionalSection) {
    LodFile f;
    f.base = read_mesh(asset("bunny_holes.ply"), &f.filter); // 69 stray back faces, kept
    f.source_name = "bunny_holes.ply";
    SimplifyOptions o;
    o.method = MethodDescriptor::single(Measure::PVLOD);
    f.sequences.push_back(build_sequence(f.base, o));
    ASSERT_EQ(f.filter.double_sided_count, 69u);
    std::string bytes = encode_lodseq(f);
    EXPECT_NE(bytes.find("dbls"), std::string::npos);
    EXPECT_EQ(decode_lodseq(bytes, "x.lodseq").filter.double_sided_count, 69u);
    f.filter.double_sided_count = 0;
    EXPECT_EQ(encode_lodseq(f).find("dbls"), std::string::npos);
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
        // the corners, and the wedges they held, are not stored either: derived on load
        EXPECT_EQ(g.sequences[i].corner_offsets, f.sequences[i].corner_offsets);
        EXPECT_EQ(g.sequences[i].corners, f.sequences[i].corners);
        EXPECT_EQ(g.sequences[i].corner_wedges, f.sequences[i].corner_wedges);
        EXPECT_EQ(g.sequences[i].positions_after, f.sequences[i].positions_after);
        // QEM's positions before each collapse are not stored: derived on load, the same bits
        EXPECT_EQ(g.sequences[i].positions_before, f.sequences[i].positions_before);
        EXPECT_EQ(g.sequences[i].values_before, f.sequences[i].values_before);
        Mesh a = extract_level(f.base, f.sequences[i], 500), b = extract_level(g.base, g.sequences[i], 500);
        EXPECT_EQ(a.indices, b.indices);
        EXPECT_EQ(a.positions, b.positions);
        // the spider's UVs, normals and materials travel with the sequence
        ASSERT_TRUE(b.has_attributes());
        EXPECT_EQ(a.wedges.corner, b.wedges.corner);
        EXPECT_EQ(a.wedges.uv, b.wedges.uv);
        EXPECT_EQ(a.wedges.normal, b.wedges.normal);
        EXPECT_EQ(a.wedges.material, b.wedges.material);
        ASSERT_EQ(b.materials.size(), f.base.materials.size());
        EXPECT_EQ(b.materials[0].base_color_texture, f.base.materials[0].base_color_texture);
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
    version[8] = 10; // newer than this lodlab reads
    try {
        decode_lodseq(version, "x.lodseq");
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("version 10"), std::string::npos) << e.what();
    }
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

namespace {

// Every stored array of two sequences, bit for bit.
void expect_same_sequence(const ProgressiveSequence& a, const ProgressiveSequence& b) {
    EXPECT_EQ(a.method.name(), b.method.name());
    EXPECT_EQ(a.method.weights, b.method.weights);
    EXPECT_EQ(a.method.fastest, b.method.fastest);
    EXPECT_EQ(a.ratios, b.ratios);
    EXPECT_EQ(a.vertex_order, b.vertex_order);
    EXPECT_EQ(a.triangle_order, b.triangle_order);
    EXPECT_EQ(a.target, b.target);
    EXPECT_EQ(a.corner_offsets, b.corner_offsets);
    EXPECT_EQ(a.corners, b.corners);
    EXPECT_EQ(a.triangles_after, b.triangles_after);
    EXPECT_EQ(a.error, b.error);
    EXPECT_EQ(a.deviation, b.deviation);
    EXPECT_EQ(a.measured_levels, b.measured_levels);
    EXPECT_EQ(a.measured_max, b.measured_max);
    EXPECT_EQ(a.measured_mean, b.measured_mean);
    EXPECT_EQ(a.positions_before, b.positions_before);
    EXPECT_EQ(a.positions_after, b.positions_after);
    EXPECT_EQ(a.wedge_order, b.wedge_order);
    EXPECT_EQ(a.wedge_offsets, b.wedge_offsets);
    EXPECT_EQ(a.wedge_target, b.wedge_target);
    EXPECT_EQ(a.corner_wedges, b.corner_wedges);
    EXPECT_EQ(a.value_offsets, b.value_offsets);
    EXPECT_EQ(a.value_wedges, b.value_wedges);
    EXPECT_EQ(a.values_before, b.values_before);
    EXPECT_EQ(a.values_after, b.values_after);
}

std::string fixture(const std::string& name) { return std::string(LODLAB_TEST_DATA) + "/lodseq/" + name; }

} // namespace

TEST(LodSeq, ReadsVersion5FilesAsTheSequencesTheyHeld) {
    // Written by the last lodlab that wrote version 5 (one weight and ratio slot per measure):
    // `lodlab build bumpy_sphere.off --methods dclod,qem --blend dclod=95,tclod=60,vollod=20,pvlod=45`
    // and `... --methods pvlod,fastest --blend (the same) --ratios auto --measure-samples 0`.
    Mesh base = read_mesh(fixture("bumpy_sphere.off"));
    MethodDescriptor blend;
    std::string error;
    ASSERT_TRUE(MethodDescriptor::parse_blend("dclod=95,tclod=60,vollod=20,pvlod=45", &blend, &error)) << error;
    MethodDescriptor auto_blend = blend;
    auto_blend.ratio_mode = RatioMode::Auto;
    struct Case {
        const char* file;
        std::vector<MethodDescriptor> methods;
        bool measured;
    } cases[] = {
        {"v5.lodseq", {MethodDescriptor::single(Measure::DCLOD), MethodDescriptor::single(Measure::QEM), blend}, true},
        {"v5_blend.lodseq",
         {MethodDescriptor::single(Measure::PVLOD), MethodDescriptor::fastest_pvlod(), auto_blend},
         false},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.file);
        LodFile old = read_lodseq(fixture(c.file));
        ASSERT_EQ(old.base.positions, base.positions);
        ASSERT_EQ(old.base.indices, base.indices);
        ASSERT_EQ(old.sequences.size(), c.methods.size());
        LodFile now;
        now.base = base;
        now.source_name = old.source_name;
        now.filter = old.filter;
        for (size_t i = 0; i < c.methods.size(); ++i) {
            SimplifyOptions o;
            o.method = c.methods[i];
            ProgressiveSequence s = build_sequence(base, o);
            if (c.measured) {
                ASSERT_TRUE(measure_levels(LevelErrorMeter(base), base, &s));
                // version 5 predates the normal deviation: the old file has the distances only
                s.measured_normal_max.clear();
                s.measured_normal_mean.clear();
            }
            expect_same_sequence(old.sequences[i], s);
            now.sequences.push_back(std::move(s));
        }
        // Written again, it is version 9 and reads back the same.
        std::string bytes = encode_lodseq(old);
        uint32_t version;
        std::memcpy(&version, bytes.data() + 8, 4);
        EXPECT_EQ(version, 9u);
        EXPECT_EQ(bytes, encode_lodseq(now));
        LodFile again = decode_lodseq(bytes, "again.lodseq");
        for (size_t i = 0; i < c.methods.size(); ++i)
            expect_same_sequence(again.sequences[i], old.sequences[i]);
    }
}

TEST(LodSeq, ReadsVersion8FilesWithTheirStoredCorners) {
    // Written by the last lodlab that wrote version 8, which stored each collapse's corners (in
    // the order the engine met them) and the wedges they held:
    // `lodlab build spider.obj -o v8_spider.lodseq --methods dclod,qem --fold-budget off --measure-samples 0`.
    // The spider has normals, texture coordinates and four materials; QEM sets wedge values.
    LodFile old = read_lodseq(fixture("v8_spider.lodseq"));
    Mesh spider = read_mesh(asset("spider.obj"));
    ASSERT_EQ(old.base.positions, spider.positions);
    ASSERT_EQ(old.base.indices, spider.indices);
    ASSERT_EQ(old.base.wedges.corner, spider.wedges.corner);
    ASSERT_EQ(old.sequences.size(), 2u);
    LodFile now;
    now.base = old.base; // the same surface; its texture paths as that build resolved them
    now.source_name = old.source_name;
    now.filter = old.filter;
    for (Measure m : {Measure::DCLOD, Measure::QEM}) {
        SimplifyOptions o;
        o.method = MethodDescriptor::single(m);
        o.normal_weight = kDefaultNormalWeight; // what lodlab build gives a mesh with attributes
        o.uv_weight = kDefaultUvWeight;
        now.sequences.push_back(build_sequence(spider, o));
    }
    for (size_t i = 0; i < 2; ++i) {
        SCOPED_TRACE(old.sequences[i].method.name());
        ASSERT_FALSE(old.sequences[i].corners.empty());
        expect_same_sequence(old.sequences[i], now.sequences[i]);
    }
    // written again, version 9 without the corners, and read back the same
    std::string bytes = encode_lodseq(old);
    EXPECT_EQ(bytes, encode_lodseq(now));
    EXPECT_LT(bytes.size(), lodtest::slurp(fixture("v8_spider.lodseq")).size());
    LodFile again = decode_lodseq(bytes, "again.lodseq");
    for (size_t i = 0; i < 2; ++i)
        expect_same_sequence(again.sequences[i], now.sequences[i]);
}

TEST(LodSeq, RefusesATargetThatWouldFoldATriangleOntoItself) {
    // Version 9 derives the corners: collapse i switches the removed vertex's corners in the live
    // triangles. A target that one of those triangles already holds is no collapse the engine
    // writes, and the file is refused.
    LodFile f;
    f.base = read_mesh(fixture("bumpy_sphere.off"));
    SimplifyOptions o;
    f.sequences.push_back(build_sequence(f.base, o));
    ProgressiveSequence& s = f.sequences[0];
    ASSERT_GT(s.corner_offsets[1], 0u);
    std::vector<float> pos;
    std::vector<uint32_t> idx;
    initial_buffers(f.base, s, &pos, &idx);
    uint32_t c = s.corners[0];
    uint32_t other = idx[c - c % 3 + (c % 3 + 1) % 3]; // another vertex of that live triangle
    ASSERT_NE(other, s.target[0]);
    s.target[0] = other;
    try {
        decode_lodseq(encode_lodseq(f), "t.lodseq");
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("collapse 0 leaves a triangle holding its target twice"),
                  std::string::npos)
            << e.what();
    }
}

TEST(LodSeq, RefusesACollapseThatMovesMoreTrianglesThanAFanHolds) {
    // Derived corners cost what each collapse moves. A crafted file whose collapse moves a fan
    // larger than any the engine collapses (its legality test bounds both fans of an edge by
    // 2 x kMaxFanTriangles) is refused, so that loading stays linear in the file's size.
    const uint32_t ring = 2 * kMaxFanTriangles + 3; // a fan of 2 x kMaxFanTriangles + 2, one vanishing
    LodFile f;
    Mesh& m = f.base;
    for (uint32_t i = 0; i < ring; ++i) // the ring, then the centre, last
        m.positions.insert(m.positions.end(), {std::cos(0.005f * float(i)), std::sin(0.005f * float(i)), 0.0f});
    m.positions.insert(m.positions.end(), {0.0f, 0.0f, 1.0f});
    for (uint32_t i = 0; i + 1 < ring; ++i)
        m.indices.insert(m.indices.end(), {ring, i, i + 1});
    ProgressiveSequence s;
    s.method = MethodDescriptor::single(Measure::DCLOD);
    s.ratios[size_t(Measure::DCLOD)] = 1.0;
    s.vertex_count = ring + 1;
    s.triangle_count = ring - 1;
    for (uint32_t i = 0; i <= ring; ++i)
        s.vertex_order.push_back(i);
    for (uint32_t t = 1; t < ring - 1; ++t) // the triangle on the collapsing edge goes last
        s.triangle_order.push_back(t);
    s.triangle_order.push_back(0);
    s.target = {0}; // the centre onto ring vertex 0
    s.triangles_after = {s.triangle_count - 1};
    s.corner_offsets = {0};
    s.error = {0.1f};
    s.deviation = {0.1f};
    f.sequences.push_back(s);
    try {
        decode_lodseq(encode_lodseq(f), "fan.lodseq");
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("collapse 0 moves more triangles than a fan holds"), std::string::npos)
            << e.what();
    }
    // the same fan one triangle smaller than the bound is read
    f.base.indices.resize(3 * (2 * kMaxFanTriangles + 1));
    f.base.positions.resize(3 * (ring + 1));
    ProgressiveSequence& small = f.sequences[0];
    small.triangle_count = 2 * kMaxFanTriangles + 1;
    small.triangle_order.clear();
    for (uint32_t t = 1; t < small.triangle_count; ++t)
        small.triangle_order.push_back(t);
    small.triangle_order.push_back(0);
    small.triangles_after = {small.triangle_count - 1};
    LodFile back = decode_lodseq(encode_lodseq(f), "fan.lodseq");
    EXPECT_EQ(back.sequences[0].corners.size(), size_t(2 * kMaxFanTriangles));
}

namespace {

// Splices a section in before the trailing checksum and recomputes it (FNV-1a, 64 bit, as
// docs/lodseq.md gives it).
std::string with_section(const std::string& bytes, const char tag[4], const std::string& payload) {
    std::string out = bytes.substr(0, bytes.size() - 8);
    out.append(tag, 4);
    uint64_t length = payload.size();
    out.append(reinterpret_cast<const char*>(&length), 8);
    out += payload;
    uint64_t h = 1469598103934665603ull;
    for (unsigned char ch : out)
        h = (h ^ ch) * 1099511628211ull;
    out.append(reinterpret_cast<const char*>(&h), 8);
    return out;
}

// The checksum recomputed over a file whose body was changed.
std::string with_checksum(std::string bytes) {
    uint64_t h = 1469598103934665603ull;
    for (size_t i = 0; i + 8 < bytes.size(); ++i)
        h = (h ^ (unsigned char)bytes[i]) * 1099511628211ull;
    std::memcpy(&bytes[bytes.size() - 8], &h, 8);
    return bytes;
}

} // namespace

TEST(LodSeq, DamageThatKeepsTheChecksumIsRefusedInOneLineOrReadWhole) {
    // What the checksum cannot catch (a file damaged and its checksum written again, or a writer
    // with a bug): bytes changed in the sequences' sections, where version 9 derives the
    // corners and the wedges they held from the targets and the triangle counts. Every such
    // file is refused with a one-line InputError or read whole, and what is read replays.
    struct Case {
        LodFile file;
        const char* name;
    };
    std::vector<Case> cases(2);
    cases[0].name = "bumpy sphere";
    cases[0].file.base = read_mesh(fixture("bumpy_sphere.off"));
    cases[1].name = "spider";
    cases[1].file.base = read_mesh(asset("spider.obj"));
    for (Case& c : cases)
        for (Measure m : {Measure::DCLOD, Measure::QEM}) {
            SimplifyOptions o;
            o.method = MethodDescriptor::single(m);
            c.file.sequences.push_back(build_sequence(c.file.base, o));
        }
    std::mt19937 rng(7);
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const std::string bytes = encode_lodseq(c.file);
        const size_t from = bytes.find("SEQN");
        ASSERT_NE(from, std::string::npos);
        size_t refused = 0, read = 0;
        for (int trial = 0; trial < 1000; ++trial) {
            std::string damaged = bytes;
            size_t at = from + rng() % (bytes.size() - 8 - from);
            if (trial % 2 == 0) {
                damaged[at] = char(damaged[at] ^ char(1 + rng() % 255)); // one byte
            } else if (at + 4 <= bytes.size() - 8) {
                uint32_t word = uint32_t(rng() % (trial % 4 == 1 ? 64u : 1u << 20)); // a small index or count
                std::memcpy(&damaged[at], &word, 4);
            }
            damaged = with_checksum(damaged);
            try {
                LodFile back = decode_lodseq(damaged, "d.lodseq");
                for (const ProgressiveSequence& s : back.sequences) {
                    Mesh level = extract_level(back.base, s, s.collapse_count());
                    for (uint32_t i : level.indices)
                        ASSERT_LT(i, level.vertex_count());
                }
                ++read;
            } catch (const InputError& e) {
                std::string what = e.what();
                EXPECT_EQ(what.rfind("d.lodseq: ", 0), 0u) << what;
                EXPECT_EQ(what.find('\n'), std::string::npos) << what;
                ++refused;
            }
        }
        EXPECT_GT(refused, 500u); // most damage is caught
        (void)read;               // a changed error value or position can still be a valid file
    }
}

TEST(LodSeq, SkipsOptionalSectionsAndRefusesUnknownRequiredOnes) {
    LodFile f = read_lodseq(fixture("v5.lodseq"));
    std::string bytes = encode_lodseq(f);
    LodFile g = decode_lodseq(with_section(bytes, "note", "written by a newer lodlab"), "x.lodseq");
    ASSERT_EQ(g.sequences.size(), f.sequences.size());
    expect_same_sequence(g.sequences[2], f.sequences[2]);
    try {
        decode_lodseq(with_section(bytes, "XTRA", "needed to draw it"), "x.lodseq");
        ADD_FAILURE() << "accepted an unknown required section";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("unknown required section 'XTRA'"), std::string::npos) << e.what();
    }
    try {
        decode_lodseq(with_section(bytes, "note", ""), "x.lodseq"); // empty is fine
        std::string past = with_section(bytes, "note", "abc");
        uint64_t huge = 1000;
        std::memcpy(&past[past.size() - 8 - 3 - 8], &huge, 8);
        uint64_t h = 1469598103934665603ull;
        for (size_t i = 0; i + 8 < past.size(); ++i)
            h = (h ^ (unsigned char)past[i]) * 1099511628211ull;
        std::memcpy(&past[past.size() - 8], &h, 8);
        decode_lodseq(past, "x.lodseq");
        ADD_FAILURE() << "accepted a section that runs past the end";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("runs past the end"), std::string::npos) << e.what();
    }
}
