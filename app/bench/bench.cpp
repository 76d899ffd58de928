// lodlab_bench (run as `lodlab bench`): the paper's experiments (§5, Figs. 10-14) beside a peer,
// and the speed figures.
//
//  1. Sweep: for each mesh, every measure and QEM, percentages 10 ... 95: time to simplify
//     that far, output counts, Metro mean / max / RMS (Cignoni et al. 1998); meshoptimizer's
//     meshopt_simplify to the same triangle counts in the same run. CSV + gnuplot PNGs in the
//     style of Figs. 10-13 + a Markdown peer table at 90 % and 95 %.
//  2. Speed (Google Benchmark, medians of repetitions, each row's ratio against meshoptimizer
//     timed beside it in every repetition): full progressive build per measure against one
//     meshopt_simplify to 5 %; replay cost per collapse record; a 1 % slider step on a
//     1 M-triangle mesh.
//  3. Scale: `lodlab build` on 1 M and 10 M triangle meshes (a subdivided, slightly displaced
//     bunny made here) as child processes: wall time, peak memory, .lodseq size.
//  4. Fig. 14 grid through `lodview --headless --compare` when the viewer is built.
//
// meshoptimizer and Google Benchmark are linked into this program only, never into the core.
#include "bench/bench_stats.h"
#include "build_queue.h"
#include "cli_main.h"
#include "cli_support.h"
#include "lodlab/classify.h"
#include "lodlab/io.h"
#include "lodlab/level_error.h"
#include "lodlab/lodseq.h"
#include "lodlab/metro.h"
#include "lodlab/parallel.h"
#include "lodlab/sequence.h"
#include "lodlab/simplify.h"
#include "util/random.h"

#include <CLI/CLI.hpp>
#include <benchmark/benchmark.h>
#include <meshoptimizer.h>

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <spawn.h>
#include <sstream>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <unordered_map>

extern char** environ;

using namespace lod;
using lodapp::check_free_cores;
using lodapp::CoreCheck;
using lodapp::median_of;
using lodapp::median_ratio_interval;
using lodapp::RatioInterval;

namespace {

using Clock = std::chrono::steady_clock;

// The bench reproduces the paper: its noise filter drops a triangle on the same vertices as an
// earlier one whichever way it is wound (lodlab's reading since 0.1). The commands keep such a
// back face as a shell of its own by default; of the bench's meshes only bunny_holes has any
// (73), in the fold table.
lod::FilterOptions paper_filter() {
    lod::FilterOptions o;
    o.keep_double_sided = false;
    o.keep_attributes = false; // the paper's models are bare geometry; the spider's UVs would constrain it
    return o;
}
const lod::FilterOptions kPaperFilter = paper_filter();

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string stem(const std::string& path) {
    std::string name = path.substr(path.find_last_of('/') + 1);
    return name.substr(0, name.find('.'));
}

const std::vector<Measure> kMethods = {Measure::DCLOD, Measure::TCLOD, Measure::VolLOD, Measure::PVLOD,
                                       Measure::FMLOD, Measure::MELOD, Measure::FMSLOD, Measure::QEM};
// The other readings, swept at kReadingPercents only, for the readings table.
const std::vector<Measure> kReadings = {Measure::DCLODPrinted, Measure::TCLODPrinted, Measure::PVLODTheta,
                                        Measure::PVLODCorner};
const std::vector<double> kReadingPercents = {50, 80, 90, 95};

// The paper's orderings, roughest to smoothest, of its seven vertex measures (§5): Fig. 10 for
// the cow, Fig. 12 for the bunny (the Stanford bunny with its holes).
const std::map<std::string, std::vector<Measure>> kPaperOrder = {
    {"cow",
     {Measure::DCLOD, Measure::TCLOD, Measure::FMLOD, Measure::FMSLOD, Measure::VolLOD, Measure::MELOD,
      Measure::PVLOD}},
    {"stanford_bunny",
     {Measure::DCLOD, Measure::FMSLOD, Measure::MELOD, Measure::VolLOD, Measure::TCLOD, Measure::FMLOD,
      Measure::PVLOD}},
};

// The sweep's default Metro face samples per direction (--metro-samples).
constexpr size_t kDefaultSweepMetroSamples = 200000;

// meshopt_simplify to at most `triangles` triangles: no error limit, so the count decides.
Mesh meshopt_to(const Mesh& m, size_t triangles, double* seconds) {
    std::vector<uint32_t> out(m.indices.size());
    auto t0 = Clock::now();
    float error = 0;
    size_t n = meshopt_simplify(out.data(), m.indices.data(), m.indices.size(), m.positions.data(), m.vertex_count(),
                                3 * sizeof(float), 3 * triangles, FLT_MAX, 0, &error);
    if (seconds) *seconds = seconds_since(t0);
    Mesh r;
    r.positions = m.positions;
    r.indices.assign(out.begin(), out.begin() + n);
    return r;
}

// `m` without the vertices no triangle uses (meshopt_to keeps every input vertex).
Mesh compacted(const Mesh& m) {
    std::vector<uint32_t> remap(m.vertex_count(), UINT32_MAX);
    Mesh r;
    r.indices = m.indices;
    for (uint32_t& i : r.indices) {
        if (remap[i] == UINT32_MAX) {
            remap[i] = uint32_t(r.positions.size() / 3);
            r.positions.insert(r.positions.end(), &m.positions[3 * size_t(i)], &m.positions[3 * size_t(i)] + 3);
        }
        i = remap[i];
    }
    return r;
}

// Metro of a sequence's level at `percent` of the vertices removed, against the mesh.
MetroResult metro_at(const Mesh& mesh, const ProgressiveSequence& seq, double percent, const MetroOptions& mo) {
    return metro(mesh, extract_level(mesh, seq, seq.level_for_percent(percent)), mo);
}

size_t used_vertices(const Mesh& m) {
    std::vector<uint8_t> used(m.vertex_count(), 0);
    size_t n = 0;
    for (uint32_t i : m.indices)
        if (!used[i]) used[i] = 1, ++n;
    return n;
}

// ===========================================================================================
// 1. The sweep (Figs. 10-13)
// ===========================================================================================

struct Row {
    std::string mesh, method;
    double percent;
    size_t vertices, faces;
    double seconds;
    MetroResult metro;
};

std::vector<Row> sweep(const std::string& path, const Mesh& mesh, const std::vector<double>& percents,
                       size_t metro_samples) {
    std::vector<Row> rows;
    std::string name = stem(path);
    int repeats = mesh.triangle_count() < 20000 ? 3 : 1;
    MetroOptions mo;
    mo.samples = metro_samples;
    std::vector<Measure> methods = kMethods;
    if (kPaperOrder.count(name)) methods.insert(methods.end(), kReadings.begin(), kReadings.end());
    for (Measure m : methods) {
        SimplifyOptions o;
        o.method = MethodDescriptor::single(m);
        ProgressiveSequence seq = build_sequence(mesh, o);
        bool reading = std::find(kReadings.begin(), kReadings.end(), m) != kReadings.end();
        for (double p : reading ? kReadingPercents : percents) {
            size_t level = seq.level_for_percent(p);
            std::vector<double> t;
            for (int r = 0; r < repeats; ++r) {
                SimplifyOptions partial = o;
                partial.max_collapses = level;
                t.push_back(simplify(mesh, partial).seconds);
            }
            Mesh out = extract_level(mesh, seq, level);
            Row row{name,         measure_info(m).name, p, out.vertex_count(), out.triangle_count(),
                    median_of(t), metro(mesh, out, mo)};
            rows.push_back(row);
            // the peer at the same triangle count, measured in the same run
            if (m == Measure::QEM) {
                std::vector<double> tp;
                Mesh peer;
                for (int r = 0; r < repeats; ++r) {
                    double s;
                    peer = meshopt_to(mesh, out.triangle_count(), &s);
                    tp.push_back(s);
                }
                rows.push_back(Row{name, "meshopt", p, used_vertices(peer), peer.triangle_count(), median_of(tp),
                                   metro(mesh, peer, mo)});
            }
            if (isatty(2)) std::fprintf(stderr, "\r  %s %-8s %5.1f %%", name.c_str(), measure_info(m).name, p);
        }
    }
    if (isatty(2)) std::fprintf(stderr, "\n");
    return rows;
}

void write_csv(const std::string& path, const std::vector<Row>& rows) {
    std::ostringstream s;
    s << "mesh,method,percent,vertices,faces,seconds,mean,max,rms,diagonal,mean_relative,max_relative,rms_relative,"
         "folded_area\n";
    for (const Row& r : rows) {
        char line[512];
        double d = r.metro.diagonal > 0 ? r.metro.diagonal : 1;
        std::snprintf(line, sizeof line, "%s,%s,%.1f,%zu,%zu,%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6f\n",
                      r.mesh.c_str(), r.method.c_str(), r.percent, r.vertices, r.faces, r.seconds, r.metro.mean,
                      r.metro.max, r.metro.rms, r.metro.diagonal, r.metro.mean / d, r.metro.max / d, r.metro.rms / d,
                      r.metro.folded_area);
        s << line;
    }
    write_file_atomic(path, s.str());
}

// One data file per (mesh, method) for gnuplot, and a script drawing Figs. 10-13's two plots.
bool plot(const std::string& dir, const std::vector<Row>& rows, std::vector<std::string>* pngs) {
    std::map<std::string, std::map<std::string, std::vector<const Row*>>> by;
    for (const Row& r : rows) {
        Measure m;
        if (parse_measure(r.method, &m) && int(m) >= kCanonicalMeasureCount) continue; // readings: their own table
        by[r.mesh][r.method].push_back(&r);
    }
    std::ostringstream g;
    g << "set terminal pngcairo noenhanced size 900,600 font 'sans,11'\nset datafile separator ' '\nset key outside "
         "right\n"
         "set grid\nset xlabel 'vertices simplified (%)'\n";
    for (auto& [mesh, methods] : by) {
        for (auto& [method, list] : methods) {
            std::ostringstream d;
            for (const Row* r : list)
                d << r->percent << " " << r->metro.mean / r->metro.diagonal << " " << r->seconds << " "
                  << r->metro.max / r->metro.diagonal << "\n";
            write_file_atomic(dir + "/" + mesh + "_" + method + ".dat", d.str());
        }
        for (int kind = 0; kind < 2; ++kind) {
            std::string png = mesh + (kind == 0 ? "_error.png" : "_time.png");
            pngs->push_back(dir + "/" + png);
            g << "set output '" << dir << "/" << png << "'\n";
            if (kind == 0)
                g << "set logscale y\nset format y '%.0e'\nset ylabel 'Metro mean error / bbox diagonal'\nset title '"
                  << mesh << ": mean geometric error vs simplification (cf. Figs. 10, 12)'\n";
            else
                g << "unset logscale y\nset format y '%g'\nset ylabel 'time to simplify (s)'\nset title '" << mesh
                  << ": processing time vs simplification (cf. Figs. 11, 13)'\n";
            g << "plot ";
            bool first = true;
            for (auto& [method, list] : methods) {
                g << (first ? "" : ", ") << "'" << dir << "/" << mesh << "_" << method
                  << ".dat' using 1:" << (kind == 0 ? 2 : 3) << " with linespoints title '" << method << "'"
                  << (method == "meshopt" ? " dashtype 2 linewidth 2" : "");
                first = false;
            }
            g << "\n";
        }
    }
    write_file_atomic(dir + "/plots.gp", g.str());
    return std::system(("gnuplot '" + dir + "/plots.gp'").c_str()) == 0;
}

std::string peer_table(const std::vector<Row>& rows) {
    std::ostringstream t;
    t << "| mesh | % | method | faces | Metro mean | Metro max | mean vs meshopt | folded | time (s) | time vs meshopt "
         "|\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Row& r : rows) {
        if (r.percent != 90 && r.percent != 95) continue;
        Measure m;
        if (parse_measure(r.method, &m) && int(m) >= kCanonicalMeasureCount) continue;
        const Row* peer = nullptr;
        for (const Row& q : rows)
            if (q.mesh == r.mesh && q.percent == r.percent && q.method == "meshopt") peer = &q;
        char line[512], error_ratio[32] = "", time_ratio[32] = "";
        double d = r.metro.diagonal;
        if (peer && peer->metro.mean > 0)
            std::snprintf(error_ratio, sizeof error_ratio, "%.3fx", r.metro.mean / peer->metro.mean);
        if (peer && peer->seconds > 0) std::snprintf(time_ratio, sizeof time_ratio, "%.1fx", r.seconds / peer->seconds);
        std::snprintf(line, sizeof line, "| %s | %.0f | %s | %zu | %.3e | %.3e | %s | %.2f %% | %.4f | %s |\n",
                      r.mesh.c_str(), r.percent, r.method.c_str(), r.faces, r.metro.mean / d, r.metro.max / d,
                      error_ratio, 100 * r.metro.folded_area, r.seconds, time_ratio);
        t << line;
    }
    t << "\nErrors relative to the original's bounding-box diagonal; `mean vs meshopt` is the mean error "
         "divided by meshopt_simplify's at the same triangle count (below 1: lodlab is closer); `time vs "
         "meshopt` is the time to simplify that far divided by meshopt_simplify's, measured in the same run; "
         "`folded` is the share of the output's area that faces away from the nearest original triangle. A "
         "mesh that cannot be simplified that far (locked vertices, many small pieces) shows its last level.\n";
    return t.str();
}

// ===========================================================================================
// 1b. Readings and agreement with the paper
// ===========================================================================================

const Row* find_row(const std::vector<Row>& rows, const std::string& mesh, const std::string& method, double p) {
    for (const Row& r : rows)
        if (r.mesh == mesh && r.method == method && r.percent == p) return &r;
    return nullptr;
}

double relative_mean(const Row& r) { return r.metro.mean / (r.metro.diagonal > 0 ? r.metro.diagonal : 1); }

// The seven vertex measures with `reading` standing in for its base measure.
std::vector<Measure> vertex_set(Measure reading) {
    std::vector<Measure> set;
    for (Measure m : kPaperOrder.at("cow")) // the seven, in any order
        set.push_back(m == measure_info(reading).base ? reading : m);
    return set;
}

