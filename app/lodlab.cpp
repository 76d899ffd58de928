// lodlab: the command-line face of the core (simplify, build, extract, info, metro, menu).
//
// Exit codes: 0 success, 1 bad input (one line "FILE: problem" on stderr, no output file),
// 2 usage error.
#include "cli_main.h"
#include "cli_support.h"
#include "lodlab/io.h"
#include "lodlab/level_error.h"
#include "lodlab/lodseq.h"
#include "lodlab/mesh.h"
#include "lodlab/metro.h"
#include "lodlab/parallel.h"
#include "lodlab/sequence.h"
#include "lodlab/simplify.h"

#include <CLI/CLI.hpp>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <sstream>
#include <unistd.h>

using namespace lod;
using lodapp::Json;
using lodapp::JsonValue;
using lodapp::MultiProgress;
using lodapp::Progress;

namespace {

using lodapp::UsageError;

// ===========================================================================================
// Shared option handling
// ===========================================================================================

struct MethodArgs {
    std::string method;
    std::string blend;
    std::string ratios = "paper";
};

void add_method_options(CLI::App* cmd, MethodArgs& a) {
    cmd->add_option("--method", a.method,
                    "Measure: " + measure_names() + ", or fastest (PVLOD evaluated once, paper Fig. 17 choice 5)");
    cmd->add_option("--blend", a.blend, "Blend of measures with weights, e.g. dclod=95,tclod=60,vollod=20,pvlod=45");
    cmd->add_option("--ratios", a.ratios, "Blend ratios: paper (Table 1) or auto (1/median of initial costs)")
        ->check(CLI::IsMember({"paper", "auto"}));
}

MethodDescriptor parse_method(const std::string& method, const std::string& blend, const std::string& ratios) {
    MethodDescriptor d;
    std::string error;
    if (!lod::parse_method(method, blend, ratios, &d, &error)) throw UsageError(error);
    return d;
}

std::string method_label(const MethodDescriptor& d) {
    Measure m;
    if (d.fastest) return "Fastest (PVLOD evaluated once)";
    if (d.is_single(&m)) return measure_info(m).label;
    return d.name();
}

void require_output_format(const std::string& path) {
    if (!is_mesh_extension(file_extension(path)))
        throw UsageError(path + ": unknown output format (expected " + mesh_extension_list() + ")");
}

void print_paper_summary(std::ostream& out, size_t vertices, size_t faces, double percent, size_t removed,
                         double seconds, size_t faces_left) {
    // The wording of the paper's text program (Fig. 17).
    char buf[256];
    out << "Total vertices used : " << vertices << "\n";
    out << "Total faces displayed : " << faces << "\n";
    std::snprintf(buf, sizeof buf, "Simplified %g%% which is %zu vertices.\n", percent, removed);
    out << buf;
    std::snprintf(buf, sizeof buf, "Amount of time used was %.3f seconds.\n", seconds);
    out << buf;
    out << "Faces left is : " << faces_left << "\n";
}

// ===========================================================================================
// simplify
// ===========================================================================================

// The engine options that simplify and build share: legality (docs/engine.md: the fold tests)
// and the schedule.
struct LegalityArgs {
    double angle = 90;
    double deviation = 0;
    bool refuse_folds = false;
    double fold_budget = 0;
    double fold_penalty = SimplifyOptions().fold_penalty;
    std::string schedule = "exact";

