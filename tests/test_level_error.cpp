// The measured per-level error for automatic LOD: what is measured, how it is
// interpolated, that it survives the .lodseq, and that the selector uses it.
#include "lodlab/io.h"
#include "lodlab/level_error.h"
#include "lodlab/lod_select.h"
#include "lodlab/lodseq.h"
#include "lodlab/metro.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <algorithm>

using namespace lod;

namespace {

ProgressiveSequence cow_sequence(const Mesh& cow, Measure m = Measure::PVLOD) {
    SimplifyOptions o;
    o.method = MethodDescriptor::single(m);
    return build_sequence(cow, o);
}

} // namespace

TEST(LevelError, MeterReadsZeroOnTheBaseAndTheOffsetOfAShiftedCopy) {
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    LevelErrorMeter meter(cow);
    LevelErrorMeter::Reading same = meter.measure(cow, true);
    EXPECT_LT(same.max, 1e-12); // rounding in the point-triangle distance only
    EXPECT_LT(same.mean, 1e-12);
    // a copy moved by 1 % of the diagonal along the normal-free direction x: every sample moves
    // by at most that, and a large share by nearly that
    double diagonal = bounding_box_diagonal(cow.positions.data(), cow.vertex_count());
    Mesh shifted = cow;
    for (size_t v = 0; v < shifted.vertex_count(); ++v)
        shifted.positions[3 * v] += float(0.01 * diagonal);
    LevelErrorMeter::Reading r = meter.measure(shifted);
    EXPECT_LE(r.max, 0.01 * 1.0001);
    EXPECT_GT(r.max, 0.009);
    EXPECT_GT(r.mean, 0.0);
    EXPECT_LT(r.mean, r.max);
}

// The normal deviation (level_error.h): 0 on the base itself, with the file's wedge normals
// and with the carried smooth normals alike; 180 degrees for a copy whose normals all point the
// other way; and, on a smooth surface without normals, the carried full-resolution normals stay
// closer to the original's shading than the level's own faces do.
TEST(LevelError, NormalDeviationIsZeroOnTheBaseAndFollowsTheShadingNormals) {
    Mesh spider = read_mesh(lodtest::asset("spider.obj"));
    ASSERT_FALSE(spider.wedges.normal.empty());
    LevelErrorMeter meter(spider);
    LevelErrorMeter::Reading same = meter.measure(spider, true);
    EXPECT_LT(same.normal_max, 1e-3);
    EXPECT_LT(same.normal_mean, 1e-4);
    Mesh turned = spider;
    for (float& x : turned.wedges.normal)
        x = -x;
    LevelErrorMeter::Reading back = meter.measure(turned, true);
    EXPECT_GT(back.normal_mean, 179.0);

    Mesh bumpy = lodtest::grid(40, 0.3f); // no normals: the base's smooth normals are carried
    ASSERT_TRUE(bumpy.wedges.normal.empty());
    LevelErrorMeter grid_meter(bumpy);
    std::vector<uint32_t> identity(bumpy.vertex_count());
    for (uint32_t v = 0; v < identity.size(); ++v)
        identity[v] = v;
    LevelErrorMeter::Reading own = grid_meter.measure(bumpy, true, identity.data());
    EXPECT_LT(own.normal_max, 1e-3);
    LevelErrorMeter::Reading faces = grid_meter.measure(bumpy, true); // no mapping: face normals
    EXPECT_GT(faces.normal_mean, 0.5);
    SimplifyOptions o;
    o.method = MethodDescriptor::single(Measure::VolLOD);
    ProgressiveSequence s = build_sequence(bumpy, o);
    ASSERT_TRUE(measure_levels(grid_meter, bumpy, &s));
    ASSERT_EQ(s.measured_normal_max.size(), s.measured_levels.size());
    ASSERT_EQ(s.measured_normal_mean.size(), s.measured_levels.size());
    Replayer r(bumpy, s);
    for (size_t j = 0; j < s.measured_levels.size(); ++j) {
        r.set_level(s.measured_levels[j]);
        LevelErrorMeter::Reading carried = grid_meter.measure(r.mesh(), true, s.vertex_order.data());
        EXPECT_FLOAT_EQ(s.measured_normal_mean[j], float(carried.normal_mean));
        EXPECT_LE(s.measured_normal_mean[j], s.measured_normal_max[j]);
        if (r.triangle_count() > 100) { // flat facets turn further than the carried normals
            LevelErrorMeter::Reading flat = grid_meter.measure(r.mesh(), true);
            EXPECT_LT(carried.normal_mean, flat.normal_mean) << "level " << s.measured_levels[j];
        }
    }
    // the mean grows as the level coarsens (between the finest and the coarsest measured level)
    EXPECT_LT(s.measured_normal_mean.front(), s.measured_normal_mean.back());
    // between measured levels: linear in the level, the running maximum, 0 at level 0
    EXPECT_EQ(level_normal_deviation(s, 0, true), 0.0);
    size_t l0 = s.measured_levels[0];
    EXPECT_NEAR(level_normal_deviation(s, l0, false), s.measured_normal_mean[0], 1e-6);
    EXPECT_NEAR(level_normal_deviation(s, l0 / 2, false), s.measured_normal_mean[0] * double(l0 / 2) / double(l0),
                1e-6);
    EXPECT_NEAR(level_normal_deviation(s, s.collapse_count(), true),
                *std::max_element(s.measured_normal_max.begin(), s.measured_normal_max.end()), 1e-6);
}