// Kendall's tau-a between two orderings of the same items: (concordant - discordant) / pairs.
double kendall_tau(const std::vector<Measure>& a, const std::vector<Measure>& b) {
    auto pos = [](const std::vector<Measure>& v, Measure m) { return std::find(v.begin(), v.end(), m) - v.begin(); };
    int c = 0, d = 0;
    for (size_t i = 0; i < a.size(); ++i)
        for (size_t j = i + 1; j < a.size(); ++j) {
            long x = pos(b, a[i]) - pos(b, a[j]); // a ranks a[i] before a[j]
            (x < 0 ? c : d) += 1;
        }
    return double(c - d) / double(c + d);
}

std::string readings_table(const std::vector<Row>& rows) {
    std::ostringstream t;
    std::vector<Measure> readings = {Measure::DCLOD, Measure::DCLODPrinted, Measure::TCLOD,      Measure::TCLODPrinted,
                                     Measure::PVLOD, Measure::PVLODTheta,   Measure::PVLODCorner};
    t << "Metro mean error (relative to the diagonal) of each reading, and its rank among the seven vertex measures "
         "with it standing in for its base measure (1 = smoothest, 7 = roughest).\n\n";
    t << "| mesh | reading |";
    for (double p : kReadingPercents)
        t << " " << p << " % |";
    t << "\n|---|---|";
    for (size_t i = 0; i < kReadingPercents.size(); ++i)
        t << "---|";
    t << "\n";
    for (auto& [mesh, order] : kPaperOrder) {
        (void)order;
        if (!find_row(rows, mesh, "dclod", 90)) continue;
        for (Measure reading : readings) {
            t << "| " << mesh << " | " << measure_info(reading).name << " |";
            for (double p : kReadingPercents) {
                const Row* r = find_row(rows, mesh, measure_info(reading).name, p);
                if (!r) {
                    t << " |";
                    continue;
                }
                int rank = 1;
                for (Measure other : vertex_set(reading)) {
                    const Row* o = find_row(rows, mesh, measure_info(other).name, p);
                    if (other != reading && o && relative_mean(*o) < relative_mean(*r)) ++rank;
                }
                char cell[64];
                std::snprintf(cell, sizeof cell, " %.3e (%d) |", relative_mean(*r), rank);
                t << cell;
            }
            t << "\n";
        }
    }
    t << "\nAgreement with the paper's orderings (roughest to smoothest, Figs. 10 and 12): Kendall tau between "
         "lodlab's order of the seven vertex measures, by their Metro mean error averaged over 50, 80, 90 and 95 %, "
         "and the paper's (1: the same order, -1: reversed; 21 pairs).\n\n"
         "| mesh | reading | lodlab, roughest to smoothest | tau |\n|---|---|---|---|\n";
    for (auto& [mesh, paper] : kPaperOrder) {
        if (!find_row(rows, mesh, "dclod", 90)) continue;
        for (Measure reading : {Measure::DCLOD, Measure::DCLODPrinted, Measure::TCLODPrinted, Measure::PVLODTheta,
                                Measure::PVLODCorner}) {
            std::vector<Measure> set = vertex_set(reading);
            std::vector<std::pair<double, Measure>> score;
            for (Measure m : set) {
                double sum = 0;
                int n = 0;
                for (double p : kReadingPercents)
                    if (const Row* r = find_row(rows, mesh, measure_info(m).name, p)) sum += relative_mean(*r), ++n;
                score.push_back({n ? -sum / n : 0.0, m}); // roughest first
            }
            std::sort(score.begin(), score.end(), [](auto& x, auto& y) { return x.first < y.first; });
            std::vector<Measure> ours;
            std::string names;
            for (auto& [value, m] : score) {
                (void)value;
                ours.push_back(m);
                names += std::string(names.empty() ? "" : ", ") + measure_info(m).name;
            }
            // the paper's order, with the reading in its base's place
            std::vector<Measure> theirs;
            for (Measure m : paper)
                theirs.push_back(m == measure_info(reading).base ? reading : m);
            char cell[32];
            std::snprintf(cell, sizeof cell, "%+.3f", kendall_tau(ours, theirs));
            t << "| " << mesh << " | " << (reading == Measure::DCLOD ? "defaults" : measure_info(reading).name) << " | "
              << names << " | " << cell << " |\n";
        }
    }
    return t.str();
}

// The mesh with every coordinate moved by a uniform amount in [-scale, scale] times its bounding
// box's diagonal: the same surface for any practical purpose (1e-6 of the diagonal), a different
// sequence wherever two collapses were close in cost. The core's seedable generator, so that the
// copies are the same on every platform.
Mesh jittered(const Mesh& mesh, uint64_t seed, double scale) {
    double diagonal = bounding_box_diagonal(mesh.positions.data(), mesh.vertex_count());
    detail::Random random{seed};
    Mesh out = mesh;
    for (float& x : out.positions)
        x = float(double(x) + (2.0 * random.next() - 1.0) * scale * diagonal);
    return out;
}

// The fold budgets' cost in Metro mean error (within +2 % of the default's is the goal) against
// the default's own spread: the default and --fold-budget 0.8, with its
// penalty and without, on the mesh and on kJitterCopies copies jittered by 1e-6 of the diagonal,
// per method, at 90 and 95 %, each copy's levels measured against the mesh itself. A budget's
// excess is the ratio of its median Metro mean over the inputs to the default's, with a paired
// bootstrap interval: the budgets' outputs are a chaotic function of the order, and with 9 inputs
// a method's median moved by over 10 % between draws of the copies.
constexpr int kJitterCopies = 24;

std::string fold_noise_table(const std::string& name, const Mesh& mesh, size_t metro_samples) {
    MetroOptions mo;
    mo.samples = metro_samples;
    std::vector<Mesh> inputs = {mesh};
    for (int s = 1; s <= kJitterCopies; ++s)
        inputs.push_back(jittered(mesh, uint64_t(s), 1e-6));
    const size_t n = inputs.size();
    const double percents[2] = {90, 95};
    const double penalties[3] = {0, 0, SimplifyOptions().fold_penalty}; // (no budget, hard, penalty)
    std::ostringstream t;
    char cell[400];
    int within[2][3] = {}, past[2][3] = {};
    std::string outside[2][3]; // the methods not within +2 %
    double folded_worst[3] = {0, 0, 0};
    t << "\n| mesh | method | default at 90 %, spread | hard budget at 90 % | budget with penalty at 90 % | default "
         "at 95 %, spread | hard budget at 95 % | budget with penalty at 95 % |\n|---|---|---|---|---|---|---|---|\n";
    for (Measure m : kMethods) {
        // mean[setting][k][input], folded[setting][k][input]; every build is a serial run's
        std::vector<double> mean[3][2], folded[3][2];
        for (int setting = 0; setting < 3; ++setting)
            for (int k = 0; k < 2; ++k) {
                mean[setting][k].assign(n, 0.0);
                folded[setting][k].assign(n, 0.0);
            }
        parallel_for(3 * n, 0, [&](size_t job) {
            size_t setting = job / n, i = job % n;
            SimplifyOptions o;
            o.method = MethodDescriptor::single(m);
            o.fold_budget_percent = setting ? 0.8 : 0.0;
            o.fold_penalty = penalties[setting];
            ProgressiveSequence seq = build_sequence(inputs[i], o);
            for (int k = 0; k < 2; ++k) {
                MetroResult r = metro(mesh, extract_level(inputs[i], seq, seq.level_for_percent(percents[k])), mo);
                mean[setting][k][i] = r.mean;
                folded[setting][k][i] = r.folded_area;
            }
        });
        for (int setting = 0; setting < 3; ++setting)
            for (int k = 0; k < 2; ++k)
                for (double f : folded[setting][k])
                    folded_worst[setting] = std::max(folded_worst[setting], f);
        t << "| " << name << " | " << measure_info(m).name << " |";
        for (int k = 0; k < 2; ++k) {
            const std::vector<double>& d = mean[0][k];
            double d_med = median_of(d);
            std::snprintf(cell, sizeof cell, " %.3f–%.3f |", *std::min_element(d.begin(), d.end()) / d_med,
                          *std::max_element(d.begin(), d.end()) / d_med);
            t << cell;
            for (int setting = 1; setting < 3; ++setting) {
                RatioInterval r = median_ratio_interval(d, mean[setting][k]);
                bool clearly = r.low > 1.02;
                within[k][setting] += r.ratio <= 1.02;
                past[k][setting] += clearly;
                auto pct = [](double x) { return 100 * (x - 1); };
                if (r.ratio > 1.02) {
                    char excess[96];
                    std::snprintf(excess, sizeof excess, "%s%s %+.1f %% (%+.1f to %+.1f)",
                                  outside[k][setting].empty() ? "" : ", ", measure_info(m).name, pct(r.ratio),
                                  pct(r.low), pct(r.high));
                    outside[k][setting] += excess;
                }
                std::snprintf(cell, sizeof cell, " %+.1f %% (%+.1f to %+.1f)%s |", pct(r.ratio), pct(r.low),
                              pct(r.high), clearly ? " **past**" : "");
                t << cell;
            }
        }
        t << "\n";
    }
    for (int setting = 1; setting < 3; ++setting) {
        std::snprintf(cell, sizeof cell,
                      "\n%s, %s: the median over the %zu inputs is within +2 %% of the default's median for %d of %zu "
                      "methods at 90 %% and %d at 95 %%; past +2 %% with its whole interval for %d and %d; folded "
                      "at most %.2f %% (the default: %.2f %%).",
                      name.c_str(), setting == 1 ? "hard budget (`--fold-penalty 0`)" : "budget with its penalty", n,
                      within[0][setting], kMethods.size(), within[1][setting], past[0][setting], past[1][setting],
                      100 * folded_worst[setting], 100 * folded_worst[0]);
        t << cell << " Past +2 %: at 90 % " << (outside[0][setting].empty() ? "none" : outside[0][setting])
          << "; at 95 % " << (outside[1][setting].empty() ? "none" : outside[1][setting]) << ".\n";
    }
    return t.str();
}

// Folded output: the share of each output's area that faces away from the nearest
// original triangle, for the default legality and the three stricter criteria, beside meshopt;
// and what each costs in Metro mean error against the default, per method, at 90 and 95 %.
std::string folds_table(const std::vector<std::pair<std::string, Mesh>>& meshes, size_t metro_samples) {
    struct Setting {
        const char* name;
        double deviation;
        bool refuse;
        double budget;
        double penalty;
    };
    const double penalty = SimplifyOptions().fold_penalty;
    const Setting settings[] = {{"default", 0, false, 0, 0},
                                {"--max-deviation 90", 90, false, 0, 0},
                                {"--refuse-folds", 0, true, 0, 0},
                                {"--fold-budget 0.8 --fold-penalty 0", 0, false, 0.8, 0},
                                {"--fold-budget 0.8", 0, false, 0.8, penalty}};
    MetroOptions mo;
    mo.samples = metro_samples;
    std::ostringstream t;
    t << "| mesh | legality | reach bound | lowest reach | folded at 90 %, worst (median) | folded at 95 %, worst "
         "(median) | Metro mean vs default at 90 %, median (worst) | at 95 % |\n|---|---|---|---|---|---|---|---|\n";
    std::vector<const std::pair<std::string, Mesh>*> noisy; // closed, and the budget costs over 2 %
    for (auto& entry : meshes) {
        const auto& [name, mesh] = entry;
        const Classification classes = classify_vertices(mesh);
        const ReachBound bound = reach_bound(mesh, classes);
        std::vector<double> default_mean[2];
        for (const Setting& setting : settings) {
            std::vector<double> folded[2], ratio[2];
            double reach = 100;
            for (size_t i = 0; i < kMethods.size(); ++i) {
                SimplifyOptions o;
                o.method = MethodDescriptor::single(kMethods[i]);
                o.max_normal_deviation_degrees = setting.deviation;
                o.refuse_folds = setting.refuse;
                o.fold_budget_percent = setting.budget;
                o.fold_penalty = setting.penalty;
                ProgressiveSequence seq = build_sequence(mesh, o);
                reach = std::min(reach, 100.0 * double(seq.collapse_count()) / double(mesh.vertex_count()));
                for (int k = 0; k < 2; ++k) {
                    MetroResult r = metro_at(mesh, seq, k ? 95 : 90, mo);
                    folded[k].push_back(r.folded_area);
                    if (&setting == &settings[0]) default_mean[k].push_back(r.mean);
                    ratio[k].push_back(default_mean[k][i] > 0 ? r.mean / default_mean[k][i] : 1.0);
                }
            }
            auto worst = [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); };
            if (setting.budget > 0 && std::max(worst(ratio[0]), worst(ratio[1])) > 1.02 &&
                (noisy.empty() || noisy.back() != &entry) && classes.boundary_edge_count == 0)
                noisy.push_back(&entry);
            char line[400], allowed[32] = "";
            if (&setting == &settings[0]) std::snprintf(allowed, sizeof allowed, "%.1f %%", bound.max_percent);
            std::snprintf(
                line, sizeof line,
                "| %s | %s | %s | %.1f %% | %.2f %% (%.2f %%) | %.2f %% (%.2f %%) | %.3fx (%.3fx) | %.3fx (%.3fx) |\n",
                name.c_str(), setting.name, allowed, reach, 100 * worst(folded[0]), 100 * median_of(folded[0]),
                100 * worst(folded[1]), 100 * median_of(folded[1]), median_of(ratio[0]), worst(ratio[0]),
                median_of(ratio[1]), worst(ratio[1]));
            t << line;
        }
        // the peer at 10 % and 5 % of the triangles
        char line[320];
        double s;
        MetroResult p90 = metro(mesh, meshopt_to(mesh, mesh.triangle_count() / 10, &s), mo);
        MetroResult p95 = metro(mesh, meshopt_to(mesh, mesh.triangle_count() / 20, &s), mo);
        std::snprintf(line, sizeof line,
                      "| %s | meshopt (10 %% / 5 %% of the triangles) | | | %.2f %% | %.2f %% | | |\n", name.c_str(),
                      100 * p90.folded_area, 100 * p95.folded_area);
        t << line;
    }
    t << "\nEight methods each (the seven vertex measures and QEM); a mesh that cannot reach 90 or 95 % shows its "
         "last level. `reach bound`: the largest share of the vertices any method can remove under any legality "
         "(`lodlab info`: every piece keeps 4 vertices if closed, 3 if open, and every locked vertex stays). "
         "`folded`: the share of the output's area whose face points away from the nearest original "
         "triangle (`lodlab metro` prints it). `--max-deviation 90`: a normal cone per triangle; `--refuse-folds`: "
         "the nearest-input test at 4 points of every changed triangle; `--fold-budget 0.8 --fold-penalty 0`: a "
         "collapse that adds folded area is refused only when the engine's estimate of the folded share (36 "
         "jittered points a triangle) would pass 0.8 %; `--fold-budget 0.8`: the same, and once the share has "
         "passed a quarter of the budget a collapse that adds folded area goes back into the queue once, its cost "
         "raised in proportion to the share of the budget it would use (the default penalty, 16).\n";
    if (!noisy.empty()) {
        t << "\nThe budget's Metro cost on a closed mesh where it exceeds 2 %, against the default's own spread: the "
             "default, the hard budget (`--fold-budget 0.8 --fold-penalty 0`) and the budget with its penalty "
             "(`--fold-budget 0.8`) on the mesh and on "
          << kJitterCopies
          << " copies whose coordinates are jittered by up to 1e-6 of the diagonal, each level measured against the "
             "mesh itself. `spread`: the default's lowest and highest Metro mean over its median; a budget: its "
             "median over the default's, as an excess, with a 90 % paired bootstrap interval (4,000 rounds); "
             "`past`: the whole interval lies beyond +2 %.\n";
        for (const auto* entry : noisy) {
            std::fprintf(stderr, "folded area: %s, the budget against jittered copies\n", entry->first.c_str());
            t << fold_noise_table(entry->first, entry->second, metro_samples);
        }
    }
    return t.str();
}