    void apply(SimplifyOptions& o) const {
        o.max_normal_angle_degrees = angle;
        o.max_normal_deviation_degrees = deviation;
        o.refuse_folds = refuse_folds;
        o.fold_budget_percent = fold_budget;
        o.fold_penalty = fold_penalty;
        o.schedule = schedule == "batched" ? Schedule::Batched : Schedule::Exact;
    }
};

void add_legality_options(CLI::App* cmd, LegalityArgs& a) {
    cmd->add_option("--angle", a.angle, "Largest legal turn of a triangle normal, degrees (default 90)")
        ->check(CLI::Range(1.0, 180.0));
    cmd->add_option("--max-deviation", a.deviation,
                    "Refuse a collapse that turns a triangle more than this many degrees from any original "
                    "normal it stands for (a normal cone per triangle; 0, the default: off)")
        ->check(CLI::Range(0.0, 180.0));
    CLI::Option* refuse =
        cmd->add_flag("--refuse-folds", a.refuse_folds,
                      "Refuse a collapse after which a triangle would face away from the nearest input triangle "
                      "(fewer folds, a larger mean error; see docs/engine.md)");
    CLI::Option* budget =
        cmd->add_option("--fold-budget", a.fold_budget,
                        "Refuse a collapse only when it would take the share of the surface that faces away from the "
                        "nearest input triangle past this many percent (the engine's estimate; 0, the default: off)")
            ->check(CLI::Range(0.0, 100.0))
            ->excludes(refuse);
    cmd->add_option("--fold-penalty", a.fold_penalty,
                    "With --fold-budget: a collapse that adds folded area d (a share of the surface) goes back into "
                    "the queue once at its cost times 1 + K d / budget (default 16; 0: the hard budget alone)")
        ->check(CLI::Range(0.0, 1e6))
        ->needs(budget);
    cmd->add_option("--schedule", a.schedule,
                    "exact: always the cheapest collapse, the paper's step 5 (default); batched: an independent "
                    "set of the cheapest per pass, as meshoptimizer does (faster, a little coarser)")
        ->check(CLI::IsMember({"exact", "batched"}));
}

struct SimplifyArgs {
    std::string input, output;
    MethodArgs method;
    double percent = -1;
    long long faces = -1;
    LegalityArgs legality;
    bool json = false;
};

int run_simplify(const SimplifyArgs& a) {
    MethodDescriptor method = parse_method(a.method.method, a.method.blend, a.method.ratios);
    require_output_format(a.output);
    if (a.percent >= 0 && a.faces >= 0) throw UsageError("give --percent or --faces, not both");
    double percent = a.percent < 0 && a.faces < 0 ? 90.0 : a.percent;
    FilterReport report;
    Mesh mesh = read_mesh(a.input, &report);

    SimplifyOptions options;
    options.method = method;
    a.legality.apply(options);
    size_t n = mesh.vertex_count();
    if (a.faces >= 0)
        options.min_triangles = size_t(a.faces);
    else
        options.max_collapses = collapses_for_percent(percent, n);
    Progress progress("simplify");
    options.progress = progress.callback();
    CollapseTrace trace = simplify(mesh, options);
    progress.finish();
    if (trace.cancelled) throw InputError(a.input, "interrupted; nothing written");
    ProgressiveSequence seq = build_sequence(mesh, trace, method);
    size_t level = seq.collapse_count();
    Mesh out = extract_level(mesh, seq, level);
    write_mesh(a.output, out);

    double achieved = 100.0 * double(level) / double(n);
    if (a.faces < 0 && level < options.max_collapses)
        std::fprintf(stderr, "%s: only %zu of %zu collapses are legal (%.2f%% of the vertices)\n", a.input.c_str(),
                     level, options.max_collapses, achieved);
    if (a.faces >= 0 && out.triangle_count() > size_t(a.faces))
        std::fprintf(stderr, "%s: no legal collapse left at %zu faces (asked for %lld)\n", a.input.c_str(),
                     out.triangle_count(), a.faces);
    if (a.json) {
        Json j;
        j.str("method", method.name())
            .value("weights", lodapp::weights_json(method))
            .str("ratio_mode", method.ratio_mode == RatioMode::Paper ? "paper" : "auto")
            .str("input", a.input)
            .str("output", a.output)
            .integer("input_vertices", (long long)n)
            .integer("input_faces", (long long)mesh.triangle_count())
            .integer("removed_vertices", (long long)level)
            .integer("output_vertices", (long long)out.vertex_count())
            .integer("output_faces", (long long)out.triangle_count())
            .num("percent", achieved)
            .num("error", seq.level_error(level))
            .num("seconds", trace.seconds)
            .integer("locked_vertices", (long long)trace.classification.locked_count);
        std::cout << j.dump() << "\n";
    } else {
        std::cout << "Method : " << method_label(method) << "\n";
        print_paper_summary(std::cout, n, mesh.triangle_count(),
                            a.faces >= 0 ? std::round(achieved * 100) / 100 : percent, level, trace.seconds,
                            out.triangle_count());
    }
    return 0;
}

// ===========================================================================================
// build / extract / info
// ===========================================================================================

struct BuildArgs {
    std::string input, output;
    std::string methods = "all";
    std::vector<std::string> blends;
    std::string ratios = "paper";
    LegalityArgs legality;
    unsigned threads = 0;
    size_t measure_samples = LevelErrorOptions{}.samples;
    bool json = false;
};

int run_build(const BuildArgs& a) {
    if (file_extension(a.output) != "lodseq") throw UsageError(a.output + ": output must end in .lodseq");
    std::vector<MethodDescriptor> methods;
    if (a.methods == "all") { // the 8 canonical methods; other readings by name
        for (int m = 0; m < kCanonicalMeasureCount; ++m)
            methods.push_back(MethodDescriptor::single(Measure(m)));
    } else if (!a.methods.empty() && a.methods != "none") {
        std::stringstream ss(a.methods);
        std::string item;
        while (std::getline(ss, item, ','))
            methods.push_back(parse_method(item, "", a.ratios));
    }
    for (const std::string& b : a.blends)
        methods.push_back(parse_method("", b, a.ratios));
    if (methods.empty()) throw UsageError("no method to build");

    LodFile file;
    file.source_name = a.input;
    file.base = read_mesh(a.input, &file.filter);
    // the methods are built concurrently, one thread per method from start to end,
    // so each sequence is exactly what a serial build gives. The slow ones (pure QEM, blends)
    // start first so that the threads run out of work together.
    std::vector<size_t> order(methods.size());
    for (size_t i = 0; i < order.size(); ++i)
        order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) {
        auto slow = [&](size_t i) { return methods[i].is_pure_qem() || methods[i].active_count() > 1; };
        return slow(x) && !slow(y);
    });
    std::vector<std::string> labels;
    for (const MethodDescriptor& m : methods)
        labels.push_back(m.name());
    file.sequences.resize(methods.size());
    std::vector<char> cancelled(methods.size(), 0);
    std::vector<double> measure_seconds(methods.size(), 0.0);
    {
        MultiProgress progress(labels);
        parallel_for(order.size(), a.threads, [&](size_t k) {
            size_t i = order[k];
            SimplifyOptions options;
            options.method = methods[i];
            a.legality.apply(options);
            options.progress = progress.callback(i);
            CollapseTrace trace = simplify(file.base, options);
            progress.done(i);
            if (trace.cancelled) {
                cancelled[i] = 1;
                return;
            }
            file.sequences[i] = build_sequence(file.base, trace, methods[i]);
        });
    }
    // the real surface distance at a few levels, for automatic LOD, once every
    // engine's working memory is gone. One meter (the base's samples and tree) serves every method.
    if (a.measure_samples > 0 && std::find(cancelled.begin(), cancelled.end(), 1) == cancelled.end()) {
        LevelErrorOptions lo;
        lo.samples = a.measure_samples;
        LevelErrorMeter meter(file.base, lo);
        parallel_for(order.size(), a.threads, [&](size_t k) {
            size_t i = order[k];
            auto start = std::chrono::steady_clock::now();
            if (!measure_levels(meter, file.base, &file.sequences[i], [](double) { return !Progress::interrupted(); }))
                cancelled[i] = 1;
            measure_seconds[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        });
    }
    if (std::find(cancelled.begin(), cancelled.end(), 1) != cancelled.end() || Progress::interrupted())
        throw InputError(a.input, "interrupted; nothing written");
    if (!a.json)
        for (size_t i = 0; i < file.sequences.size(); ++i) {
            const ProgressiveSequence& s = file.sequences[i];
            std::printf("%-28s %7zu collapses, coarsest %7u faces, %.3f s", s.method.name().c_str(), s.collapse_count(),
                        s.level_triangle_count(s.collapse_count()), s.build_seconds);
            if (s.measured())
                std::printf(" + %.3f s measuring %zu levels (coarsest: %.3g of the diagonal)", measure_seconds[i],
                            s.measured_levels.size(), double(s.measured_max.back()));
            std::printf("\n");
        }
    std::string bytes = encode_lodseq(file);
    write_file_atomic(a.output, bytes);
    if (a.json) {
        JsonValue list = JsonValue::array();
        for (size_t i = 0; i < file.sequences.size(); ++i) {
            const ProgressiveSequence& s = file.sequences[i];
            Json j;
            j.str("method", s.method.name())
                .integer("collapses", (long long)s.collapse_count())
                .integer("coarsest_faces", s.level_triangle_count(s.collapse_count()))
                .num("seconds", s.build_seconds)
                .integer("measured_levels", (long long)s.measured_levels.size())
                .num("measure_seconds", measure_seconds[i]);
            list.push_back(j.json());
        }
        Json j;
        j.str("output", a.output).integer("bytes", (long long)bytes.size()).value("methods", list);
        std::cout << j.dump() << "\n";
    } else {
        std::printf("wrote %s (%zu bytes, %.1f bytes per triangle)\n", a.output.c_str(), bytes.size(),
                    double(bytes.size()) / double(file.base.triangle_count()));
    }
    return 0;
}

