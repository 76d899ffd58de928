// lodlab export: a LOD chain for engines (docs/formats.md, "LOD chains"): the levels of one
// sequence at given shares of the input's triangles, each measured against the input, as one
// glTF with MSFT_lod and screen-coverage hints, or one file per level.
#include "cli_support.h"
#include "commands.h"
#include "lodlab/io.h"
#include "lodlab/level_error.h"
#include "lodlab/sequence.h"
#include "lodlab/simplify.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

using namespace lod;
using lodapp::Json;
using lodapp::JsonValue;
using lodapp::Progress;
using lodapp::UsageError;

namespace lodcli {

namespace {

struct ExportArgs {
    std::string input, output;
    std::string levels = "100,50,25,10";
    MethodArgs method;
    LegalityArgs legality;
    AttributeArgs attributes;
    InputArgs input_args;
    bool split = false;
    double pixel_error = 1.0;
    std::string screen = "1920x1080";
    bool json = false;
};

std::vector<double> parse_levels(const std::string& text) {
    std::vector<double> out;
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ',')) {
        char* end = nullptr;
        double p = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0' || !(p > 0) || p > 100)
            throw UsageError("--levels: '" + item + "' is not a percentage in (0, 100]");
        if (!out.empty() && !(p < out.back()))
            throw UsageError("--levels: the percentages must decrease (finest first)");
        out.push_back(p);
    }
    if (out.empty()) throw UsageError("--levels: give at least one percentage");
    return out;
}

void parse_screen(const std::string& text, double* w, double* h) {
    int a = 0, b = 0;
    char x = 0, extra = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &a, &x, &b, &extra) != 3 || x != 'x' || a <= 0 || b <= 0)
        throw UsageError("--screen: '" + text + "' is not WIDTHxHEIGHT");
    *w = a;
    *h = b;
}

/// "dir/name_lod2.glb" for "dir/name.glb".
std::string level_path(const std::string& path, size_t k) {
    size_t dot = path.rfind('.');
    size_t slash = path.find_last_of("/\\");
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) dot = path.size();
    return path.substr(0, dot) + "_lod" + std::to_string(k) + path.substr(dot);
}