// --schedule batched against the exact greedy, every method, at 90 and 95 %: Metro
// mean and engine time (CollapseTrace::seconds, median of 3) as ratios batched / exact.
std::string schedule_table(const std::vector<std::pair<std::string, Mesh>>& meshes, size_t metro_samples) {
    MetroOptions mo;
    mo.samples = metro_samples;
    std::ostringstream t;
    t << "| mesh | Metro mean at 90 %, batched / exact: median (worst, method) | at 95 % | engine time, batched / "
         "exact: median (range) |\n|---|---|---|---|\n";
    for (auto& [name, mesh] : meshes) {
        std::vector<double> r90, r95, time;
        std::string worst90, worst95;
        double w90 = 0, w95 = 0;
        for (Measure m : kMethods) {
            double mean[2][2], seconds[2];
            for (int b = 0; b < 2; ++b) {
                SimplifyOptions o;
                o.method = MethodDescriptor::single(m);
                o.schedule = b ? Schedule::Batched : Schedule::Exact;
                std::vector<double> secs;
                CollapseTrace trace;
                for (int r = 0; r < 3; ++r) {
                    trace = simplify(mesh, o);
                    secs.push_back(trace.seconds);
                }
                seconds[b] = median_of(secs);
                ProgressiveSequence seq = build_sequence(mesh, trace, o.method);
                mean[b][0] = metro_at(mesh, seq, 90, mo).mean;
                mean[b][1] = metro_at(mesh, seq, 95, mo).mean;
            }
            double a = mean[1][0] / mean[0][0], c = mean[1][1] / mean[0][1];
            r90.push_back(a);
            r95.push_back(c);
            time.push_back(seconds[1] / seconds[0]);
            if (a > w90) w90 = a, worst90 = measure_info(m).name;
            if (c > w95) w95 = c, worst95 = measure_info(m).name;
        }
        char line[320];
        std::snprintf(line, sizeof line, "| %s | %.3f (%.3f, %s) | %.3f (%.3f, %s) | %.2f (%.2f-%.2f) |\n",
                      name.c_str(), median_of(r90), w90, worst90.c_str(), median_of(r95), w95, worst95.c_str(),
                      median_of(time), *std::min_element(time.begin(), time.end()),
                      *std::max_element(time.begin(), time.end()));
        t << line;
    }
    t << "\nEight methods each (the seven vertex measures and QEM); goal: Metro mean <= 1.10x the exact schedule's "
         "at 90 and 95 %.\n";
    return t.str();
}

// A bare mesh made a textured one, for the attribute tables: area-weighted smooth normals,
// spherical texture coordinates about the centroid, with a seam where u wraps (the triangles that
// span it take u + 1 on their low side), as a simple unwrap does, and one material with `texture`
// (so that a peer that drops unused texture coordinates keeps them).
Mesh texturized(const Mesh& m, const std::string& texture) {
    RawMesh r;
    Material material;
    material.name = "texturized";
    material.base_color_texture = texture;
    r.materials.push_back(material);
    r.positions = m.positions;
    size_t nv = m.vertex_count(), nt = m.triangle_count();
    r.normals.assign(3 * nv, 0.0f);
    double centre[3] = {0, 0, 0};
    for (size_t i = 0; i < 3 * nv; ++i)
        centre[i % 3] += m.positions[i] / double(nv);
    std::vector<double> n(3 * nv, 0.0);
    for (size_t t = 0; t < nt; ++t) {
        const float* a = &m.positions[3 * size_t(m.indices[3 * t])];
        const float* b = &m.positions[3 * size_t(m.indices[3 * t + 1])];
        const float* c = &m.positions[3 * size_t(m.indices[3 * t + 2])];
        double e[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
        double f[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
        double x[3] = {e[1] * f[2] - e[2] * f[1], e[2] * f[0] - e[0] * f[2], e[0] * f[1] - e[1] * f[0]};
        for (int k = 0; k < 3; ++k)
            for (int q = 0; q < 3; ++q)
                n[3 * size_t(m.indices[3 * t + size_t(k)]) + size_t(q)] += x[q];
    }
    std::vector<double> u(nv), v(nv);
    const double pi = 3.14159265358979323846;
    for (size_t i = 0; i < nv; ++i) {
        double l = std::sqrt(n[3 * i] * n[3 * i] + n[3 * i + 1] * n[3 * i + 1] + n[3 * i + 2] * n[3 * i + 2]);
        for (int q = 0; q < 3; ++q)
            r.normals[3 * i + size_t(q)] = l > 0 ? float(n[3 * i + size_t(q)] / l) : 0.0f;
        double d[3] = {m.positions[3 * i] - centre[0], m.positions[3 * i + 1] - centre[1],
                       m.positions[3 * i + 2] - centre[2]};
        double radius = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        u[i] = std::atan2(d[2], d[0]) / (2 * pi) + 0.5;
        v[i] = radius > 0 ? std::acos(std::clamp(d[1] / radius, -1.0, 1.0)) / pi : 0.5;
    }
    r.face_materials.assign(nt, 0);
    for (size_t t = 0; t < nt; ++t) {
        r.face_offsets.push_back(uint32_t(3 * t));
        double lo = 1, hi = 0;
        for (int k = 0; k < 3; ++k) {
            lo = std::min(lo, u[m.indices[3 * t + size_t(k)]]);
            hi = std::max(hi, u[m.indices[3 * t + size_t(k)]]);
        }
        for (int k = 0; k < 3; ++k) {
            uint32_t i = m.indices[3 * t + size_t(k)];
            r.face_indices.push_back(i);
            r.face_normal_indices.push_back(i);
            double uu = u[i] + (hi - lo > 0.5 && u[i] < 0.5 ? 1.0 : 0.0);
            r.face_uv_indices.push_back(uint32_t(r.uvs.size() / 2));
            r.uvs.push_back(float(uu));
            r.uvs.push_back(float(v[i]));
        }
    }
    r.face_offsets.push_back(uint32_t(3 * nt));
    return filter_mesh(r, "texturized");
}

// The attribute term's weights (docs/attributes.md, costs): for each pair of weights (normals,
// texture coordinates), three methods' sequences at 50 % and 10 % of the triangles, measured by
// Metro's mean and the appearance deviation (lodlab/metro.h), each against weights (0, 0) at the
// same triangle count; the fold budget at its default, as users run it.
std::string attribute_table(const std::vector<std::pair<std::string, Mesh>>& meshes, size_t metro_samples,
                            std::string* detail) {
    const std::vector<std::pair<double, double>> weights = {{0, 0},     {0.3, 0},   {1, 0},   {0, 0.3}, {0, 1},
                                                            {0.1, 0.1}, {0.3, 0.3}, {1, 0.3}, {0.3, 1}, {1, 1}};
    const double shares[] = {0.5, 0.1};
    MetroOptions mo;
    mo.samples = metro_samples;
    struct Reading {
        bool reached = false;
        size_t triangles = 0;
        double mean = 0, normal = 0, normal95 = 0, uv = 0, uv95 = 0;
    };
    // readings[w][case], a case being (mesh, method, share)
    std::vector<std::vector<Reading>> readings(weights.size());
    std::vector<std::string> cases;
    for (auto& [name, mesh] : meshes)
        for (Measure m : {Measure::DCLOD, Measure::PVLOD, Measure::QEM}) {
            for (double share : shares)
                cases.push_back(name + " | " + measure_info(m).name + " | " + std::to_string(int(share * 100)) + " %");
            for (size_t wi = 0; wi < weights.size(); ++wi) {
                SimplifyOptions o;
                o.method = MethodDescriptor::single(m);
                o.fold_budget_percent = kDefaultFoldBudgetPercent;
                o.normal_weight = weights[wi].first;
                o.uv_weight = weights[wi].second;
                o.min_triangles = size_t(shares[1] * double(mesh.triangle_count()));
                CollapseTrace trace = simplify(mesh, o);
                ProgressiveSequence seq = build_sequence(mesh, trace, o.method);
                for (double share : shares) {
                    size_t target = size_t(share * double(mesh.triangle_count()));
                    size_t level = seq.level_for_faces(target);
                    Reading r;
                    r.triangles = seq.level_triangle_count(level);
                    r.reached = r.triangles <= target;
                    if (r.reached) {
                        Mesh lm = extract_level(mesh, seq, level);
                        MetroResult mr = metro(mesh, lm, mo);
                        AttributeDeviation ad = attribute_deviation(mesh, lm, 100000);
                        r.mean = mr.mean / mr.diagonal;
                        r.normal = ad.normal_mean_degrees;
                        r.normal95 = ad.normal_p95_degrees;
                        r.uv = ad.uv_mean;
                        r.uv95 = ad.uv_p95;
                    }
                    readings[wi].push_back(r);
                }
            }
        }
    std::ostringstream t;
    t << "| weights (normals, uv) | Metro mean | normal mean | normal 95 % | uv mean | uv 95 % | cases reached |\n"
         "|---|---|---|---|---|---|---|\n";
    for (size_t wi = 1; wi < weights.size(); ++wi) {
        std::vector<double> r[5];
        size_t reached = 0;
        for (size_t c = 0; c < cases.size(); ++c) {
            const Reading &x = readings[wi][c], &b = readings[0][c];
            reached += x.reached;
            if (!x.reached || !b.reached) continue;
            double num[5] = {x.mean, x.normal, x.normal95, x.uv, x.uv95};
            double den[5] = {b.mean, b.normal, b.normal95, b.uv, b.uv95};
            for (int k = 0; k < 5; ++k)
                if (den[k] > 0) r[k].push_back(num[k] / den[k]);
        }
        char line[300];
        std::snprintf(line, sizeof line, "| %g, %g | %.3f | %.3f | %.3f | %.3f | %.3f | %zu of %zu |\n",
                      weights[wi].first, weights[wi].second, r[0].empty() ? 0.0 : median_of(r[0]),
                      r[1].empty() ? 0.0 : median_of(r[1]), r[2].empty() ? 0.0 : median_of(r[2]),
                      r[3].empty() ? 0.0 : median_of(r[3]), r[4].empty() ? 0.0 : median_of(r[4]), reached,
                      cases.size());
        t << line;
    }
    t << "\nEach figure is the median, over the cases both reached, of the ratio to weights (0, 0) at the same "
         "triangle count; weights (0, 0) reached "
      << std::count_if(readings[0].begin(), readings[0].end(), [](const Reading& r) { return r.reached; }) << " of "
      << cases.size()
      << " cases. A case is a mesh, a method (DCLOD, PVLOD, QEM) and a level (50 % or 10 % of the triangles). The "
         "normal figures are the angle between the original's and the level's shading normals at the closest points "
         "of 100,000 samples on the original; the uv figures the distance of their texture coordinates (same "
         "material only). The cow and the bunny are the bare meshes given smooth normals and spherical texture "
         "coordinates with a seam (texturized() in bench.cpp); the spider is the file's own.\n";
    // per case: weights (0, 0) beside the commands' defaults
    std::ostringstream d;
    d << "| mesh | method | level | weights | triangles | Metro mean (of the diagonal) | normal mean / 95 % (deg) | "
         "uv mean / 95 % |\n|---|---|---|---|---|---|---|---|\n";
    for (size_t wi = 0; wi < weights.size(); ++wi) {
        if (wi != 0 && !(weights[wi].first == kDefaultNormalWeight && weights[wi].second == kDefaultUvWeight)) continue;
        for (size_t c = 0; c < cases.size(); ++c) {
            const Reading& x = readings[wi][c];
            char line[400];
            if (!x.reached)
                std::snprintf(line, sizeof line, "| %s | %g, %g | %zu (not reached) | | | |\n", cases[c].c_str(),
                              weights[wi].first, weights[wi].second, x.triangles);
            else
                std::snprintf(line, sizeof line, "| %s | %g, %g | %zu | %.3e | %.2f / %.1f | %.4f / %.4f |\n",
                              cases[c].c_str(), weights[wi].first, weights[wi].second, x.triangles, x.mean, x.normal,
                              x.normal95, x.uv, x.uv95);
            d << line;
        }
    }
    *detail = d.str();
    return t.str();
}

// Metro's sampling density: the sampled maximum with the default and with 10
// samples a face, each against a 2 M-sample run, on the 95 % outputs of the sweep's meshes.
std::string sampling_table(const std::vector<std::pair<std::string, Mesh>>& meshes) {
    std::ostringstream t;
    t << "| mesh | outputs | default max vs 2 M, worst | mean of it | 10 x faces max vs 2 M, worst | default mean vs 2 "
         "M, "
         "worst |\n|---|---|---|---|---|---|\n";
    for (auto& [name, mesh] : meshes) {
        double worst_default = 0, sum_default = 0, worst_sparse = 0, worst_mean = 0;
        int n = 0;
        for (Measure m : kMethods) {
            SimplifyOptions o;
            o.method = MethodDescriptor::single(m);
            ProgressiveSequence seq = build_sequence(mesh, o);
            Mesh out = extract_level(mesh, seq, seq.level_for_percent(95));
            MetroOptions dense, sparse;
            dense.samples = 2000000;
            sparse.samples = 10 * std::max(mesh.triangle_count(), out.triangle_count());
            MetroResult ref = metro(mesh, out, dense), def = metro(mesh, out), few = metro(mesh, out, sparse);
            double short_default = 1 - def.max / ref.max, short_sparse = 1 - few.max / ref.max;
            worst_default = std::max(worst_default, short_default);
            worst_sparse = std::max(worst_sparse, short_sparse);
            worst_mean = std::max(worst_mean, std::fabs(def.mean / ref.mean - 1));
            sum_default += short_default;
            ++n;
        }
        char line[256];
        std::snprintf(line, sizeof line, "| %s | %d (95 %%) | %.2f %% low | %.2f %% low | %.2f %% low | %.2f %% |\n",
                      name.c_str(), n, 100 * worst_default, 100 * sum_default / n, 100 * worst_sparse,
                      100 * worst_mean);
        t << line;
    }
    t << "\nDefault: max(1 M, 10 x faces) face samples per direction plus a quarter of that along the edges and "
         "every vertex; `lodlab metro` uses it, the sweep passes --metro-samples.\n";
    return t.str();
}

// ===========================================================================================
// 2. Speed (Google Benchmark)
// ===========================================================================================

class Capture : public benchmark::ConsoleReporter {
public:
    std::map<std::string, double> median_seconds;
    std::map<std::string, std::map<std::string, double>> counters;
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const Run& r : runs) {
            if (r.aggregate_name != "median") continue;
            std::string name = r.run_name.str(); // e.g. "BuildFull/dclod/iterations:1/real_time"
            median_seconds[name] = r.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(r.time_unit);
            for (auto& [k, c] : r.counters)
                counters[name][k] = c.value;
        }
        ConsoleReporter::ReportRuns(runs);
    }
};