const ProgressiveSequence& find_sequence(const LodFile& file, const std::string& path, const std::string& wanted_raw) {
    if (file.sequences.empty()) throw InputError(path, "holds no sequence");
    if (wanted_raw.empty()) return file.sequences.front();
    std::string wanted = wanted_raw;
    for (char& c : wanted)
        c = char(std::tolower((unsigned char)c));
    for (const ProgressiveSequence& s : file.sequences)
        if (s.method.name() == wanted) return s;
    if (wanted[0] == '#') {
        char* end = nullptr;
        long i = std::strtol(wanted.c_str() + 1, &end, 10);
        if (*end == 0 && i >= 0 && size_t(i) < file.sequences.size()) return file.sequences[size_t(i)];
    }
    // "blend" alone picks the first blend
    for (const ProgressiveSequence& s : file.sequences)
        if (wanted == "blend" && s.method.active_count() > 1) return s;
    std::string held;
    for (size_t i = 0; i < file.sequences.size(); ++i)
        held += (i ? ", " : "") + file.sequences[i].method.name();
    throw InputError(path, "holds no sequence for method '" + wanted_raw + "' (it holds: " + held + ")");
}

struct ExtractArgs {
    std::string input, output, method;
    double percent = -1;
    long long faces = -1;
    bool json = false;
};