TEST(LevelError, LevelsFallByTheStepAndEndAtTheLast) {
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    ProgressiveSequence s = cow_sequence(cow);
    for (double step : {1.5, 2.0, 4.0}) {
        std::vector<size_t> levels = levels_to_measure(s, step);
        ASSERT_FALSE(levels.empty());
        EXPECT_EQ(levels.back(), s.collapse_count());
        double goal = double(s.triangle_count) / step;
        for (size_t j = 0; j + 1 < levels.size(); ++j) {
            ASSERT_LT(levels[j], levels[j + 1]);
            size_t k = levels[j];
            // the first level at or below some base / step^i: the one before is above it
            EXPECT_LE(double(s.level_triangle_count(k)), goal * 1.0000001) << step << " " << j;
            EXPECT_GT(double(s.level_triangle_count(k - 1)), double(s.level_triangle_count(k)));
            while (goal >= double(s.level_triangle_count(k)))
                goal /= step;
        }
        // about log_step(F / coarsest) levels
        double expected =
            std::log(double(s.triangle_count) / double(s.level_triangle_count(s.collapse_count()))) / std::log(step);
        EXPECT_NEAR(double(levels.size()), expected, 2.0) << step;
    }
}

TEST(LevelError, ReadingsAgreeWithADenseMetroRun) {
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    LevelErrorMeter meter(cow);
    for (Measure m : {Measure::PVLOD, Measure::QEM}) {
        ProgressiveSequence s = cow_sequence(cow, m);
        ASSERT_TRUE(measure_levels(meter, cow, &s));
        ASSERT_EQ(s.measured_levels.size(), s.measured_max.size());
        ASSERT_EQ(s.measured_levels.size(), s.measured_mean.size());
        ASSERT_GE(s.measured_levels.size(), 5u);
        double diagonal = bounding_box_diagonal(cow.positions.data(), cow.vertex_count());
        for (size_t j = 0; j < s.measured_levels.size(); j += 3) {
            Mesh level = extract_level(cow, s, s.measured_levels[j]);
            MetroOptions dense;
            dense.samples = 200000;
            MetroResult r = metro(cow, level, dense);
            double max = r.max / diagonal, mean = r.mean / diagonal;
            // a sampled maximum is a lower bound: the sparse one is at most a little above the
            // dense one (other sample points) and not far below it
            EXPECT_LE(s.measured_max[j], max * 1.05) << measure_info(m).name << " level " << s.measured_levels[j];
            EXPECT_GE(s.measured_max[j], max * 0.6) << measure_info(m).name << " level " << s.measured_levels[j];
            EXPECT_NEAR(s.measured_mean[j], mean, 0.15 * mean + 1e-7)
                << measure_info(m).name << " level " << s.measured_levels[j];
        }
    }
}