// Subdivides every triangle into n^2 (uniform barycentric grid, shared edge points welded) and
// displaces every vertex by a smooth field of amplitude 1e-3 x the diagonal, so that the large
// mesh is not flat between the bunny's vertices.
Mesh subdivide(const Mesh& m, int n) {
    Mesh r;
    r.positions = m.positions;
    double diag = bounding_box_diagonal(m.positions.data(), m.vertex_count());
    std::unordered_map<uint64_t, uint32_t> edge_base;
    auto add = [&](double x, double y, double z) {
        r.positions.insert(r.positions.end(), {float(x), float(y), float(z)});
        return uint32_t(r.positions.size() / 3 - 1);
    };
    auto P = [&](uint32_t v, int k) { return double(m.positions[3 * size_t(v) + k]); };
    auto edge_point = [&](uint32_t p, uint32_t q, int k) { // k-th of n-1 points from p to q
        uint32_t lo = std::min(p, q), hi = std::max(p, q);
        uint64_t key = uint64_t(lo) << 32 | hi;
        auto it = edge_base.find(key);
        if (it == edge_base.end()) {
            uint32_t base = uint32_t(r.positions.size() / 3);
            for (int i = 1; i < n; ++i) {
                double t = double(i) / n;
                add(P(lo, 0) + t * (P(hi, 0) - P(lo, 0)), P(lo, 1) + t * (P(hi, 1) - P(lo, 1)),
                    P(lo, 2) + t * (P(hi, 2) - P(lo, 2)));
            }
            it = edge_base.emplace(key, base).first;
        }
        return it->second + uint32_t(p == lo ? k - 1 : n - 1 - k);
    };
    std::vector<uint32_t> id(size_t(n + 1) * (n + 1));
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        uint32_t a = m.indices[3 * t], b = m.indices[3 * t + 1], c = m.indices[3 * t + 2];
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i + j <= n; ++i) {
                uint32_t v;
                if (i == 0 && j == 0)
                    v = a;
                else if (i == n)
                    v = b;
                else if (j == n)
                    v = c;
                else if (j == 0)
                    v = edge_point(a, b, i);
                else if (i == 0)
                    v = edge_point(a, c, j);
                else if (i + j == n)
                    v = edge_point(b, c, j);
                else {
                    double u = double(i) / n, w = double(j) / n;
                    v = add(P(a, 0) + u * (P(b, 0) - P(a, 0)) + w * (P(c, 0) - P(a, 0)),
                            P(a, 1) + u * (P(b, 1) - P(a, 1)) + w * (P(c, 1) - P(a, 1)),
                            P(a, 2) + u * (P(b, 2) - P(a, 2)) + w * (P(c, 2) - P(a, 2)));
                }
                id[size_t(j) * (n + 1) + i] = v;
            }
        auto at = [&](int i, int j) { return id[size_t(j) * (n + 1) + i]; };
        for (int j = 0; j < n; ++j)
            for (int i = 0; i + j < n; ++i) {
                r.indices.insert(r.indices.end(), {at(i, j), at(i + 1, j), at(i, j + 1)});
                if (i + j < n - 1) r.indices.insert(r.indices.end(), {at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
            }
    }
    double f = 40.0 / diag, amp = 1e-3 * diag;
    for (size_t v = 0; v < r.vertex_count(); ++v) {
        float* p = &r.positions[3 * v];
        double x = p[0] * f, y = p[1] * f, z = p[2] * f;
        p[0] += float(amp * std::sin(x + 1.7 * std::sin(y)));
        p[1] += float(amp * std::sin(y + 1.3 * std::sin(z)));
        p[2] += float(amp * std::sin(z + 1.1 * std::sin(x)));
    }
    return r;
}

// Replay 100 % -> coarsest -> 100 % of `seq` as one benchmark, counting the collapse records
// touched (both must outlive the benchmark run).
void register_replay_sweep(const char* name, const Mesh& mesh, const ProgressiveSequence& seq) {
    benchmark::RegisterBenchmark(name,
                                 [&mesh, &seq](benchmark::State& st) {
                                     Replayer r(mesh, seq);
                                     size_t records = 0;
                                     for (auto _ : st) {
                                         records += r.set_level(seq.collapse_count());
                                         records += r.set_level(0);
                                         r.clear_dirty();
                                     }
                                     st.counters["records"] =
                                         benchmark::Counter(double(records), benchmark::Counter::kAvgIterations);
                                 })
        ->Unit(benchmark::kMicrosecond)
        ->UseRealTime();
}

// The peer timed beside a row: meshopt_simplify of the bunny to 5 %, three times right after the
// row's own run, the median. Each row's ratio is its median over that row's peer median, so a
// machine that slows or speeds up during the bench moves both sides of the ratio alike.
void time_peer_beside(benchmark::State& st, const Mesh& bunny) {
    st.PauseTiming();
    double s[3];
    for (double& x : s)
        benchmark::DoNotOptimize(meshopt_to(bunny, bunny.triangle_count() / 20, &x));
    std::sort(s, s + 3);
    st.counters["peer_s"] = s[1];
    st.ResumeTiming();
}