int run_extract(const ExtractArgs& a) {
    require_output_format(a.output);
    if (a.percent >= 0 && a.faces >= 0) throw UsageError("give --percent or --faces, not both");
    if (a.percent < 0 && a.faces < 0) throw UsageError("give --percent or --faces");
    LodFile file = read_lodseq(a.input);
    const ProgressiveSequence& seq = find_sequence(file, a.input, a.method);
    size_t level = lodapp::level_for(seq, a.percent, a.faces);
    Mesh out = extract_level(file.base, seq, level);
    write_mesh(a.output, out);
    if (a.json) {
        Json j;
        j.str("method", seq.method.name())
            .integer("level", (long long)level)
            .integer("output_vertices", (long long)out.vertex_count())
            .integer("output_faces", (long long)out.triangle_count())
            .num("error", seq.level_error(level));
        std::cout << j.dump() << "\n";
    } else {
        std::printf("%s level %zu: %zu vertices, %zu faces, error %.6g of the diagonal -> %s\n",
                    seq.method.name().c_str(), level, out.vertex_count(), out.triangle_count(), seq.level_error(level),
                    a.output.c_str());
    }
    return 0;
}

void print_filter(const FilterReport& r) {
    std::printf("read          : %zu vertices, %zu faces (%zu polygons triangulated)\n", r.input_vertex_count,
                r.input_face_count, r.polygon_count);
    std::printf("noise dropped : %zu standalone vertices, %zu welded vertices, %zu lines/points/2-vertex faces,\n"
                "                %zu degenerate triangles, %zu duplicate triangles\n",
                r.standalone_vertex_count, r.welded_vertex_count, r.line_count, r.degenerate_count, r.duplicate_count);
    std::printf("kept          : %zu vertices, %zu triangles\n", r.output_vertex_count, r.output_triangle_count);
}

JsonValue filter_json(const FilterReport& r) {
    Json j;
    j.integer("input_vertices", (long long)r.input_vertex_count)
        .integer("input_faces", (long long)r.input_face_count)
        .integer("polygons", (long long)r.polygon_count)
        .integer("standalone_vertices", (long long)r.standalone_vertex_count)
        .integer("welded_vertices", (long long)r.welded_vertex_count)
        .integer("lines", (long long)r.line_count)
        .integer("degenerate_triangles", (long long)r.degenerate_count)
        .integer("duplicate_triangles", (long long)r.duplicate_count)
        .integer("vertices", (long long)r.output_vertex_count)
        .integer("faces", (long long)r.output_triangle_count);
    return j.json();
}

