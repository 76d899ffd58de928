// the engine may get faster and its outputs may change bit for bit (float rounding,
// tie order), but its quality must not regress. Every method's Metro mean at 50/90/95 % on the
// cow and the paper's holed bunny is compared with the reading stored before the engine was
// reworked (tests/data/quality_reference.csv): each must stay within +1 % of it.
//
// To re-record after a change that is meant to move the figures (and say why in the commit):
//   LODLAB_WRITE_QUALITY_REFERENCE=$PWD/tests/data/quality_reference.csv
//   build/lodlab_core_tests --gtest_filter='QualityReference.*'
#include "lodlab/io.h"
#include "lodlab/metro.h"
#include "lodlab/sequence.h"
#include "lodlab/simplify.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

using namespace lod;

namespace {

struct Reading {
    size_t faces = 0;
    double mean = 0; // Metro mean relative to the bounding-box diagonal
};

using Key = std::tuple<std::string, std::string, int>; // mesh, method, percent

std::map<Key, Reading> load_reference(const std::string& path) {
    std::map<Key, Reading> out;
    std::ifstream in(path);
    std::string line;
    std::getline(in, line); // header
    while (std::getline(in, line)) {
        // mesh,method,percent,faces,mean; a blend's name has commas of its own
        size_t first = line.find(','), c3 = line.rfind(','), c2 = line.rfind(',', c3 - 1), c1 = line.rfind(',', c2 - 1);
        if (first == std::string::npos || c1 <= first) continue;
        std::string mesh = line.substr(0, first), method = line.substr(first + 1, c1 - first - 1);
        std::string percent = line.substr(c1 + 1, c2 - c1 - 1), faces = line.substr(c2 + 1, c3 - c2 - 1),
                    mean = line.substr(c3 + 1);
        out[{mesh, method, std::stoi(percent)}] = {size_t(std::stoul(faces)), std::stod(mean)};
    }
    return out;
}

std::vector<MethodDescriptor> methods_for(const std::string& mesh) {
    std::vector<MethodDescriptor> v;
    // every measure and reading on the cow; the canonical eight on the bunny (time under ASan)
    int count = mesh == "cow.off" ? kMeasureCount : kCanonicalMeasureCount;
    for (int k = 0; k < count; ++k)
        v.push_back(MethodDescriptor::single(Measure(k)));
    MethodDescriptor blend;
    std::string error;
    MethodDescriptor::parse_blend("pvlod=95,vollod=60,tclod=20,dclod=45", &blend, &error);
    v.push_back(blend);
    return v;
}

} // namespace

TEST(QualityReference, MetroMeanWithinOnePercentOfTheStoredReading) {
    const char* write_to = std::getenv("LODLAB_WRITE_QUALITY_REFERENCE");
    std::map<Key, Reading> reference;
    if (!write_to) {
        reference = load_reference(std::string(LODLAB_TEST_DATA) + "/quality_reference.csv");
        ASSERT_FALSE(reference.empty()) << "tests/data/quality_reference.csv is missing or empty";
    }
    std::ostringstream record;
    record << "mesh,method,percent,faces,metro_mean\n";
    size_t compared = 0;
    for (const std::string mesh_name : {"cow.off", "stanford_bunny.obj"}) {
        Mesh mesh = read_mesh(lodtest::asset(mesh_name));
        for (const MethodDescriptor& method : methods_for(mesh_name)) {
            SimplifyOptions o;
            o.method = method;
            ProgressiveSequence seq = build_sequence(mesh, o);
            for (int percent : {50, 90, 95}) {
                size_t level = std::min(collapses_for_percent(percent, mesh.vertex_count()), seq.collapse_count());
                Mesh out = extract_level(mesh, seq, level);
                MetroOptions mo;
                mo.samples = 20000;
                MetroResult r = metro(mesh, out, mo);
                Reading now{out.triangle_count(), r.mean / r.diagonal};
                char line[256];
                std::snprintf(line, sizeof line, "%s,%s,%d,%zu,%.9g\n", mesh_name.c_str(), method.name().c_str(),
                              percent, now.faces, now.mean);
                record << line;
                if (write_to) continue;
                auto it = reference.find({mesh_name, method.name(), percent});
                ASSERT_NE(it, reference.end()) << "no stored reading for " << line;
                ++compared;
                EXPECT_LE(now.mean, 1.01 * it->second.mean)
                    << mesh_name << " " << method.name() << " at " << percent << " %: Metro mean " << now.mean
                    << " against the stored " << it->second.mean << " (+" << 100.0 * (now.mean / it->second.mean - 1.0)
                    << " %)";
            }
        }
    }
    if (write_to) {
        std::ofstream(write_to) << record.str();
        GTEST_SKIP() << "recorded the reference in " << write_to;
    }
    EXPECT_EQ(compared, reference.size()) << "the stored reference has readings this test no longer makes";
}