std::string speed_benchmarks(const Mesh& bunny, const Mesh& million, int repetitions, const std::string& filter) {
    // Full progressive sequence (engine + layout) per measure, and the peer's single call.
    for (Measure m : kMethods) {
        benchmark::RegisterBenchmark((std::string("BuildFull/") + measure_info(m).name).c_str(),
                                     [&bunny, m](benchmark::State& st) {
                                         SimplifyOptions o;
                                         o.method = MethodDescriptor::single(m);
                                         for (auto _ : st) {
                                             benchmark::DoNotOptimize(build_sequence(bunny, o));
                                             time_peer_beside(st, bunny);
                                         }
                                     })
            ->Unit(benchmark::kMillisecond)
            ->Iterations(1)
            ->UseRealTime();
    }
    // `lodlab build --methods M` as a user runs it: the commands' fold budget and attribute
    // weights, then the measured error at its default samples (app/lodlab/build.cpp), one thread;
    // the mesh is read beforehand, as the engine's figures are.
    for (Measure m : {kDefaultMeasure, Measure::PVLOD, Measure::QEM}) {
        benchmark::RegisterBenchmark((std::string("BuildAsShipped/") + measure_info(m).name).c_str(),
                                     [&bunny, m](benchmark::State& st) {
                                         SimplifyOptions o;
                                         o.method = MethodDescriptor::single(m);
                                         o.fold_budget_percent = kDefaultFoldBudgetPercent;
                                         o.normal_weight = kDefaultNormalWeight;
                                         o.uv_weight = kDefaultUvWeight;
                                         for (auto _ : st) {
                                             ProgressiveSequence seq = build_sequence(bunny, o);
                                             LevelErrorMeter meter(bunny, LevelErrorOptions{});
                                             measure_levels(meter, bunny, &seq);
                                             benchmark::DoNotOptimize(seq);
                                             time_peer_beside(st, bunny);
                                         }
                                     })
            ->Unit(benchmark::kMillisecond)
            ->Iterations(1)
            ->UseRealTime();
    }
    // The same with --schedule batched.
    for (Measure m : kMethods) {
        benchmark::RegisterBenchmark((std::string("BuildFullBatched/") + measure_info(m).name).c_str(),
                                     [&bunny, m](benchmark::State& st) {
                                         SimplifyOptions o;
                                         o.method = MethodDescriptor::single(m);
                                         o.schedule = Schedule::Batched;
                                         for (auto _ : st) {
                                             benchmark::DoNotOptimize(build_sequence(bunny, o));
                                             time_peer_beside(st, bunny);
                                         }
                                     })
            ->Unit(benchmark::kMillisecond)
            ->Iterations(1)
            ->UseRealTime();
    }
    benchmark::RegisterBenchmark("MeshoptSimplify5pct",
                                 [&bunny](benchmark::State& st) {
                                     for (auto _ : st) {
                                         double s;
                                         benchmark::DoNotOptimize(meshopt_to(bunny, bunny.triangle_count() / 20, &s));
                                     }
                                 })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();

    // All 8 canonical methods, as `lodlab build --methods all` builds them: one thread, and the
    // hardware's threads (<= 0.6 x the serial time on 2 cores).
    for (unsigned threads : {1u, default_thread_count()}) {
        benchmark::RegisterBenchmark(("BuildAll8/threads:" + std::to_string(threads)).c_str(),
                                     [&bunny, threads](benchmark::State& st) {
                                         for (auto _ : st) {
                                             std::vector<ProgressiveSequence> out(kMethods.size());
                                             parallel_for(kMethods.size(), threads, [&](size_t i) {
                                                 SimplifyOptions o;
                                                 o.method = MethodDescriptor::single(kMethods[kMethods.size() - 1 - i]);
                                                 out[i] = build_sequence(bunny, o);
                                             });
                                             benchmark::DoNotOptimize(out);
                                         }
                                     })
            ->Unit(benchmark::kMillisecond)
            ->Iterations(1)
            ->UseRealTime();
        if (default_thread_count() == 1) break;
    }

    // Replay: 100 % -> coarsest -> 100 %, per collapse record.
    SimplifyOptions o;
    ProgressiveSequence bunny_seq = build_sequence(bunny, o);
    register_replay_sweep("ReplaySweep/bunny", bunny, bunny_seq);

    // The same with attributes: the bunny given normals, texture coordinates and a seam
    // (texturized()), built as the commands build it; the replay updates the wedge indices too.
    Mesh textured = texturized(bunny, std::string(LODLAB_SOURCE_DIR) + "/assets/SpiderTex.jpg");
    SimplifyOptions to;
    to.fold_budget_percent = kDefaultFoldBudgetPercent;
    to.normal_weight = kDefaultNormalWeight;
    to.uv_weight = kDefaultUvWeight;
    ProgressiveSequence textured_seq = build_sequence(textured, to);
    register_replay_sweep("ReplaySweep/bunny_textured", textured, textured_seq);

    // A 1 % slider step (1 % of the vertices) on the ~1 M-triangle mesh, around 50 %.
    ProgressiveSequence million_seq = build_sequence(million, o);
    benchmark::RegisterBenchmark("SliderStep1pct/1M",
                                 [&million, &million_seq](benchmark::State& st) {
                                     Replayer r(million, million_seq);
                                     size_t a = million_seq.level_for_percent(50),
                                            b = million_seq.level_for_percent(51);
                                     r.set_level(a);
                                     bool up = true;
                                     for (auto _ : st) {
                                         r.set_level(up ? b : a);
                                         r.clear_dirty();
                                         up = !up;
                                     }
                                 })
        ->Unit(benchmark::kMicrosecond)
        ->UseRealTime();

    // The window's live blend (Viewer::want_blend): a weight moved, the blend built by the
    // window's queue with the window's options, on a mesh of 100,000 triangles (the bunny
    // subdivided 2 x 2, brought down by meshopt_simplify); timed from the change to the
    // sequence's hand-out (its levels on screen), and on to its measured error. Each iteration
    // is a blend not built before (the DCLOD weight steps by one).
    auto hundred = std::make_shared<const Mesh>(compacted(meshopt_to(subdivide(bunny, 2), 100000, nullptr)));
    int blend_step = 0;
    benchmark::RegisterBenchmark("LiveBlend/100k",
                                 [hundred, &blend_step, &bunny](benchmark::State& st) {
                                     lodapp::BuildQueue q;
                                     q.reset(hundred);
                                     double measured = 0;
                                     for (auto _ : st) {
                                         MethodDescriptor d;
                                         d.weights[size_t(Measure::DCLOD)] = float(45 + blend_step++ % 40);
                                         d.weights[size_t(Measure::TCLOD)] = 20;
                                         d.weights[size_t(Measure::VolLOD)] = 60;
                                         d.weights[size_t(Measure::PVLOD)] = 95;
                                         auto t0 = Clock::now();
                                         q.enqueue({d});
                                         while (q.take_finished().empty())
                                             std::this_thread::sleep_for(std::chrono::microseconds(200));
                                         st.SetIterationTime(seconds_since(t0));
                                         while (q.busy())
                                             std::this_thread::sleep_for(std::chrono::microseconds(200));
                                         measured = seconds_since(t0);
                                         time_peer_beside(st, bunny);
                                     }
                                     st.counters["measured_s"] = measured;
                                     st.counters["triangles"] = double(hundred->triangle_count());
                                 })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1)
        ->UseManualTime();

    std::vector<std::string> args = {"lodlab_bench", "--benchmark_repetitions=" + std::to_string(repetitions),
                                     "--benchmark_report_aggregates_only=true"};
    if (!filter.empty()) args.push_back("--benchmark_filter=" + filter);
    std::vector<char*> argv;
    for (std::string& a : args)
        argv.push_back(a.data());
    int argc = int(argv.size());
    benchmark::Initialize(&argc, argv.data());
    // A parallel figure is quoted only when the cores were free before and after the runs
    // (bench_stats.h, CoreCheck): on a shared machine a busy core makes the serial reference slow
    // and the ratio flattering, or the parallel run slow.
    CoreCheck cores_before = check_free_cores(default_thread_count());
    Capture capture;
    benchmark::RunSpecifiedBenchmarks(&capture);
    CoreCheck cores_after = check_free_cores(default_thread_count());
    benchmark::Shutdown();

    std::ostringstream t;
    const double alone = capture.median_seconds["MeshoptSimplify5pct/real_time"];
    // A row's ratio: its median over the median of the peer timed beside it (time_peer_beside);
    // the peer's own run where a row has none.
    double peer_low = INFINITY, peer_high = 0;
    auto ratio_of = [&](const std::string& key, double seconds) {
        auto c = capture.counters.find(key);
        double peer = alone;
        if (c != capture.counters.end() && c->second.count("peer_s") && c->second["peer_s"] > 0) {
            peer = c->second["peer_s"];
            peer_low = std::min(peer_low, peer), peer_high = std::max(peer_high, peer);
        }
        return peer > 0 ? seconds / peer : 0.0;
    };
    std::ostringstream rows;
    char line[512];
    for (Measure m : kMethods) {
        std::string key = std::string("BuildFull/") + measure_info(m).name + "/iterations:1/real_time";
        auto it = capture.median_seconds.find(key);
        if (it == capture.median_seconds.end()) continue;
        double ratio = ratio_of(key, it->second);
        double target = m == Measure::QEM ? 6.0 : 4.0; // the exact schedule's targets (docs/results.md)
        std::snprintf(line, sizeof line, "| full sequence, %s | %.1f ms | %.2f | <= %.1f %s |\n", measure_info(m).name,
                      it->second * 1e3, ratio, target, ratio <= target ? "met" : "**not met**");
        rows << line;
    }
    for (Measure m : {kDefaultMeasure, Measure::PVLOD, Measure::QEM}) {
        std::string key = std::string("BuildAsShipped/") + measure_info(m).name + "/iterations:1/real_time";
        auto it = capture.median_seconds.find(key);
        if (it == capture.median_seconds.end()) continue;
        double ratio = ratio_of(key, it->second);
        double target = m == Measure::QEM ? 5.0 : 4.0; // the targets for the build as shipped
        std::snprintf(line, sizeof line,
                      "| `lodlab build --methods %s` as shipped (fold budget, measured error) | %.1f ms | %.2f | <= "
                      "%.1f %s |\n",
                      measure_info(m).name, it->second * 1e3, ratio, target, ratio <= target ? "met" : "**not met**");
        rows << line;
    }
    for (Measure m : kMethods) {
        std::string key = std::string("BuildFullBatched/") + measure_info(m).name + "/iterations:1/real_time";
        auto it = capture.median_seconds.find(key);
        if (it == capture.median_seconds.end()) continue;
        double ratio = ratio_of(key, it->second);
        std::snprintf(line, sizeof line, "| full sequence, %s, `--schedule batched` | %.1f ms | %.2f | <= 1.0 %s |\n",
                      measure_info(m).name, it->second * 1e3, ratio, ratio <= 1.0 ? "met" : "**not met**");
        rows << line;
    }
    auto serial = capture.median_seconds.find("BuildAll8/threads:1/iterations:1/real_time");
    auto pooled = capture.median_seconds.find("BuildAll8/threads:" + std::to_string(default_thread_count()) +
                                              "/iterations:1/real_time");
    if (serial != capture.median_seconds.end() && pooled != capture.median_seconds.end() && pooled != serial) {
        double ratio = pooled->second / serial->second;
        const double share = std::min(cores_before.min_share(), cores_after.min_share());
        if (cores_before.free() && cores_after.free())
            std::snprintf(line, sizeof line,
                          "| all 8 methods on %u threads (1 thread: %.0f ms; the cores were free: a spin loop ran "
                          "at %.2f of one thread's rate on each) | %.0f ms | | <= 0.6 x 1 thread: %.2f %s |\n",
                          default_thread_count(), serial->second * 1e3, share, pooled->second * 1e3, ratio,
                          ratio <= 0.6 ? "met" : "**not met**");
        else
            std::snprintf(line, sizeof line,
                          "| all 8 methods on %u threads | not quoted: a core was busy (a spin loop ran at %.2f of "
                          "one thread's rate on %u threads at once) | | <= 0.6 x 1 thread: not measured |\n",
                          default_thread_count(), share, default_thread_count());
        rows << line;
    }
    auto replay = capture.counters.find("ReplaySweep/bunny/real_time");
    if (replay != capture.counters.end() && replay->second["records"] > 0) {
        double ns = capture.median_seconds["ReplaySweep/bunny/real_time"] * 1e9 / replay->second["records"];
        std::snprintf(line, sizeof line,
                      "| replay 100 %% -> coarsest -> 100 %% | %.1f ns per record | | <= 20 ns %s |\n", ns,
                      ns <= 20 ? "met" : "**not met**");
        rows << line;
    }
    auto textured_replay = capture.counters.find("ReplaySweep/bunny_textured/real_time");
    if (textured_replay != capture.counters.end() && textured_replay->second["records"] > 0) {
        double sweep = capture.median_seconds["ReplaySweep/bunny_textured/real_time"];
        double ns = sweep * 1e9 / textured_replay->second["records"];
        std::snprintf(line, sizeof line,
                      "| the same with attributes (the bunny texturized: %zu wedges) | %.1f ns per record, %.2f ms "
                      "a sweep both ways | | <= 20 ns %s |\n",
                      textured.wedges.count(), ns, sweep * 1e3, ns <= 20 ? "met" : "**not met**");
        rows << line;
    }
    auto live = capture.median_seconds.find("LiveBlend/100k/iterations:1/manual_time");
    if (live != capture.median_seconds.end()) {
        std::map<std::string, double>& c = capture.counters["LiveBlend/100k/iterations:1/manual_time"];
        std::snprintf(line, sizeof line,
                      "| live blend: a weight moved -> the new blend's levels on screen, %.0f triangles (its measured "
                      "error %.0f ms after the change) | %.0f ms | %.2f | <= 100 ms %s |\n",
                      c["triangles"], c["measured_s"] * 1e3, live->second * 1e3,
                      ratio_of("LiveBlend/100k/iterations:1/manual_time", live->second),
                      live->second <= 0.1 ? "met" : "**not met**");
        rows << line;
    }
    auto step = capture.median_seconds.find("SliderStep1pct/1M/real_time");
    if (step != capture.median_seconds.end()) {
        std::snprintf(line, sizeof line, "| 1 %% slider step, %zu triangles | %.3f ms | | <= 0.5 ms %s |\n",
                      million.triangle_count(), step->second * 1e3, step->second <= 5e-4 ? "met" : "**not met**");
        rows << line;
    }
    t << "| benchmark (bunny, " << bunny.triangle_count()
      << " triangles) | median | vs meshopt_simplify to 5 %, timed beside it | target |\n"
      << "|---|---|---|---|\n";
    if (peer_high > 0)
        std::snprintf(line, sizeof line,
                      "| meshopt_simplify to 5 %% (alone; beside the rows: %.1f to %.1f ms) | %.1f ms | 1.00 | |\n",
                      peer_low * 1e3, peer_high * 1e3, alone * 1e3);
    else
        std::snprintf(line, sizeof line, "| meshopt_simplify to 5 %% | %.1f ms | 1.00 | |\n", alone * 1e3);
    t << line << rows.str();
    return t.str();
}

// ===========================================================================================
// 3. Scale: `lodlab build` as a child process
// ===========================================================================================

struct ChildRun {
    int status = -1;
    double seconds = 0;
    long max_rss_kb = 0;
};

ChildRun run_child(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    std::vector<std::string> copy = args;
    for (std::string& a : copy)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    ChildRun r;
    pid_t pid;
    auto t0 = Clock::now();
    if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return r;
    int status = 0;
    struct rusage usage {};
    wait4(pid, &status, 0, &usage);
    r.seconds = seconds_since(t0);
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.max_rss_kb = usage.ru_maxrss;
    return r;
}

// ===========================================================================================
// 4. Automatic LOD: the measured error, and the field scene through lodview
// ===========================================================================================

// What the measured error costs and how close it comes: per method, the build and measuring
// times, the estimate's ratio to the measured Hausdorff distance, and the measured distance
// against a 1 M-sample Metro run at every other measured level.
std::string level_error_table(const std::vector<std::pair<std::string, Mesh>>& meshes) {
    std::ostringstream t;
    t << "| mesh | method | measured levels | build s | measuring s | estimate / measured, median (range) | measured / "
         "1 M-sample Metro, median (range) |\n|---|---|---|---|---|---|---|\n";
    for (auto& [name, mesh] : meshes) {
        LevelErrorMeter meter(mesh);
        double diagonal = bounding_box_diagonal(mesh.positions.data(), mesh.vertex_count());
        std::vector<double> all_dense;
        for (Measure m : kMethods) {
            SimplifyOptions o;
            o.method = MethodDescriptor::single(m);
            ProgressiveSequence seq = build_sequence(mesh, o);
            auto t0 = Clock::now();
            measure_levels(meter, mesh, &seq);
            double measuring = seconds_since(t0);
            std::vector<double> ratio, dense;
            for (size_t j = 0; j < seq.measured_levels.size(); ++j) {
                size_t level = seq.measured_levels[j];
                if (seq.measured_max[j] > 0) ratio.push_back(seq.level_deviation(level) / seq.measured_max[j]);
                if (j % 2 == 1 || j + 1 == seq.measured_levels.size()) {
                    MetroOptions mo;
                    mo.samples = 1000000;
                    MetroResult r = metro(mesh, extract_level(mesh, seq, level), mo);
                    if (r.max > 0) dense.push_back(seq.measured_max[j] * diagonal / r.max);
                }
            }
            all_dense.insert(all_dense.end(), dense.begin(), dense.end());
            char line[320];
            std::snprintf(line, sizeof line, "| %s | %s | %zu | %.3f | %.3f | %.1f (%.1f-%.1f) | %.3f (%.3f-%.3f) |\n",
                          name.c_str(), measure_info(m).name, seq.measured_levels.size(), seq.build_seconds, measuring,
                          median_of(ratio), *std::min_element(ratio.begin(), ratio.end()),
                          *std::max_element(ratio.begin(), ratio.end()), median_of(dense),
                          *std::min_element(dense.begin(), dense.end()), *std::max_element(dense.begin(), dense.end()));
            t << line;
        }
        char line[200];
        std::snprintf(line, sizeof line, "| %s | all | | | | | %.3f (%.3f-%.3f) |\n", name.c_str(),
                      median_of(all_dense), *std::min_element(all_dense.begin(), all_dense.end()),
                      *std::max_element(all_dense.begin(), all_dense.end()));
        t << line;
    }
    t << "\nMeasured: Metro's sampled symmetric Hausdorff distance at the levels whose triangle counts fall by 2, "
         "10,000 face samples a level (lod::LevelErrorOptions). A sampled maximum is never above the true one.\n";
    return t.str();
}

// Runs a command and returns its standard output ("" when it fails).
std::string command_output(const std::string& command) {
    std::string out;
    FILE* f = popen(command.c_str(), "r");
    if (!f) return out;
    char buf[4096];
    for (size_t n; (n = fread(buf, 1, sizeof buf, f)) > 0;)
        out.append(buf, n);
    return pclose(f) == 0 ? out : std::string();
}

// A top-level number of lodview's JSON output (NaN when it is missing or the output is not JSON).
double json_number(const std::string& json, const std::string& key) {
    lodapp::JsonValue j = lodapp::JsonValue::parse(json, nullptr, false);
    return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}