int run_info(const std::string& path, bool json) {
    if (is_lodseq_file(path)) {
        LodFile file = read_lodseq(path);
        Classification c = classify_vertices(file.base);
        if (json) {
            JsonValue list = JsonValue::array();
            for (size_t i = 0; i < file.sequences.size(); ++i) {
                const ProgressiveSequence& s = file.sequences[i];
                Json j;
                j.str("method", s.method.name())
                    .integer("collapses", (long long)s.collapse_count())
                    .integer("coarsest_vertices", s.level_vertex_count(s.collapse_count()))
                    .integer("coarsest_faces", s.level_triangle_count(s.collapse_count()))
                    .num("coarsest_error", s.level_error(s.collapse_count()));
                // the measured error: level, faces, estimate, Hausdorff, mean
                JsonValue measured = JsonValue::array();
                for (size_t m = 0; m < s.measured_levels.size(); ++m) {
                    uint32_t level = s.measured_levels[m];
                    Json r;
                    r.integer("level", level)
                        .integer("faces", s.level_triangle_count(level))
                        .num("estimate", s.level_deviation(level))
                        .num("max", s.measured_max[m])
                        .num("mean", s.measured_mean[m]);
                    measured.push_back(r.json());
                }
                j.value("measured", measured);
                list.push_back(j.json());
            }
            Json j;
            j.str("file", path)
                .str("kind", "lodseq")
                .str("source", file.source_name)
                .integer("vertices", (long long)file.base.vertex_count())
                .integer("faces", (long long)file.base.triangle_count())
                .integer("centre_vertices", (long long)c.centre_count)
                .integer("boundary_vertices", (long long)c.boundary_count)
                .integer("locked_vertices", (long long)c.locked_count)
                .value("filter", filter_json(file.filter))
                .value("methods", list);
            std::cout << j.dump() << "\n";
            return 0;
        }
        std::printf("%s: lodseq, base mesh from %s\n", path.c_str(), file.source_name.c_str());
        print_filter(file.filter);
        std::printf("classes       : %zu Centre, %zu Boundary, %zu locked\n", c.centre_count, c.boundary_count,
                    c.locked_count);
        std::printf("methods       : %zu\n", file.sequences.size());
        for (const ProgressiveSequence& s : file.sequences)
            std::printf("  %-34s %7zu collapses -> %7u vertices, %7u faces, error %.4g\n", s.method.name().c_str(),
                        s.collapse_count(), s.level_vertex_count(s.collapse_count()),
                        s.level_triangle_count(s.collapse_count()), s.level_error(s.collapse_count()));
        for (const ProgressiveSequence& s : file.sequences) {
            if (!s.measured()) continue;
            std::printf("measured error of %s (relative to the diagonal; --json lists every level):\n",
                        s.method.name().c_str());
            std::printf("  %9s %9s %11s %11s %11s\n", "level", "faces", "estimate", "hausdorff", "mean");
            for (size_t m = 0; m < s.measured_levels.size(); m += std::max<size_t>(1, s.measured_levels.size() / 6)) {
                uint32_t level = s.measured_levels[m];
                std::printf("  %9u %9u %11.4g %11.4g %11.4g\n", level, s.level_triangle_count(level),
                            double(s.level_deviation(level)), double(s.measured_max[m]), double(s.measured_mean[m]));
            }
        }
        return 0;
    }
    FilterReport r;
    Mesh mesh = read_mesh(path, &r);
    Classification c = classify_vertices(mesh);
    ReachBound reach = reach_bound(mesh, c);
    double diag = bounding_box_diagonal(mesh.positions.data(), mesh.vertex_count());
    if (json) {
        Json j;
        j.str("file", path)
            .str("kind", "mesh")
            .integer("vertices", (long long)mesh.vertex_count())
            .integer("faces", (long long)mesh.triangle_count())
            .integer("centre_vertices", (long long)c.centre_count)
            .integer("boundary_vertices", (long long)c.boundary_count)
            .integer("locked_vertices", (long long)c.locked_count)
            .integer("boundary_edges", (long long)c.boundary_edge_count)
            .integer("pieces", (long long)reach.pieces)
            .integer("floor_vertices", (long long)reach.floor_vertices)
            .num("max_reach_percent", reach.max_percent)
            .num("diagonal", diag)
            .value("filter", filter_json(r));
        std::cout << j.dump() << "\n";
        return 0;
    }
    std::printf("%s: mesh\n", path.c_str());
    print_filter(r);
    std::printf("classes       : %zu Centre, %zu Boundary, %zu locked (non-manifold)\n", c.centre_count,
                c.boundary_count, c.locked_count);
    std::printf("boundary edges: %zu\n", c.boundary_edge_count);
    // what the mesh allows, whatever the method (docs/engine.md, legality: pieces and locked vertices stay)
    std::printf("reach bound   : at most %.1f %% of the vertices can go (%zu piece%s, %zu vertices must stay)\n",
                reach.max_percent, reach.pieces, reach.pieces == 1 ? "" : "s", reach.floor_vertices);
    std::printf("bbox diagonal : %.6g\n", diag);
    return 0;
}

// ===========================================================================================
// metro: sampled surface distance (Cignoni et al. 1998)
// ===========================================================================================

JsonValue direction_json(const MetroDirection& d) {
    Json j;
    j.num("mean", d.mean)
        .num("max", d.max)
        .num("rms", d.rms)
        .integer("vertex_samples", (long long)d.vertex_samples)
        .integer("edge_samples", (long long)d.edge_samples)
        .integer("face_samples", (long long)d.face_samples)
        .num("area", d.area)
        .num("facing_away", d.facing_away);
    return j.json();
}