int run_export(const ExportArgs& a) {
    MethodDescriptor method = parse_method(a.method.method, a.method.blend, a.method.ratios);
    require_output_format(a.output);
    std::string ext = file_extension(a.output);
    if (!a.split && ext != "gltf" && ext != "glb")
        throw UsageError(a.output +
                         ": one file with every level is glTF (MSFT_lod): give .gltf or .glb, or --split "
                         "for one ." +
                         ext + " per level");
    a.legality.fold_budget_percent();
    std::vector<double> percents = parse_levels(a.levels);
    double screen_w = 0, screen_h = 0;
    parse_screen(a.screen, &screen_w, &screen_h);
    if (!(a.pixel_error > 0)) throw UsageError("--pixel-error must be positive");

    Mesh base = read_input(a.input, a.input_args);
    const size_t input_triangles = base.triangle_count();
    std::vector<size_t> targets;
    for (double p : percents)
        targets.push_back(std::max<size_t>(1, size_t(std::llround(p / 100.0 * double(input_triangles)))));

    // one sequence down to the coarsest level asked for; every level is a prefix of it
    SimplifyOptions options;
    options.method = method;
    a.legality.apply(options);
    a.attributes.apply(options);
    options.min_triangles = targets.back();
    Progress progress("export");
    options.progress = progress.callback();
    CollapseTrace trace = simplify(base, options);
    progress.finish();
    if (trace.cancelled) throw InputError(a.input, "interrupted; nothing written");
    ProgressiveSequence seq = build_sequence(base, trace, method);

    // the first level at or under each target
    std::vector<size_t> chosen, kept; // per level written: its collapse count, its entry in --levels
    for (size_t k = 0; k < targets.size(); ++k) {
        size_t lo = seq.level_for_faces(targets[k]);
        unsigned faces = seq.level_triangle_count(lo);
        if (faces > targets[k]) {
            bool repeat = !chosen.empty() && lo == chosen.back();
            std::fprintf(stderr, "%s: level %zu (%g%%): no legal collapse left at %u triangles (asked for %zu)%s\n",
                         a.input.c_str(), k, percents[k], faces, targets[k],
                         repeat ? ": left out, it would repeat the level before" : "");
            if (repeat) continue;
        }
        chosen.push_back(lo);
        kept.push_back(k);
    }

    // each level as a mesh: over the input's own vertices when the method moves none (one vertex
    // buffer in the file), otherwise compact
    LodChain chain;
    Replayer replayer(base, seq);
    replayer.set_level(0);
    Mesh finest = replayer.mesh();
    chain.shared_vertices = !a.split && !seq.moves_vertices() &&
                            (!finest.has_attributes() || finest.wedges.count() == seq.wedge_order.size()) &&
                            finest.vertex_count() == base.vertex_count();
    for (size_t level : chosen) {
        replayer.set_level(level);
        if (!chain.shared_vertices) {
            chain.levels.push_back(replayer.mesh());
            continue;
        }
        Mesh m = finest;
        m.indices.assign(replayer.indices().begin(),
                         replayer.indices().begin() + 3 * size_t(replayer.triangle_count()));
        if (m.has_attributes())
            m.wedges.corner.assign(replayer.wedge_indices().begin(),
                                   replayer.wedge_indices().begin() + 3 * size_t(replayer.triangle_count()));
        chain.levels.push_back(std::move(m));
    }

    // each level's sampled Hausdorff distance to the input (Metro, Cignoni et al. 1998)
    LevelErrorMeter meter(base);
    std::vector<double> error(chosen.size(), 0.0), mean(chosen.size(), 0.0);
    for (size_t k = 0; k < chosen.size(); ++k) {
        if (chosen[k] == 0) continue;
        LevelErrorMeter::Reading r = meter.measure(chain.levels[k], !seq.moves_vertices());
        error[k] = r.max;
        mean[k] = r.mean;
    }
    for (size_t k = 1; k < error.size(); ++k) // a coarser level is never said to be closer
        error[k] = std::max(error[k], error[k - 1]);

    // MSFT_screencoverage: level k is drawn down to the coverage at which level k + 1's error
    // projects to the pixel tolerance. The bounding sphere of radius r covers pi s^2 pixels when
    // its radius projects to s pixels; an error e then projects to e s / r pixels, so level k + 1
    // is good enough once s <= tau r / e_{k+1}. The coarsest is drawn down to a sphere of half a
    // pixel's radius.
    const double diagonal = bounding_box_diagonal(base.positions.data(), base.vertex_count());
    const double screen_area = screen_w * screen_h, radius = diagonal / 2, pi = 3.14159265358979323846;
    auto coverage_at = [&](double s) { return std::min(1.0, pi * s * s / screen_area); };
    chain.screen_coverage.assign(chosen.size(), 0.0);
    chain.screen_coverage.back() = coverage_at(0.5);
    for (size_t k = chosen.size() - 1; k-- > 0;) {
        double e = error[k + 1] * diagonal;
        double c = e > 0 ? coverage_at(a.pixel_error * radius / e) : 0.0;
        chain.screen_coverage[k] = std::max(c, chain.screen_coverage[k + 1]);
    }

    std::vector<std::string> outputs;
    if (a.split) {
        for (size_t k = 0; k < chain.levels.size(); ++k) {
            outputs.push_back(level_path(a.output, k));
            write_output(outputs.back(), chain.levels[k]);
        }
    } else {
        outputs.push_back(a.output);
        for (const std::string& w : write_lod_chain(a.output, chain))
            std::fprintf(stderr, "%s: warning: %s\n", a.output.c_str(), w.c_str());
    }

    if (a.json) {
        JsonValue list = JsonValue::array();
        for (size_t k = 0; k < chosen.size(); ++k) {
            Json j;
            j.num("percent", percents[kept[k]])
                .integer("target_faces", (long long)targets[kept[k]])
                .integer("faces", (long long)chain.levels[k].triangle_count())
                .integer("collapses", (long long)chosen[k])
                .num("error", error[k])
                .num("mean_error", mean[k])
                .num("screen_coverage", chain.screen_coverage[k])
                .str("file", a.split ? outputs[k] : a.output);
            list.push_back(j.json());
        }
        Json j;
        j.str("method", method.name())
            .str("input", a.input)
            .integer("input_faces", (long long)input_triangles)
            .value("levels", list)
            .str("vertices", chain.shared_vertices ? "shared" : "per level");
        std::cout << j.dump() << "\n";
    } else {
        std::printf("Method : %s, %zu input triangles\n", method_label(method).c_str(), input_triangles);
        std::printf("level  asked  triangles  error (of the diagonal)  drawn above coverage\n");
        for (size_t k = 0; k < chosen.size(); ++k)
            std::printf("%5zu %5g%% %10zu %24.3g %21.3g\n", k, percents[kept[k]], chain.levels[k].triangle_count(),
                        error[k], chain.screen_coverage[k]);
        for (const std::string& o : outputs)
            std::printf("wrote %s\n", o.c_str());
    }
    return 0;
}

} // namespace

void add_export_command(CLI::App& app, Command* run) {
    auto a = std::make_shared<ExportArgs>();
    CLI::App* cmd =
        app.add_subcommand("export", "Write a LOD chain for engines: glTF with MSFT_lod, or a file per level");
    cmd->add_option("input", a->input, "Input mesh (" + mesh_extension_list() + ")")->required();
    cmd->add_option("-o,--output", a->output, "Output: .gltf or .glb (with --split, any mesh format)")->required();
    cmd->add_option("--levels", a->levels,
                    "Each level's share of the input's triangles, in percent, finest first (default 100,50,25,10)");
    add_method_options(cmd, a->method);
    add_legality_options(cmd, a->legality);
    add_attribute_options(cmd, a->attributes);
    add_input_options(cmd, a->input_args);
    cmd->add_flag("--split", a->split, "One file per level, NAME_lod0.EXT, NAME_lod1.EXT, ... (no MSFT_lod)");
    cmd->add_option("--pixel-error", a->pixel_error,
                    "The screen-coverage hints switch to a coarser level where its measured error projects to this "
                    "many pixels (default 1)");
    cmd->add_option("--screen", a->screen, "The screen those hints assume, WIDTHxHEIGHT (default 1920x1080)");
    cmd->add_flag("--json", a->json, "Print one JSON object");
    cmd->callback([a, run] { *run = [a] { return run_export(*a); }; });
}

} // namespace lodcli