TEST(LevelError, DerivedErrorsPassThroughTheReadingsAndFollowTheEstimate) {
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    ProgressiveSequence s = cow_sequence(cow);
    ASSERT_TRUE(measure_levels(LevelErrorMeter(cow), cow, &s));
    ASSERT_EQ(s.lod_max.size(), s.collapse_count());
    ASSERT_EQ(s.lod_mean.size(), s.collapse_count());
    float running = 0;
    for (size_t j = 0; j < s.measured_levels.size(); ++j) {
        running = std::max(running, s.measured_max[j]);
        EXPECT_FLOAT_EQ(s.lod_max[s.measured_levels[j] - 1], running); // through each running maximum
    }
    for (size_t i = 1; i < s.collapse_count(); ++i)
        ASSERT_LE(s.lod_max[i - 1], s.lod_max[i]) << i;
    // between two readings the estimate's shape: halfway in the estimate is halfway in the error
    size_t a = s.measured_levels[2], b = s.measured_levels[3];
    double da = s.level_deviation(a), db = s.level_deviation(b);
    ASSERT_GT(db, da);
    for (size_t l = a + 1; l < b; ++l) {
        double t = (s.level_deviation(l) - da) / (db - da);
        double ea = s.lod_max[a - 1], eb = s.lod_max[b - 1];
        EXPECT_NEAR(s.lod_max[l - 1], ea + t * (eb - ea), 1e-6 * eb + 1e-12) << l;
    }
    // level 0 and the selector's accessor
    EXPECT_EQ(lod_error_at(s, 0, LodError::Measured), 0.0f);
    EXPECT_EQ(lod_error_at(s, b, LodError::Measured), s.lod_max[b - 1]);
    EXPECT_EQ(lod_error_at(s, b, LodError::MeasuredMean), s.lod_mean[b - 1]);
    EXPECT_EQ(lod_error_at(s, b, LodError::Estimate), s.deviation[b - 1]);
}

TEST(LevelError, SelectorUsesTheMeasuredErrorAndFallsBackToTheEstimate) {
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    ProgressiveSequence s = cow_sequence(cow);
    ProgressiveSequence unmeasured = s;
    ASSERT_TRUE(measure_levels(LevelErrorMeter(cow), cow, &s));
    size_t coarser = 0;
    for (double pixels : {2000.0, 500.0, 100.0, 20.0}) {
        size_t k = coarsest_level_within(s, pixels, 1.0);
        EXPECT_LE(s.lod_max[k - 1] * pixels, 1.0 + 1e-6);
        if (k < s.collapse_count()) {
            EXPECT_GT(s.lod_max[k] * pixels, 1.0);
        }
        // the estimate is pessimistic, so the measured error allows a coarser level
        size_t by_estimate = coarsest_level_within(s, pixels, 1.0, LodError::Estimate);
        EXPECT_EQ(by_estimate, coarsest_level_within(unmeasured, pixels, 1.0));
        EXPECT_EQ(coarsest_level_within(unmeasured, pixels, 1.0, LodError::Measured), by_estimate);
        EXPECT_GE(k, by_estimate);
        coarser += k > by_estimate;
        // the mean is below the maximum: coarser still
        EXPECT_GE(coarsest_level_within(s, pixels, 1.0, LodError::MeasuredMean), k);
    }
    EXPECT_GE(coarser, 3u);
    LodError e;
    EXPECT_TRUE(parse_lod_error("mean", &e));
    EXPECT_EQ(e, LodError::MeasuredMean);
    EXPECT_FALSE(parse_lod_error("max", &e));
}