// Textured assets beside gltfpack (meshoptimizer's glTF pipeline): Debian's 0.18 and the current
// release from npm (run with node), if installed. For each target share of the triangles,
// gltfpack -si (which keeps seams and may stop early) and -si -sa (which reaches the target by
// welding across them), each without quantization (-noq) so that its positions and texture
// coordinates are read as written; lodlab's default measure, then DCLOD, VolLOD, PVLOD and QEM, with the commands'
// defaults at the target and at the triangle count the newest gltfpack -si reached (the first level at or under it).
// Each output against the input: the reach (triangles over the target), Metro's mean (of the diagonal), the appearance
// deviation and the triangles that span two texture charts.
std::string gltfpack_table(const std::vector<std::pair<std::string, Mesh>>& meshes, const std::string& dir,
                           size_t metro_samples) {
    std::vector<std::pair<std::string, std::string>> tools; // label, command
    if (!command_output("command -v gltfpack").empty()) {
        tools.emplace_back("gltfpack 0.18 (Debian)", "gltfpack");
    }
    const char* npm_env = std::getenv("LODLAB_NPM_DIR");
    std::string npm = npm_env && *npm_env ? npm_env : LODLAB_NPM_DIR;
    std::string cli = npm + "/node_modules/gltfpack/cli.js";
    if (std::ifstream(cli).good()) {
        std::string version =
            command_output("node -p \"require('" + npm + "/node_modules/gltfpack/package.json').version\"");
        while (!version.empty() && std::isspace(static_cast<unsigned char>(version.back())))
            version.pop_back();
        tools.emplace_back("gltfpack " + version + " (npm)", "node '" + cli + "'");
    }
    if (tools.empty())
        return "gltfpack is not installed (Debian package gltfpack; npm gltfpack, scripts/bootstrap.sh bench).\n";
    MetroOptions mo;
    mo.samples = metro_samples;
    // The render error: lodview draws the input and the output with one camera in the input's
    // frame from the six axis views (docs/viewer.md, the appearance error).
    const std::string lodview = lodapp::executable_dir() + "/lodview";
    const bool can_render = access(lodview.c_str(), X_OK) == 0;
    auto render_rmse = [&](const std::string& original, const std::string& level) {
        std::string json = command_output("'" + lodview + "' --headless '" + level + "' --reference-mesh '" + original +
                                          "' --size 256x256 --supersample 2 --json 2>/dev/null");
        return json_number(json, "rmse");
    };
    std::ostringstream t;
    t << "| mesh | target | tool | triangles | reach | Metro mean | render RMSE | normal mean / 95 % (deg) | uv mean / "
         "95 % | triangles across charts |\n|---|---|---|---|---|---|---|---|---|---|\n";
    struct Errors {
        double metro = NAN, rmse = NAN;
        size_t broken = 0;
    };
    auto row = [&](const std::string& mesh, double share, const std::string& tool, const Mesh& original,
                   const std::string& original_file, const Mesh* level, const std::string& level_file,
                   size_t triangles) {
        char line[640];
        Errors e;
        const double target = share * double(original.triangle_count());
        if (!level) {
            std::snprintf(line, sizeof line, "| %s | %g %% | %s | %zu (stops above) | %.2f | | | | | |\n", mesh.c_str(),
                          100 * share, tool.c_str(), triangles, double(triangles) / target);
        } else {
            MetroResult mr = metro(original, *level, mo);
            AttributeDeviation ad = attribute_deviation(original, *level, 100000);
            SeamIntegrity si = seam_integrity(original, *level);
            e.metro = mr.mean / mr.diagonal;
            e.broken = si.broken;
            char uv[64] = "none written", seams[64] = "", rmse[32] = "no lodview";
            if (can_render) {
                e.rmse = render_rmse(original_file, level_file);
                std::snprintf(rmse, sizeof rmse, std::isnan(e.rmse) ? "lodview failed" : "%.4f", e.rmse);
            }
            if (ad.uv_samples) std::snprintf(uv, sizeof uv, "%.4f / %.4f", ad.uv_mean, ad.uv_p95);
            if (si.checked || si.unmatched)
                std::snprintf(seams, sizeof seams, "%zu%s", si.broken,
                              si.unmatched ? (" (" + std::to_string(si.unmatched) + " unmatched)").c_str() : "");
            std::snprintf(line, sizeof line, "| %s | %g %% | %s | %zu | %.2f | %.3e | %s | %.2f / %.1f%s | %s | %s |\n",
                          mesh.c_str(), 100 * share, tool.c_str(), level->triangle_count(),
                          double(level->triangle_count()) / target, e.metro, rmse, ad.normal_mean_degrees,
                          ad.normal_p95_degrees, ad.shading_normals ? "" : " (no normals written: face normals)", uv,
                          seams);
        }
        t << line;
        return e;
    };
    // the goal's cases: lodlab's default measure at the newest gltfpack -si's count against it
    struct Case {
        std::string name;
        Errors lodlab, peer;
        bool stops_above = false; ///< lodlab's levels stop above gltfpack's count: not met
    };
    const std::vector<Measure> methods_of_table = {Measure::DCLOD, Measure::VolLOD, Measure::PVLOD, Measure::QEM};
    std::vector<std::vector<Case>> cases_of(methods_of_table.size()); // per method of the table
    // the goal's cases are the commands' default's, lod::default_measure of each mesh
    std::vector<Case> default_cases;
    std::vector<std::string> default_names;
    Measure default_of_mesh = kDefaultMeasure;
    auto add_case = [&](size_t k, Case c) {
        if (methods_of_table[k] == default_of_mesh) default_cases.push_back(c);
        cases_of[k].push_back(std::move(c));
    };
    for (size_t i = 0; i < meshes.size(); ++i) {
        const std::string& name = meshes[i].first;
        // every tool starts from the OBJ the peers read (its decimals are the input's bits, which
        // the seam check compares)
        std::string in = dir + "/gltfpack_in_" + std::to_string(i) + ".obj";
        write_mesh(in, meshes[i].second);
        const Mesh mesh = read_mesh(in);
        default_of_mesh = default_measure(mesh);
        default_names.push_back(name + ": " + measure_info(default_of_mesh).label);
        std::vector<ProgressiveSequence> seqs;
        const std::vector<Measure>& methods = methods_of_table;
        for (Measure m : methods) {
            SimplifyOptions o;
            o.method = MethodDescriptor::single(m);
            o.fold_budget_percent = kDefaultFoldBudgetPercent;
            o.normal_weight = kDefaultNormalWeight;
            o.uv_weight = kDefaultUvWeight;
            // below the table's coarsest target, and below where gltfpack stops around it
            o.min_triangles = size_t(0.08 * double(mesh.triangle_count()));
            seqs.push_back(build_sequence(mesh, simplify(mesh, o), o.method));
        }
        // Each tool's render is compared with its own full-resolution conversion, so that a
        // reading of the materials (gltfpack drops an MTL's Kd under its map_Kd, which the MTL
        // format multiplies) is not counted as the simplification's error.
        std::vector<std::string> references;
        for (size_t k = 0; k < tools.size(); ++k) {
            std::string ref = dir + "/gltfpack_full_" + std::to_string(k) + ".glb";
            std::string cmd = tools[k].second + " -noq -i '" + in + "' -o '" + ref + "' >/dev/null 2>&1 && echo ok";
            references.push_back(command_output(cmd).find("ok") != std::string::npos ? ref : in);
        }
        for (double share : {0.5, 0.25, 0.1}) {
            size_t reached = 0;
            Errors newest;
            for (size_t tk = 0; tk < tools.size(); ++tk)
                for (const char* flags : {"", " -sa"}) {
                    const std::string &label = tools[tk].first, &command = tools[tk].second;
                    std::string out = dir + "/gltfpack_out.glb";
                    char ratio[32];
                    std::snprintf(ratio, sizeof ratio, "%g", share);
                    std::string cmd = command + " -noq -si " + std::string(ratio) + flags + " -i '" + in + "' -o '" +
                                      out + "' >/dev/null 2>&1 && echo ok";
                    std::string tool = label + " -si" + flags;
                    if (command_output(cmd).find("ok") == std::string::npos) {
                        t << "| " << name << " | " << 100 * share << " % | " << tool << " | failed | | | | | | |\n";
                        continue;
                    }
                    Mesh g = read_mesh(out);
                    Errors e = row(name, share, tool, mesh, references[tk], &g, out, g.triangle_count());
                    if (!*flags) { // the last tool's: the newest
                        reached = g.triangle_count();
                        newest = e;
                    }
                }
            // lodlab at the count gltfpack -si reached, and at the target itself
            size_t target = size_t(share * double(mesh.triangle_count()));
            for (size_t k = 0; k < methods.size(); ++k) {
                const ProgressiveSequence& seq = seqs[k];
                const size_t counts[2] = {target, reached};
                for (int c = 0; c < 2; ++c) {
                    size_t count = counts[c];
                    if (count == 0 || (c == 1 && target == reached)) continue;
                    size_t level = seq.level_for_faces(count);
                    std::string tool = std::string("lodlab ") + measure_info(methods[k]).name +
                                       (c == 0 ? " at the target" : " at gltfpack's count");
                    if (seq.level_triangle_count(level) > count) {
                        row(name, share, tool, mesh, in, nullptr, "", seq.level_triangle_count(level));
                        // a case of the goal all the same: lodlab stops above gltfpack's count
                        if ((c == 1 || target == reached) && reached)
                            add_case(k,
                                     {name + " at " + std::to_string(int(100 * share)) + " %", Errors{}, newest, true});
                        continue;
                    }
                    Mesh lm = extract_level(mesh, seq, level);
                    std::string level_file = dir + "/lodlab_level.glb";
                    if (can_render) write_mesh(level_file, lm);
                    Errors e = row(name, share, tool, mesh, in, &lm, level_file, lm.triangle_count());
                    if ((c == 1 || target == reached) && reached)
                        add_case(k, {name + " at " + std::to_string(int(100 * share)) + " %", e, newest});
                }
            }
        }
    }
    if (!default_cases.empty()) {
        // the goal: at or below the newest gltfpack on both errors, seams intact
        const std::vector<Case>& cases = default_cases;
        size_t metro_ok = 0, rmse_ok = 0, both = 0, seams = 0, rendered = 0, stops = 0;
        for (const Case& c : cases) {
            // a NaN (not measured, or lodlab stopped above) compares false: not met
            bool m = c.lodlab.metro <= c.peer.metro, r = c.lodlab.rmse <= c.peer.rmse;
            metro_ok += m;
            rendered += !std::isnan(c.lodlab.rmse) && !std::isnan(c.peer.rmse);
            rmse_ok += r;
            both += m && r;
            stops += c.stops_above;
            seams += !c.stops_above && c.lodlab.broken == 0;
        }
        std::string defaults;
        for (const std::string& d : default_names)
            defaults += (defaults.empty() ? "" : ", ") + d;
        t << "\nlodlab's default (lod::default_measure; " << defaults << ") at the triangle count of "
          << tools.back().first << " -si, against it, in " << cases.size() << " cases: Metro mean at or below in "
          << metro_ok << ", render RMSE at or below in " << rmse_ok << " (of " << rendered << " rendered), both in "
          << both << " (goal: 80 %); lodlab stops above gltfpack's count in " << stops << "; seams intact in " << seams
          << " of the " << cases.size() - stops << " levels written.\n";
        // the other methods, counted the same way
        t << "\nThe same count for each of lodlab's methods:";
        for (size_t k = 0; k < cases_of.size(); ++k) {
            size_t n = 0, ok = 0, intact = 0, written = 0;
            for (const Case& c : cases_of[k]) {
                ++n;
                ok += c.lodlab.metro <= c.peer.metro && c.lodlab.rmse <= c.peer.rmse;
                written += !c.stops_above;
                intact += !c.stops_above && c.lodlab.broken == 0;
            }
            t << (k > 0 ? ";" : "") << " " << measure_info(methods_of_table[k]).label << " both in " << ok << " of "
              << n << ", seams intact in " << intact << " of " << written;
        }
        t << ".\n";
    }
    t << "\nReach: the triangles written over the triangles asked for. Metro mean relative to the diagonal; the "
         "normal and uv figures as in the attribute table (uv only where both triangles show the same image); where a "
         "tool wrote no "
         "normals, both sides' face normals are compared. Triangles across charts: output triangles whose three "
         "corners (position and texture coordinate, bit for bit) lie in no common texture chart of the input "
         "(lod::seam_integrity); render RMSE: lodview's appearance error (textured, the file's normals; 256 x 256, "
         "2 x 2 samples a pixel, six axis views in the input's frame, over the pixels either covers, 0..1), each "
         "tool's output against its own conversion of the input at full resolution (gltfpack without -si); a corner "
         "that is no corner of the input is counted as unmatched. The texturized "
         "meshes carry one material with the spider's body texture. gltfpack's -sa welds across seams to reach the "
         "target; lodlab never crosses a seam and reports where its levels stop above a target.\n";
    return t.str();
}

// Level transitions along a camera path (lodview --headless --scene field --path): the share of
// the covered pixels that differ from full resolution and the popping, per frame, with level
// changes at once and with geomorphs, in one run.
std::string transition_table(const std::vector<std::string>& meshes, int frames) {
    std::string lodview = lodapp::executable_dir() + "/lodview";
    std::ostringstream t;
    t << "A fly-through of " << frames
      << " frames at 60 frames a second (`lodview --headless --scene field --mesh M --auto-lod on --reference --path "
      << frames
      << " --lod-error E --transition T --json`), 10 x 10 instances at 640x480, tau = 1 px. Per frame: the covered "
         "pixels that differ from the full-resolution frame by more than 8/255, and the popping: the pixels that the "
         "frame's level changes alone change (the same camera drawn with the levels of the frame before). Means and "
         "maxima over the path.\n\n"
         "| field | LOD error | transition | triangles per covered pixel | differing, mean | differing, max | "
         "popping, mean | popping, max | frame (ms, median) |\n|---|---|---|---|---|---|---|---|---|\n";
    const std::pair<const char*, const char*> settings[] = {{"measured", "none"},
                                                            {"measured", "geomorph"},
                                                            {"measured", "crossfade"},
                                                            {"appearance", "none"},
                                                            {"appearance", "geomorph"}};
    for (const std::string& mesh : meshes)
        for (auto [source, transition] : settings) {
            // the appearance-aware selection with the shading its normal deviation is measured for
            std::string shading = std::string(source) == "appearance" ? " --smooth --normals base" : "";
            std::string out = command_output("'" + lodview + "' --headless --scene field --mesh '" + mesh +
                                             "' --auto-lod on --reference --json --path " + std::to_string(frames) +
                                             " --lod-error " + source + " --transition " + transition + shading);
            if (out.empty()) {
                t << "| " << stem(mesh) << " | " << source << " | " << transition << " | lodview failed | | | | | |\n";
                continue;
            }
            char line[320];
            std::snprintf(line, sizeof line,
                          "| %s | %s%s | %s | %.2f | %.2f %% | %.2f %% | %.3f %% | %.3f %% | %.1f |\n",
                          stem(mesh).c_str(), source, shading.empty() ? "" : " (smooth, base normals)", transition,
                          json_number(out, "triangles_per_covered_pixel"), 100 * json_number(out, "differing_mean"),
                          100 * json_number(out, "differing_max"), 100 * json_number(out, "popping_mean"),
                          100 * json_number(out, "popping_max"), json_number(out, "frame_ms_median"));
            t << line;
        }
    t << "\nGoal with geomorphs: popping at most 0.1 % of the covered pixels in every frame. A transition takes "
         "250 ms (15 frames).\n";
    return t.str();
}