int run_metro(const std::string& original_path, const std::string& simplified_path, size_t samples, uint64_t seed,
              bool json) {
    Mesh original = read_mesh(original_path);
    Mesh simplified = read_mesh(simplified_path);
    MetroOptions options;
    options.samples = samples;
    options.seed = seed;
    MetroResult r = metro(original, simplified, options);
    double diag = r.diagonal > 0 ? r.diagonal : 1.0;
    const std::string default_setting = "max(" + std::to_string(kDefaultMetroSamples) + ", 10 x faces)";
    if (json) {
        Json j;
        j.str("original", original_path)
            .str("simplified", simplified_path)
            .num("mean", r.mean)
            .num("max", r.max)
            .num("rms", r.rms)
            .num("diagonal", r.diagonal)
            .num("mean_relative", r.mean / diag)
            .num("max_relative", r.max / diag)
            .num("rms_relative", r.rms / diag)
            .num("folded_area", r.folded_area)
            .value("forward", direction_json(r.forward))
            .value("backward", direction_json(r.backward))
            .integer("samples",
                     (long long)(r.forward.vertex_samples + r.forward.edge_samples + r.forward.face_samples +
                                 r.backward.vertex_samples + r.backward.edge_samples + r.backward.face_samples))
            .str("face_samples_setting", samples ? std::to_string(samples) : default_setting)
            .integer("seed", (long long)seed);
        std::cout << j.dump() << "\n";
        return 0;
    }
    std::printf("original   : %s (%zu vertices, %zu faces, area %.6g)\n", original_path.c_str(),
                original.vertex_count(), original.triangle_count(), r.forward.area);
    std::printf("simplified : %s (%zu vertices, %zu faces, area %.6g)\n", simplified_path.c_str(),
                simplified.vertex_count(), simplified.triangle_count(), r.backward.area);
    std::printf("settings   : face samples per direction %s, edge samples 1/4 of that, every vertex; seed %llu\n",
                samples ? std::to_string(samples).c_str() : default_setting.c_str(), (unsigned long long)seed);
    std::printf("             mean and RMS over the area-uniform face samples only (MeshLab's default mean also\n"
                "             mixes in its vertex and edge samples), max over all samples\n");
    std::printf("bbox diag  : %.6g\n", r.diagonal);
    auto row = [&](const char* name, double mean, double max, double rms) {
        std::printf("%-11s: mean %.6g  max %.6g  rms %.6g   (relative to diagonal: %.4e  %.4e  %.4e)\n", name, mean,
                    max, rms, mean / diag, max / diag, rms / diag);
    };
    row("forward", r.forward.mean, r.forward.max, r.forward.rms);
    std::printf("             (%zu vertex + %zu edge + %zu face samples on the original)\n", r.forward.vertex_samples,
                r.forward.edge_samples, r.forward.face_samples);
    row("backward", r.backward.mean, r.backward.max, r.backward.rms);
    std::printf("             (%zu vertex + %zu edge + %zu face samples on the simplified mesh)\n",
                r.backward.vertex_samples, r.backward.edge_samples, r.backward.face_samples);
    row("symmetric", r.mean, r.max, r.rms);
    std::printf("folded     : %.3f %% of the simplified surface faces away from the nearest original triangle\n",
                100 * r.folded_area);
    return 0;
}

// ===========================================================================================
// menu: the paper's Fig. 17 dialogue
// ===========================================================================================

class Dialogue {
public:
    explicit Dialogue(std::istream& in) : in_(in) {}
    std::string word(const char* prompt) {
        std::cout << prompt << std::flush;
        std::string w;
        if (!(in_ >> w)) throw UsageError("menu: input ended before the dialogue was complete");
        if (!interactive_) std::cout << w << "\n";
        return w;
    }
    long integer(const char* prompt, long lo, long hi) {
        std::string w = word(prompt);
        char* end = nullptr;
        long v = std::strtol(w.c_str(), &end, 10);
        if (*end != 0 || v < lo || v > hi)
            throw UsageError("menu: expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
                             ", got '" + w + "'");
        return v;
    }
    double number(const char* prompt, double lo, double hi) {
        std::string w = word(prompt);
        char* end = nullptr;
        double v = std::strtod(w.c_str(), &end);
        if (*end != 0 || !(v >= lo && v <= hi))
            throw UsageError("menu: expected a number from " + std::to_string(lo) + " to " + std::to_string(hi) +
                             ", got '" + w + "'");
        return v;
    }
    bool interactive_ = ::isatty(0) != 0;

private:
    std::istream& in_;
};