TEST(LevelError, StoredInTheLodseqAndValidated) {
    LodFile f;
    f.base = read_mesh(lodtest::asset("cow.off"));
    f.sequences.push_back(cow_sequence(f.base));
    f.sequences.push_back(cow_sequence(f.base, Measure::QEM));
    ASSERT_TRUE(measure_levels(LevelErrorMeter(f.base), f.base, &f.sequences[0]));
    // the second stays unmeasured: a file may mix both
    LodFile g = decode_lodseq(encode_lodseq(f), "x.lodseq");
    EXPECT_TRUE(g.sequences[0].lod_max.empty()); // the decoder returns what is stored
    derive_level_errors(&g);
    EXPECT_EQ(g.sequences[0].measured_levels, f.sequences[0].measured_levels);
    EXPECT_EQ(g.sequences[0].measured_max, f.sequences[0].measured_max);
    EXPECT_EQ(g.sequences[0].measured_mean, f.sequences[0].measured_mean);
    EXPECT_EQ(g.sequences[0].measured_normal_max, f.sequences[0].measured_normal_max);
    EXPECT_EQ(g.sequences[0].measured_normal_mean, f.sequences[0].measured_normal_mean);
    EXPECT_FALSE(g.sequences[0].measured_normal_max.empty());
    EXPECT_EQ(g.sequences[0].lod_max, f.sequences[0].lod_max);
    EXPECT_EQ(g.sequences[0].lod_mean, f.sequences[0].lod_mean);
    EXPECT_FALSE(g.sequences[1].measured());
    EXPECT_TRUE(g.sequences[1].lod_max.empty());
    auto refuses = [&](LodFile bad, const char* what) {
        try {
            decode_lodseq(encode_lodseq(bad), "x.lodseq");
            ADD_FAILURE() << "accepted " << what;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("x.lodseq: "), std::string::npos) << e.what();
        }
    };
    LodFile bad = f;
    std::swap(bad.sequences[0].measured_levels[0], bad.sequences[0].measured_levels[1]);
    refuses(bad, "decreasing levels");
    bad = f;
    bad.sequences[0].measured_levels.back() = uint32_t(bad.sequences[0].collapse_count() + 1);
    refuses(bad, "a level past the last");
    bad = f;
    bad.sequences[0].measured_max[1] = -1.0f;
    refuses(bad, "a negative error");
    bad = f;
    bad.sequences[0].measured_mean[0] = NAN;
    refuses(bad, "a NaN");
    bad = f;
    bad.sequences[0].measured_normal_max[0] = 181.0f;
    refuses(bad, "an angle over 180 degrees");
    bad = f;
    bad.sequences[0].measured_normal_mean[1] = NAN;
    refuses(bad, "a NaN angle");
    // a file without them (an older lodlab's) reads, with none
    bad = f;
    bad.sequences[0].measured_normal_max.clear();
    bad.sequences[0].measured_normal_mean.clear();
    LodFile old = decode_lodseq(encode_lodseq(bad), "x.lodseq");
    EXPECT_TRUE(old.sequences[0].measured());
    EXPECT_TRUE(old.sequences[0].measured_normal_max.empty());
    EXPECT_EQ(level_normal_deviation(old.sequences[0], 10, true), 0.0);
}

TEST(LevelError, CancelLeavesTheSequenceUnmeasured) {
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    ProgressiveSequence s = cow_sequence(cow);
    int calls = 0;
    EXPECT_FALSE(measure_levels(LevelErrorMeter(cow), cow, &s, [&](double) { return ++calls < 3; }));
    EXPECT_EQ(calls, 3);
    EXPECT_FALSE(s.measured());
    EXPECT_TRUE(s.lod_max.empty());
}

TEST(LevelError, ThreadsMeasureTheSameReadings) {
    // levels measured several at once, each thread replaying its own copy: the same readings,
    // and the same derived per-level errors, as one thread
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    for (Measure m : {Measure::VolLOD, Measure::QEM}) {
        ProgressiveSequence one = cow_sequence(cow, m), three = one;
        LevelErrorMeter meter(cow);
        ASSERT_TRUE(measure_levels(meter, cow, &one, {}, 1));
        std::vector<double> fractions;
        ASSERT_TRUE(measure_levels(
            meter, cow, &three, [&](double f) { return fractions.push_back(f), true; }, 3));
        ASSERT_GT(one.measured_levels.size(), 3u);
        EXPECT_EQ(three.measured_levels, one.measured_levels);
        EXPECT_EQ(three.measured_max, one.measured_max);
        EXPECT_EQ(three.measured_mean, one.measured_mean);
        EXPECT_EQ(three.lod_max, one.lod_max);
        // progress counts the levels done, whichever thread finished one
        ASSERT_EQ(fractions.size(), one.measured_levels.size());
        EXPECT_DOUBLE_EQ(fractions.back(), 1.0);
        EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
        // a cancel from any thread leaves the sequence unmeasured
        ProgressiveSequence cancelled = cow_sequence(cow, m);
        int calls = 0;
        EXPECT_FALSE(measure_levels(
            meter, cow, &cancelled, [&](double) { return ++calls < 2; }, 3));
        EXPECT_FALSE(cancelled.measured());
    }
}