// The shading options in the field (docs/viewer.md, baked normal map): at tau = 1 and 0.5 px with
// the measured error, the covered pixels that differ from the full-resolution frame when every level is drawn
// flat, smooth with its own normals, smooth with the full resolution's, with the file's normals
// (the appearance), and with the baked normal map; `meshes`: a name and a file.
std::string shading_table(const std::vector<std::pair<std::string, std::string>>& meshes) {
    std::string lodview = lodapp::executable_dir() + "/lodview";
    std::ostringstream t;
    t << "The 10 x 10 field at 640x480, automatic LOD with the measured error (`lodview --headless --scene field "
         "--mesh M --auto-lod on --frames 3 --reference --json --tau T` and the shading's options), one sample a "
         "pixel; each frame against the full-resolution frame drawn the same way without the map. The cow and the "
         "bunny are given smooth normals and spherical texture coordinates (texturized() in bench.cpp) and no image, "
         "so that what differs is the shading; the spider keeps its textures. Overlap: the share of the baked map's "
         "covered texels that two charts hold (left off the map: those pixels keep the level's own normals).\n\n"
         "| field | shading | tau (px) | triangles per covered pixel | differing | map overlap |\n"
         "|---|---|---|---|---|---|\n";
    struct Option {
        const char* name;
        const char* args;
        const char* tau;
    };
    const Option options[] = {{"flat", "--shading plain", "1"},
                              {"smooth, the level's normals", "--shading plain --smooth", "1"},
                              {"smooth, full-resolution normals", "--shading plain --smooth --normals base", "1"},
                              {"the file's normals", "", "1"},
                              {"baked normal map", "--normal-map", "1"},
                              {"the file's normals", "", "0.5"},
                              {"baked normal map", "--normal-map", "0.5"}};
    for (const auto& [name, file] : meshes)
        for (const Option& o : options) {
            std::string out =
                command_output("'" + lodview + "' --headless --scene field --mesh '" + file +
                               "' --auto-lod on --frames 3 --reference --json --tau " + o.tau + " " + o.args);
            if (out.empty()) {
                t << "| " << name << " | " << o.name << " | " << o.tau << " | lodview failed | | |\n";
                continue;
            }
            const bool mapped = std::string(o.args) == "--normal-map";
            char overlap[32] = "";
            if (mapped) std::snprintf(overlap, sizeof overlap, "%.1f %%", 100 * json_number(out, "normal_map_overlap"));
            char line[320];
            std::snprintf(line, sizeof line, "| %s | %s | %s | %.2f | %.2f %% | %s |\n", name.c_str(), o.name, o.tau,
                          json_number(out, "triangles_per_covered_pixel"),
                          100 * json_number(out, "differing_pixels_fraction"), overlap);
            t << line;
        }
    t << "\nGoal at tau = 1 px: <= 1.5 triangles per covered pixel and <= 1 % of the covered pixels differing by more "
         "than 8/255.\n";
    return t.str();
}

// The 10 x 10 field at 640x480 (lodview --headless --scene field): triangles per
// covered pixel and the share of covered pixels that differ from full resolution, with one
// sample a pixel and with 4 x 4, for each per-level error and a few tolerances.
std::string field_table(const std::vector<std::string>& meshes) {
    std::string lodview = lodapp::executable_dir() + "/lodview";
    std::ostringstream t;
    t << "| field | LOD error | tau (px) | triangles | per covered pixel | differing, 1 sample a pixel | differing, 4 "
         "x 4 "
         "samples |\n|---|---|---|---|---|---|---|\n";
    struct Setting {
        const char* source;
        const char* tau;
        const char* budget;
    };
    const Setting settings[] = {{"estimate", "1", ""},   {"estimate", "2", ""},      {"measured", "1", ""},
                                {"measured", "0.5", ""}, {"measured", "0.35", ""},   {"measured", "0.25", ""},
                                {"mean", "1", ""},       {"measured", "1", "100000"}};
    std::ostringstream summary;
    for (const std::string& mesh : meshes) {
        std::map<std::string, std::pair<double, std::string>> best; // source -> lowest per-pixel within 1 %
        for (const Setting& s : settings) {
            std::string base = "'" + lodview + "' --headless --scene field --mesh '" + mesh +
                               "' --auto-lod on --frames 3 --reference --json --lod-error " + s.source + " --tau " +
                               s.tau + (*s.budget ? std::string(" --budget ") + s.budget : std::string());
            std::string one = command_output(base), four = command_output(base + " --supersample 4");
            if (one.empty() || four.empty()) {
                t << "| " << stem(mesh) << " | " << s.source << " | lodview failed | | | | |\n";
                continue;
            }
            double per_pixel = json_number(one, "triangles_per_covered_pixel");
            double d1 = json_number(one, "differing_pixels_fraction"),
                   d4 = json_number(four, "differing_pixels_fraction");
            char tau[64];
            if (*s.budget)
                std::snprintf(tau, sizeof tau, "budget %s (tau -> %.2f)", s.budget, json_number(one, "tau_used"));
            else
                std::snprintf(tau, sizeof tau, "%s", s.tau);
            char line[320];
            std::snprintf(line, sizeof line, "| %s | %s | %s | %.0f | %.2f | %.2f %% | %.2f %% |\n", stem(mesh).c_str(),
                          s.source, tau, json_number(one, "triangles_drawn"), per_pixel, 100 * d1, 100 * d4);
            t << line;
            if (!*s.budget && d4 <= 0.01) {
                auto& b = best[s.source];
                if (b.second.empty() || per_pixel < b.first) b = {per_pixel, s.tau};
            }
        }
        summary << "- " << stem(mesh) << ": lowest triangles per covered pixel with at most 1 % differing (4 x 4):";
        for (auto& [source, b] : best)
            summary << " " << source << " " << std::to_string(b.first).substr(0, 4) << " (tau " << b.second << ")";
        summary << "\n";
    }
    t << "\n"
      << summary.str()
      << "\nGoal at tau = 1 px: <= 1.5 triangles per covered pixel and <= 1 % of the covered pixels "
         "differing by more than 8/255.\n";
    return t.str();
}

// Reading: the same ~1.1 M-triangle mesh written as OFF, OBJ and PLY (lodlab's writers: text
// OFF and OBJ, binary PLY), and read back by read_mesh, CPU time, median of 3. Each read runs in
// a child process of its own (fork), so that it starts as a user's command does: a read in this
// process would find the heap of the reads before it already in memory (the PLY read took 0.16 s
// after the OBJ read that way, and 0.35 s as a process of its own).
std::string reading_table(const Mesh& million, const std::string& dir, bool keep) {
    std::ostringstream t;
    t << "The Stanford bunny (assets/stanford_bunny.obj) subdivided to " << million.triangle_count()
      << " triangles, written by lodlab (OFF and OBJ as text, PLY as binary) and read back by `read_mesh` (the "
         "parse and the noise filter: welding, degenerate and duplicate triangles), each read in a process of "
         "its own (forked), its CPU time, user and system, median of 3.\n\n"
         "| format | triangles | file | read (CPU s) | MB/s |\n|---|---|---|---|---|\n";
    for (const char* format : {"off", "obj", "ply"}) {
        std::string path = dir + "/reading_1m." + format;
        write_mesh(path, million);
        struct stat st {};
        stat(path.c_str(), &st);
        std::vector<double> times;
        size_t tris = 0;
        for (int r = 0; r < 3; ++r) {
            int fds[2];
            if (pipe(fds) != 0) break;
            pid_t pid = fork();
            if (pid == 0) {
                close(fds[0]);
                uint64_t n = 0;
                try {
                    n = read_mesh(path).triangle_count();
                } catch (...) {
                }
                ssize_t ignored = write(fds[1], &n, sizeof n);
                (void)ignored;
                _exit(0);
            }
            close(fds[1]);
            uint64_t n = 0;
            if (pid > 0 && read(fds[0], &n, sizeof n) == ssize_t(sizeof n)) tris = size_t(n);
            close(fds[0]);
            rusage ru{};
            int status = 0;
            if (pid > 0 && wait4(pid, &status, 0, &ru) == pid)
                times.push_back(double(ru.ru_utime.tv_sec) + 1e-6 * double(ru.ru_utime.tv_usec) +
                                double(ru.ru_stime.tv_sec) + 1e-6 * double(ru.ru_stime.tv_usec));
        }
        if (times.size() < 3 || tris == 0) {
            t << "| " << format << " | the read failed | | | |\n";
        } else {
            std::sort(times.begin(), times.end());
            char line[256];
            std::snprintf(line, sizeof line, "| %s | %zu | %.1f MB | %.2f | %.0f |\n", format, tris,
                          double(st.st_size) / 1e6, times[1], double(st.st_size) / 1e6 / times[1]);
            t << line;
        }
        if (!keep) std::remove(path.c_str());
    }
    t << "\nGoal: each format read in at most 0.5 s of CPU. The OBJ is parsed by tinyobjloader (Debian's "
         "libtinyobjloader-dev) through its callback interface; its own line reading and number parsing take "
         "about 0.4 s of it (docs/formats.md).\n";
    return t.str();
}

// The bytes per input triangle of the .lodseq that `lodlab build IN --methods M` writes, as
// shipped (measured error included), for each method on each mesh.
std::string lodseq_size_table(const std::vector<std::string>& meshes, const std::string& dir) {
    std::string lodlab = lodapp::executable_dir() + "/lodlab";
    std::ostringstream t;
    t << "\n`.lodseq` bytes per input triangle, as `lodlab build IN -o OUT --methods M` writes it (the base mesh, "
         "with its attributes when it has them, one sequence and its measured error), and the base mesh alone (the "
         "file without its sequences):\n\n| mesh | triangles | base mesh alone |";
    for (int m = 0; m < kCanonicalMeasureCount; ++m)
        t << " " << measure_info(Measure(m)).name << " |";
    t << "\n|---|---|---|";
    for (int m = 0; m < kCanonicalMeasureCount; ++m)
        t << "---|";
    t << "\n";
    double worst = 0, worst_attributes = 0;
    for (const std::string& path : meshes) {
        LodFile base;
        base.base = read_mesh(path, &base.filter);
        const size_t tris = base.base.triangle_count();
        const bool attributes = base.base.has_attributes();
        char cell[64];
        std::snprintf(cell, sizeof cell, " %.1f B |", double(encode_lodseq(base).size()) / double(tris));
        t << "| " << stem(path) << (attributes ? " (with attributes)" : "") << " | " << tris << " |" << cell;
        for (int m = 0; m < kCanonicalMeasureCount; ++m) {
            std::string seq = dir + "/size.lodseq";
            ChildRun r = run_child({lodlab, "build", path, "--methods", measure_info(Measure(m)).name, "-o", seq});
            struct stat st {};
            if (r.status != 0 || stat(seq.c_str(), &st) != 0) {
                std::snprintf(cell, sizeof cell, " failed |");
            } else {
                double per = double(st.st_size) / double(tris);
                double& w = attributes ? worst_attributes : worst;
                w = std::max(w, per);
                std::snprintf(cell, sizeof cell, " %.1f B |", per);
            }
            t << cell;
            std::remove(seq.c_str());
        }
        t << "\n";
    }
    char line[512];
    std::snprintf(line, sizeof line,
                  "\nGoal: at most 40 B a triangle for every method. Bare geometry: the largest is %.1f B (%s). "
                  "With attributes: the largest is %.1f B (%s); the base mesh's wedges (each vertex's normals, "
                  "texture coordinates and materials) are the file's own values, stored once.\n",
                  worst, worst <= 40 ? "met" : "**not met**", worst_attributes,
                  worst_attributes <= 40 ? "met" : "**not met**");
    t << line;
    return t.str();
}