int run_menu(std::string input, const std::string& output) {
    if (!output.empty()) require_output_format(output);
    Dialogue d(std::cin);
    if (input.empty()) input = d.word(("Enter the model file (" + mesh_extension_list(", ") + "): ").c_str());
    FilterReport report;
    Mesh mesh = read_mesh(input, &report); // read first: a bad file fails before the questions
    std::cout << "In this program, you can choose\n"
                 "(1.) At what quality model or characteristics model that you want or\n"
                 "(2.) At the fastest speed regardless of the quality model or\n"
                 "(3.) The combination of the qualities.\n"
                 "Choose one from below:\n"
                 "For: Highest quality (Smoothest but lost some features) --> 1\n"
                 "Medium quality (Smoother and lost a little bit features) --> 2\n"
                 "Medium quality (Smooth and lost a little bit features) --> 3\n"
                 "Low quality (Rough but preserve a lot of features) --> 4\n"
                 "Fastest --> 5\n"
                 "Combine several choices above --> 6\n";
    // Choices 1-4 -> PVLOD, VolLOD, TCLOD, DCLOD (paper §6, Fig. 17). Default weights for a
    // combination are the paper's example (95, 60, 20, 45): our choice, the paper names none.
    const Measure choice_measure[5] = {Measure::PVLOD, Measure::PVLOD, Measure::VolLOD, Measure::TCLOD, Measure::DCLOD};
    const double default_weight[5] = {0, 95, 60, 20, 45};
    long choice = d.integer("Enter your choice: ", 1, 6);
    MethodDescriptor method;
    if (choice <= 4) {
        method = MethodDescriptor::single(choice_measure[choice]);
    } else if (choice == 5) {
        method = MethodDescriptor::fastest_pvlod();
    } else {
        long count = d.integer("How many choices you want to combine? ", 1, 4);
        std::vector<long> choices;
        std::cout << "Please enter your choices now: " << std::flush;
        for (long i = 0; i < count; ++i) {
            long c = d.integer("", 1, 4);
            for (long prev : choices)
                if (prev == c) throw UsageError("menu: choice " + std::to_string(c) + " given twice");
            choices.push_back(c);
        }
        long user = d.integer("Type (1) for user defined value or type (0) to use the default value: ", 0, 1);
        std::vector<double> weights;
        for (long c : choices) {
            std::string prompt = "The weight for choice " + std::to_string(c) + " is ";
            weights.push_back(user ? d.number(prompt.c_str(), 0, 1e9) : default_weight[c]);
            if (!user) std::cout << prompt << default_weight[c] << "\n";
        }
        double sum = 0;
        for (double w : weights)
            sum += w;
        if (!(sum > 0)) throw UsageError("menu: the weights sum to zero");
        std::cout << "The weight for the choices in percentage is:\n";
        for (size_t i = 0; i < choices.size(); ++i) {
            std::cout << "choice " << choices[i] << " is " << weights[i] / sum << "\n";
            method.weights[int(choice_measure[choices[i]])] += weights[i];
        }
        method.ratio_mode = RatioMode::Paper;
    }
    double percent = d.number("How many percentage of vertices that you want to simplify: ", 0, 100);
    std::cout << "Simplification started!\n";
    SimplifyOptions options;
    options.method = method;
    options.max_collapses = collapses_for_percent(percent, mesh.vertex_count());
    CollapseTrace trace = simplify(mesh, options);
    ProgressiveSequence seq = build_sequence(mesh, trace, method);
    Mesh out = extract_level(mesh, seq, seq.collapse_count());
    if (!output.empty()) write_mesh(output, out);
    print_paper_summary(std::cout, mesh.vertex_count(), mesh.triangle_count(), percent, seq.collapse_count(),
                        trace.seconds, out.triangle_count());
    if (!output.empty()) std::cout << "Written to " << output << "\n";
    return 0;
}

// `lodlab bench ...` runs lodlab_bench from the same directory (it links meshoptimizer and
// Google Benchmark, which lodlab itself does not).
int exec_bench(int argc, char** argv) {
    std::string bench = lodapp::executable_dir() + "/lodlab_bench";
    std::vector<char*> args = {bench.data()};
    for (int i = 2; i < argc; ++i)
        args.push_back(argv[i]);
    args.push_back(nullptr);
    execv(bench.c_str(), args.data());
    std::fprintf(stderr, "%s: cannot run (%s); install libmeshoptimizer-dev and libbenchmark-dev and rebuild\n",
                 bench.c_str(), std::strerror(errno));
    return 1;
}

} // namespace