// The texture deviation (level_error.h; Cohen, Olano & Manocha 1998): 0 on the base itself; a
// copy whose texture coordinates slide along the surface by a known amount reads that amount;
// and the levels of a sequence read it, stored and restored through the .lodseq.
TEST(LevelError, TextureDeviationIsHowFarTheSameTextureCoordinateMoved) {
    Mesh spider = read_mesh(lodtest::asset("spider.obj"));
    ASSERT_FALSE(spider.wedges.uv.empty());
    LevelErrorMeter meter(spider);
    ASSERT_TRUE(meter.measures_texture());
    LevelErrorMeter::Reading same = meter.measure(spider, true);
    EXPECT_GT(same.texture_samples, 5000u);
    EXPECT_LT(same.texture_max, 1e-5);
    // a flat sheet whose texture slides by a tenth of its width: every point's texture
    // coordinate now sits 0.1 away on the original (wherever it still lies on the sheet)
    Mesh sheet = lodtest::grid(20);
    sheet.wedges.vertex.resize(sheet.vertex_count());
    for (uint32_t v = 0; v < sheet.vertex_count(); ++v)
        sheet.wedges.vertex[v] = v;
    sheet.wedges.corner = sheet.indices;
    for (uint32_t v = 0; v < sheet.vertex_count(); ++v)
        sheet.wedges.uv.insert(sheet.wedges.uv.end(), {sheet.positions[3 * v], sheet.positions[3 * v + 1]});
    LevelErrorMeter sheet_meter(sheet);
    Mesh slid = sheet;
    for (size_t w = 0; w < slid.wedges.count(); ++w)
        slid.wedges.uv[2 * w] -= 0.1f;
    LevelErrorMeter::Reading r = sheet_meter.measure(slid, true);
    const double diagonal = std::sqrt(2.0);
    EXPECT_GT(r.texture_samples, 5000u);
    EXPECT_NEAR(r.texture_max * diagonal, 0.1, 1e-5);
    EXPECT_NEAR(r.texture_mean * diagonal, 0.1, 1e-5);

    SimplifyOptions o;
    o.method = MethodDescriptor::single(Measure::VolLOD);
    LodFile f;
    f.base = spider;
    f.sequences.push_back(build_sequence(spider, o));
    ASSERT_TRUE(measure_levels(LevelErrorMeter(f.base), f.base, &f.sequences[0]));
    const ProgressiveSequence& s = f.sequences[0];
    ASSERT_EQ(s.measured_texture_max.size(), s.measured_levels.size());
    for (size_t j = 0; j < s.measured_levels.size(); ++j) {
        EXPECT_GT(s.measured_texture_mean[j], 0.0f);
        EXPECT_LE(s.measured_texture_mean[j], s.measured_texture_max[j]);
    }
    LodFile g = decode_lodseq(encode_lodseq(f), "x.lodseq");
    EXPECT_EQ(g.sequences[0].measured_texture_max, s.measured_texture_max);
    EXPECT_EQ(g.sequences[0].measured_texture_mean, s.measured_texture_mean);
    LodFile bad = f;
    bad.sequences[0].measured_texture_mean[0] = -1;
    EXPECT_THROW(decode_lodseq(encode_lodseq(bad), "x.lodseq"), InputError);
    // without texture coordinates, none
    Mesh cow = read_mesh(lodtest::asset("cow.off"));
    EXPECT_FALSE(LevelErrorMeter(cow).measures_texture());
}