std::string scale_table(const Mesh& bunny, const std::string& dir, bool large, bool keep) {
    std::string lodlab = lodapp::executable_dir() + "/lodlab";
    std::ostringstream t;
    t << "| mesh | triangles | `lodlab build --methods` | time | peak memory | per triangle | .lodseq per triangle |\n"
         "|---|---|---|---|---|---|---|\n";
    double first_seconds = 0;
    size_t first_tris = 0;
    std::vector<int> factors = {4};
    if (large) factors.push_back(12);
    for (int n : factors) {
        Mesh big = subdivide(bunny, n);
        std::string ply = dir + "/bunny_x" + std::to_string(n * n) + ".ply";
        std::string seq = dir + "/bunny_x" + std::to_string(n * n) + ".lodseq";
        write_mesh(ply, big);
        size_t tris = big.triangle_count();
        big = Mesh(); // the child should not compete with us for memory
        ChildRun r;
        // dclod at every size; QEM, which also stores each collapse's new position, on the first
        for (const char* method : {"dclod", "qem"}) {
            if (std::string(method) == "qem" && first_tris != 0) break;
            std::fprintf(stderr, "  lodlab build --methods %s on %zu triangles ...\n", method, tris);
            ChildRun run = run_child({lodlab, "build", ply, "--methods", method, "-o", seq});
            if (std::string(method) == "dclod") r = run;
            struct stat st {};
            stat(seq.c_str(), &st);
            char line[512];
            std::snprintf(line, sizeof line, "| bunny x%d | %zu | %s | %.1f s%s | %.0f MiB | %.0f B | %.1f B |\n",
                          n * n, tris, method, run.seconds, run.status == 0 ? "" : " (failed)",
                          double(run.max_rss_kb) / 1024.0, double(run.max_rss_kb) * 1024.0 / double(tris),
                          double(st.st_size) / double(tris));
            t << line;
        }
        char line[512];
        if (first_tris == 0) {
            first_tris = tris;
            first_seconds = r.seconds;
        } else {
            double ratio = r.seconds / first_seconds, tri_ratio = double(tris) / double(first_tris);
            double nlogn = tri_ratio * std::log(double(tris)) / std::log(double(first_tris));
            std::snprintf(
                line, sizeof line,
                "\nTime ratio %.2f for %.2fx the triangles (n log n would give %.2f; target <= 12 for 10x).\n", ratio,
                tri_ratio, nlogn);
            t << line;
        }
        if (!keep) std::remove(ply.c_str());
        std::remove(seq.c_str());
    }
    return t.str();
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"lodlab bench: the paper's experiments beside meshoptimizer, and the speed figures"};
    std::vector<std::string> meshes;
    std::string out = "bench-results";
    std::string percents_text = "10,15,20,25,30,35,40,45,50,55,60,65,70,75,80,85,90,95";
    std::string filter;
    int repetitions = 5;
    size_t metro_samples = kDefaultSweepMetroSamples;
    bool no_sweep = false, no_speed = false, no_scale = false, large = true, no_figure = false, keep = false;
    bool no_sampling = false, no_folds = false, no_schedule = false, no_lod = false, no_attributes = false,
         no_gltfpack = false, no_transitions = false, no_reading = false, no_shading = false;
    app.add_option("--mesh", meshes,
                   "Meshes for the sweep (default: assets/cow.off, assets/stanford_bunny.obj with its holes, and "
                   "the fetched closed bunny)");
    app.add_option("--metro-samples", metro_samples, "Face samples per direction for the sweep's Metro runs")
        ->check(CLI::Range(1000, 100000000));
    app.add_flag("--no-sampling", no_sampling, "Skip the Metro sampling-density table");
    app.add_flag("--no-folds", no_folds, "Skip the folded-area table");
    app.add_flag("--no-attributes", no_attributes, "Skip the attribute-weight table");
    app.add_flag("--no-gltfpack", no_gltfpack, "Skip the table of textured assets beside gltfpack");
    app.add_flag("--no-schedule", no_schedule, "Skip the exact/batched schedule table");
    app.add_flag("--no-lod", no_lod, "Skip the automatic-LOD tables (measured error, lodview's field scene)");
    app.add_flag("--no-reading", no_reading, "Skip the reading table (OFF, OBJ and PLY of ~1.1 M triangles)");
    app.add_flag("--no-shading", no_shading,
                 "Skip the table of shading options in the field (flat, smooth, the file's normals, a baked normal "
                 "map)");
    app.add_flag("--no-transitions", no_transitions,
                 "Skip the level-transition table (lodview's field along a camera path, geomorphs or none)");
    app.add_option("--out", out, "Directory for the CSV, plots and tables");
    app.add_option("--percents", percents_text, "Comma list of percentages of vertices removed");
    app.add_option("--repetitions", repetitions, "Google Benchmark repetitions (median reported)")
        ->check(CLI::Range(1, 50));
    app.add_option("--benchmark-filter", filter, "Regex of the speed benchmarks to run");
    app.add_flag("--no-sweep", no_sweep, "Skip the quality/time sweep");
    app.add_flag("--no-speed", no_speed, "Skip the speed benchmarks");
    app.add_flag("--no-scale", no_scale, "Skip the 1 M / 10 M triangle builds");
    app.add_flag("!--no-10m", large, "Skip the 10 M triangle build only");
    app.add_flag("--no-figure", no_figure, "Skip the Fig. 14 grid");
    app.add_flag("--keep-meshes", keep, "Keep the generated 1 M / 10 M triangle files in --out");
    lodapp::add_version_flag(app, "lodlab bench");
    int exit_code = 0;
    if (!lodapp::parse_command_line(app, argc, argv, &exit_code)) return exit_code;
    return lodapp::run_reporting_errors("lodlab bench", [&] {
        std::vector<double> percents;
        std::stringstream ps(percents_text);
        for (std::string item; std::getline(ps, item, ',');) {
            char* end = nullptr;
            double p = std::strtod(item.c_str(), &end);
            if (end == item.c_str() || *end || !(p >= 0 && p <= 100)) {
                std::fprintf(stderr, "lodlab bench: bad percentage '%s'\n", item.c_str());
                return 2;
            }
            percents.push_back(p);
        }
        std::string root = LODLAB_SOURCE_DIR;
        std::string bunny_path = std::string(LODLAB_BINARY_DIR) + "/meshes/bunny.obj";
        if (meshes.empty()) meshes = {root + "/assets/cow.off", root + "/assets/stanford_bunny.obj", bunny_path};
        for (const std::string& m : meshes)
            if (access(m.c_str(), R_OK) != 0) {
                std::fprintf(stderr, "%s: missing (scripts/fetch-meshes.sh fetches the bunny)\n", m.c_str());
                return 1;
            }
        mkdir(out.c_str(), 0755);
        // The bench reproduces the paper: every run below is the paper's plain reading, with no
        // fold budget (the commands default to lod::kDefaultFoldBudgetPercent) and back faces
        // dropped as duplicates, unless a table names its settings.
        std::string report =
            "Every table reproduces the paper as it reads it: no fold budget (the commands keep the folded share "
            "under 1 % by default; here `--fold-budget off`) and back faces dropped as duplicates "
            "(`--double-sided drop`), unless a table names its own settings.\n\n";
        if (!no_sweep) {
            std::vector<Row> rows;
            std::vector<std::pair<std::string, Mesh>> loaded, all_loaded;
            for (const std::string& m : meshes) {
                std::fprintf(stderr, "sweep: %s\n", m.c_str());
                Mesh mesh = read_mesh(m, nullptr, kPaperFilter);
                std::vector<Row> r = sweep(m, mesh, percents, metro_samples);
                rows.insert(rows.end(), r.begin(), r.end());
                if (kPaperOrder.count(stem(m))) loaded.emplace_back(stem(m), mesh);
                all_loaded.emplace_back(stem(m), std::move(mesh));
            }
            write_csv(out + "/sweep.csv", rows);
            std::vector<std::string> pngs;
            bool plotted = plot(out, rows, &pngs);
            std::string table = peer_table(rows);
            write_file_atomic(out + "/peer_table.md", table);
            report += "## Quality and time at 90 % and 95 %\n\n" + table + "\n";
            std::string readings = readings_table(rows);
            write_file_atomic(out + "/readings.md", readings);
            report += "## Readings and agreement with the paper\n\n" + readings + "\n";
            if (!no_schedule) {
                std::fprintf(stderr, "schedules\n");
                std::string schedules = schedule_table(all_loaded, metro_samples);
                write_file_atomic(out + "/schedule.md", schedules);
                report += "## Exact and batched schedules\n\n" + schedules + "\n";
            }
            if (!no_sampling) {
                std::fprintf(stderr, "metro sampling density\n");
                std::string sampling = sampling_table(loaded);
                write_file_atomic(out + "/metro_sampling.md", sampling);
                report += "## Metro sampling\n\n" + sampling + "\n";
            }
            std::printf("wrote %s/sweep.csv, %s/peer_table.md%s\n", out.c_str(), out.c_str(),
                        plotted ? (", and " + std::to_string(pngs.size()) + " plots").c_str()
                                : " (gnuplot failed: no plots)");
        }
        if (!no_folds) {
            std::fprintf(stderr, "folded area\n");
            std::vector<std::pair<std::string, Mesh>> fold_meshes;
            for (const char* extra : {"bunny_holes.ply", "spider.obj"})
                fold_meshes.emplace_back(stem(extra), read_mesh(root + "/assets/" + extra, nullptr, kPaperFilter));
            for (const std::string& m : meshes)
                fold_meshes.emplace_back(stem(m), read_mesh(m, nullptr, kPaperFilter));
            std::string folds = folds_table(fold_meshes, metro_samples);
            write_file_atomic(out + "/folds.md", folds);
            report += "## Folded area\n\n" + folds + "\n";
        }
        // the textured corpus of the attribute tables: the spider, and the cow and the bunny given
        // normals and texture coordinates (texturized())
        std::vector<std::pair<std::string, Mesh>> textured;
        if (!no_attributes || !no_gltfpack) {
            textured.emplace_back("spider", read_mesh(root + "/assets/spider.obj"));
            const std::string texture = root + "/assets/SpiderTex.jpg";
            textured.emplace_back("cow, texturized", texturized(read_mesh(root + "/assets/cow.off"), texture));
            textured.emplace_back("stanford_bunny, texturized",
                                  texturized(read_mesh(root + "/assets/stanford_bunny.obj"), texture));
        }
        if (!no_gltfpack) {
            std::fprintf(stderr, "textured assets beside gltfpack\n");
            // and the glTF samples scripts/fetch-meshes.sh fetches, each read as one mesh in
            // world space (what gltfpack reads from the OBJ the table writes)
            std::vector<std::pair<std::string, Mesh>> corpus = textured;
            const std::string fetched = std::string(LODLAB_BINARY_DIR) + "/meshes/textured/";
            for (const char* sample : {"ClearCoatTest/ClearCoatTest.gltf", "2CylinderEngine.glb"})
                if (access((fetched + sample).c_str(), R_OK) == 0)
                    corpus.emplace_back(stem(sample), read_mesh(fetched + sample));
                else
                    std::fprintf(stderr, "%s%s: missing (scripts/fetch-meshes.sh fetches it)\n", fetched.c_str(),
                                 sample);
            std::string peers = gltfpack_table(corpus, out, metro_samples);
            write_file_atomic(out + "/gltfpack.md", peers);
            report += "## Textured assets beside gltfpack\n\n" + peers + "\n";
        }
        if (!no_attributes) {
            std::fprintf(stderr, "attribute weights\n");
            std::string detail;
            std::string table = attribute_table(textured, metro_samples, &detail);
            write_file_atomic(out + "/attributes.md", table + "\n" + detail);
            report += "## Attribute weights\n\n" + table +
                      "\nEach case with weights (0, 0) and with the commands' "
                      "defaults:\n\n" +
                      detail + "\n";
        }
        if (!no_reading) { // the committed bunny: no fetched mesh needed
            std::fprintf(stderr, "reading\n");
            Mesh holes = read_mesh(root + "/assets/stanford_bunny.obj", nullptr, kPaperFilter);
            std::string table = reading_table(subdivide(holes, 4), out, keep);
            write_file_atomic(out + "/reading.md", table);
            report += "## Reading\n\n" + table + "\n";
        }
        if (!no_speed || !no_scale) {
            if (access(bunny_path.c_str(), R_OK) != 0) {
                std::fprintf(stderr, "%s: missing (scripts/fetch-meshes.sh fetches it)\n", bunny_path.c_str());
                return 1;
            }
            Mesh bunny = read_mesh(bunny_path, nullptr, kPaperFilter);
            if (!no_speed) {
                Mesh million = subdivide(bunny, 4);
                std::string table = speed_benchmarks(bunny, million, repetitions, filter);
                write_file_atomic(out + "/speed.md", table);
                report += "## Speed\n\n" + table +
                          "\nEach ratio is the row's median over the median of meshopt_simplify timed right after "
                          "the row's own run in each repetition (three calls, their median), so that a machine "
                          "that slows during the bench slows both sides alike; the first row is the peer's own "
                          "run.\n";
            }
            if (!no_scale) {
                std::string table =
                    scale_table(bunny, out, large, keep) +
                    lodseq_size_table({root + "/assets/stanford_bunny.obj", root + "/assets/spider.obj"}, out);
                write_file_atomic(out + "/scale.md", table);
                report += "## Scale\n\n" + table + "\n";
            }
        }
        std::string lodview = lodapp::executable_dir() + "/lodview";
        if (!no_lod) {
            std::fprintf(stderr, "measured error per level\n");
            std::vector<std::pair<std::string, Mesh>> lod_meshes;
            for (const char* m : {"cow.off", "stanford_bunny.obj"})
                lod_meshes.emplace_back(stem(m), read_mesh(root + "/assets/" + m, nullptr, kPaperFilter));
            std::string table = level_error_table(lod_meshes);
            write_file_atomic(out + "/level_error.md", table);
            report += "## Measured error per level\n\n" + table + "\n";
            if (access(lodview.c_str(), X_OK) == 0) {
                std::fprintf(stderr, "field scene\n");
                std::string field = field_table({root + "/assets/cow.off", root + "/assets/stanford_bunny.obj"});
                write_file_atomic(out + "/field.md", field);
                report += "## Automatic LOD in the field scene\n\n" + field + "\n";
            }
        }
        if (!no_transitions && access(lodview.c_str(), X_OK) == 0) {
            std::fprintf(stderr, "level transitions\n");
            std::string table = transition_table(
                {root + "/assets/cow.off", root + "/assets/stanford_bunny.obj", root + "/assets/spider.obj"}, 120);
            write_file_atomic(out + "/transitions.md", table);
            report += "## Level transitions along a camera path\n\n" + table + "\n";
        }
        if (!no_shading && access(lodview.c_str(), X_OK) == 0) {
            std::fprintf(stderr, "shading options\n");
            // the cow and the bunny texturized without an image, written where the bench writes
            std::vector<std::pair<std::string, std::string>> shaded;
            for (const char* m : {"cow.off", "stanford_bunny.obj"}) {
                const std::string file = out + "/" + stem(m) + "_texturized.obj";
                write_mesh(file, texturized(read_mesh(root + "/assets/" + m), ""));
                shaded.emplace_back(stem(m) + ", texturized", file);
            }
            shaded.emplace_back("spider", root + "/assets/spider.obj");
            std::string table = shading_table(shaded);
            write_file_atomic(out + "/shading.md", table);
            report += "## Shading options in the field\n\n" + table + "\n";
        }
        if (!no_figure && access(lodview.c_str(), X_OK) == 0) {
            ChildRun r = run_child({lodview, "--headless", "--mesh", root + "/assets/cow.off", "--compare",
                                    "fmlod,melod,fmslod,dclod,tclod,vollod,pvlod,qem", "--views", "all", "--percent",
                                    "95", "--size", "200x150", "--out", out + "/fig14_cow.png"});
            report +=
                std::string("\nFig. 14 grid: ") + (r.status == 0 ? out + "/fig14_cow.png" : "lodview failed") + "\n";
        }
        write_file_atomic(out + "/report.md", report);
        std::printf("%s", report.c_str());
        return 0;
    });
}