int main(int argc, char** argv) {
    if (argc > 1 && std::string(argv[1]) == "bench") return exec_bench(argc, argv);
    CLI::App app{"lodlab: level-of-detail simplification lab (Ng & Wong's measures, their blend, QEM)"};
    lodapp::add_version_flag(app, "lodlab");
    app.require_subcommand(1);

    SimplifyArgs sa;
    CLI::App* simplify_cmd = app.add_subcommand("simplify", "Simplify a mesh and write the result");
    simplify_cmd->add_option("input", sa.input, "Input mesh (" + mesh_extension_list() + ")")->required();
    simplify_cmd->add_option("-o,--output", sa.output, "Output mesh (" + mesh_extension_list() + ")")->required();
    add_method_options(simplify_cmd, sa.method);
    simplify_cmd->add_option("--percent", sa.percent, "Percentage of vertices to remove (default 90)")
        ->check(CLI::Range(0.0, 100.0));
    simplify_cmd->add_option("--faces", sa.faces, "Stop at this many triangles instead")->check(CLI::NonNegativeNumber);
    add_legality_options(simplify_cmd, sa.legality);
    simplify_cmd->add_flag("--json", sa.json, "Print one JSON object instead of the paper's summary");

    BuildArgs ba;
    CLI::App* build_cmd = app.add_subcommand("build", "Precompute progressive sequences into a .lodseq file");
    build_cmd->add_option("input", ba.input, "Input mesh")->required();
    build_cmd->add_option("-o,--output", ba.output, "Output .lodseq")->required();
    build_cmd->add_option("--methods", ba.methods,
                          "all (the 8 canonical methods), none, or a comma list of: " + measure_names() + " fastest");
    build_cmd->add_option("--blend", ba.blends, "Add a blended sequence (repeatable), e.g. pvlod=95,vollod=60");
    build_cmd->add_option("--ratios", ba.ratios, "Ratios for blends: paper or auto")
        ->check(CLI::IsMember({"paper", "auto"}));
    add_legality_options(build_cmd, ba.legality);
    build_cmd->add_option("--threads", ba.threads, "Methods built at once (default: the hardware's threads)")
        ->check(CLI::Range(1, 1024));
    build_cmd->add_option("--measure-samples", ba.measure_samples,
                          "Face samples per level of the measured error that automatic LOD uses (default " +
                              std::to_string(LevelErrorOptions{}.samples) +
                              "; 0: store none, the viewer then falls back to the estimate)");
    build_cmd->add_flag("--json", ba.json, "Print one JSON object");

    ExtractArgs ea;
    CLI::App* extract_cmd = app.add_subcommand("extract", "Write one level of a .lodseq as a mesh");
    extract_cmd->add_option("input", ea.input, "Input .lodseq")->required();
    extract_cmd->add_option("-o,--output", ea.output, "Output mesh")->required();
    extract_cmd->add_option("--method", ea.method,
                            "Method name as 'lodlab info' lists it, or #INDEX (default: the first)");
    extract_cmd->add_option("--percent", ea.percent, "Percentage of vertices removed")->check(CLI::Range(0.0, 100.0));
    extract_cmd->add_option("--faces", ea.faces, "Coarsest level with at most this many triangles")
        ->check(CLI::NonNegativeNumber);
    extract_cmd->add_flag("--json", ea.json, "Print one JSON object");

    std::string info_path;
    bool info_json = false;
    CLI::App* info_cmd = app.add_subcommand("info", "Counts, vertex classes, noise dropped, methods held");
    info_cmd->add_option("file", info_path, "Mesh or .lodseq")->required();
    info_cmd->add_flag("--json", info_json, "Print one JSON object");

    std::string metro_a, metro_b;
    size_t metro_samples = 0;
    uint64_t metro_seed = 1;
    bool metro_json = false;
    CLI::App* metro_cmd =
        app.add_subcommand("metro", "Sampled symmetric surface distance between a mesh and its simplification");
    metro_cmd->add_option("original", metro_a, "Original mesh")->required();
    metro_cmd->add_option("simplified", metro_b, "Simplified mesh")->required();
    metro_cmd->add_option("--samples", metro_samples, "Face samples per direction (default max(1000000, 10 x faces))")
        ->check(CLI::Range(size_t(1), size_t(1) << 31));
    metro_cmd->add_option("--seed", metro_seed, "Seed of the sample positions (default 1)");
    metro_cmd->add_flag("--json", metro_json, "Print one JSON object");

    app.add_subcommand("bench", "The paper's experiments beside meshoptimizer, speed figures (lodlab bench --help)")
        ->allow_extras();

    std::string menu_input, menu_output;
    CLI::App* menu_cmd = app.add_subcommand("menu", "The paper's Fig. 17 dialogue on stdin/stdout");
    menu_cmd->add_option("input", menu_input, "Input mesh (asked for when missing)");
    menu_cmd->add_option("-o,--output", menu_output, "Write the simplified mesh here");

    int exit_code = 0;
    if (!lodapp::parse_command_line(app, argc, argv, &exit_code)) return exit_code;
    return lodapp::run_reporting_errors("lodlab", [&] {
        if (*simplify_cmd) return run_simplify(sa);
        if (*build_cmd) return run_build(ba);
        if (*extract_cmd) return run_extract(ea);
        if (*info_cmd) return run_info(info_path, info_json);
        if (*metro_cmd) return run_metro(metro_a, metro_b, metro_samples, metro_seed, metro_json);
        if (*menu_cmd) return run_menu(menu_input, menu_output);
        return 2;
    });
}
