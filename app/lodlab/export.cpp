// lodlab export: a LOD chain for engines (docs/formats.md, "LOD chains"): the levels of one
// sequence at given shares of the input's triangles, each measured against the input, as one
// glTF with MSFT_lod and screen-coverage hints, or one file per level.
#include "cli_support.h"
#include "commands.h"
#include "lodlab/io.h"
#include "lodlab/level_error.h"
#include "lodlab/scene.h"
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
    bool flatten = false;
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

// One mesh's chain: its levels at `percents` of its triangles, each measured against it, and
// the screen-coverage hints derived from the errors.
struct ChainResult {
    LodChain chain;
    std::vector<size_t> chosen, kept; // per level written: its collapse count, its entry in --levels
    std::vector<size_t> targets;      // per entry of --levels
    std::vector<double> error, mean;
};

ChainResult make_chain(const Mesh& base, SimplifyOptions options, const std::vector<double>& percents,
                       const std::string& label, bool allow_shared, double pixel_error, double screen_area) {
    ChainResult r;
    const size_t input_triangles = base.triangle_count();
    for (double p : percents)
        r.targets.push_back(std::max<size_t>(1, size_t(std::llround(p / 100.0 * double(input_triangles)))));

    // one sequence down to the coarsest level asked for; every level is a prefix of it
    options.min_triangles = r.targets.back();
    Progress progress("export");
    options.progress = progress.callback();
    CollapseTrace trace = simplify(base, options);
    progress.finish();
    if (trace.cancelled) throw InputError(label, "interrupted; nothing written");
    ProgressiveSequence seq = build_sequence(base, trace, options.method);

    // the first level at or under each target
    for (size_t k = 0; k < r.targets.size(); ++k) {
        size_t lo = seq.level_for_faces(r.targets[k]);
        unsigned faces = seq.level_triangle_count(lo);
        if (faces > r.targets[k]) {
            bool repeat = !r.chosen.empty() && lo == r.chosen.back();
            std::fprintf(stderr, "%s: level %zu (%g%%): no legal collapse left at %u triangles (asked for %zu)%s%s\n",
                         label.c_str(), k, percents[k], faces, r.targets[k],
                         repeat ? ": left out, it would repeat the level before" : "",
                         fold_stop_reason(trace.fold_refusals_at_end, options).c_str());
            if (repeat) continue;
        }
        r.chosen.push_back(lo);
        r.kept.push_back(k);
    }

    // each level as a mesh: over the input's own vertices when the method moves none (one vertex
    // buffer in the file), otherwise compact
    LodChain& chain = r.chain;
    Replayer replayer(base, seq);
    replayer.set_level(0);
    Mesh finest = replayer.mesh();
    chain.shared_vertices = allow_shared && !seq.moves_vertices() &&
                            (!finest.has_attributes() || finest.wedges.count() == seq.wedge_order.size()) &&
                            finest.vertex_count() == base.vertex_count();
    for (size_t level : r.chosen) {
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
    r.error.assign(r.chosen.size(), 0.0);
    r.mean.assign(r.chosen.size(), 0.0);
    for (size_t k = 0; k < r.chosen.size(); ++k) {
        if (r.chosen[k] == 0) continue;
        LevelErrorMeter::Reading m = meter.measure(chain.levels[k], !seq.moves_vertices());
        r.error[k] = m.max;
        r.mean[k] = m.mean;
    }
    for (size_t k = 1; k < r.error.size(); ++k) // a coarser level is never said to be closer
        r.error[k] = std::max(r.error[k], r.error[k - 1]);

    // MSFT_screencoverage: level k is drawn down to the coverage at which level k + 1's error
    // projects to the pixel tolerance. The bounding sphere of radius r covers pi s^2 pixels when
    // its radius projects to s pixels; an error e then projects to e s / r pixels, so level k + 1
    // is good enough once s <= tau r / e_{k+1}. The coarsest is drawn down to a sphere of half a
    // pixel's radius.
    const double diagonal = bounding_box_diagonal(base.positions.data(), base.vertex_count());
    const double radius = diagonal / 2, pi = 3.14159265358979323846;
    auto coverage_at = [&](double s) { return std::min(1.0, pi * s * s / screen_area); };
    chain.screen_coverage.assign(r.chosen.size(), 0.0);
    chain.screen_coverage.back() = coverage_at(0.5);
    for (size_t k = r.chosen.size() - 1; k-- > 0;) {
        double e = r.error[k + 1] * diagonal;
        double c = e > 0 ? coverage_at(pixel_error * radius / e) : 0.0;
        chain.screen_coverage[k] = std::max(c, chain.screen_coverage[k + 1]);
    }
    return r;
}

JsonValue levels_json(const ChainResult& r, const std::vector<double>& percents,
                      const std::vector<std::string>& files) {
    JsonValue list = JsonValue::array();
    for (size_t k = 0; k < r.chosen.size(); ++k) {
        Json j;
        j.num("percent", percents[r.kept[k]])
            .integer("target_faces", (long long)r.targets[r.kept[k]])
            .integer("faces", (long long)r.chain.levels[k].triangle_count())
            .integer("collapses", (long long)r.chosen[k])
            .num("error", r.error[k])
            .num("mean_error", r.mean[k])
            .num("screen_coverage", r.chain.screen_coverage[k])
            .str("file", files[std::min(k, files.size() - 1)]);
        list.push_back(j.json());
    }
    return list;
}

void print_levels(const ChainResult& r, const std::vector<double>& percents) {
    std::printf("level  asked  triangles  error (of the diagonal)  drawn above coverage\n");
    for (size_t k = 0; k < r.chosen.size(); ++k)
        std::printf("%5zu %5g%% %10zu %24.3g %21.3g\n", k, percents[r.kept[k]], r.chain.levels[k].triangle_count(),
                    r.error[k], r.chain.screen_coverage[k]);
}

// A glTF scene kept whole (lodlab/scene.h): a chain per mesh, MSFT_lod on every node that draws it.
int run_export_scene(const ExportArgs& a, const MethodDescriptor& method, const std::vector<double>& percents,
                     double screen_area) {
    std::vector<std::string> warnings;
    GltfScene scene = GltfScene::read(a.input, &warnings);
    for (const std::string& w : warnings)
        std::fprintf(stderr, "%s: warning: %s\n", a.input.c_str(), w.c_str());
    SimplifyOptions options;
    options.method = method;
    a.legality.apply(options);
    a.attributes.apply(options);
    JsonValue meshes = JsonValue::array();
    MethodsUsed used;
    size_t done = 0;
    for (size_t k = 0; k < scene.mesh_count(); ++k) {
        if (!scene.has_triangles(k) || scene.instance_count(k) == 0) continue;
        FilterReport report;
        Mesh base = scene.mesh(k, &report);
        const std::string label = a.input + " (" + scene.mesh_name(k) + ")";
        if (base.triangle_count() == 0) {
            std::fprintf(stderr, "%s: warning: no valid triangle; the mesh is written as it was\n", label.c_str());
            continue;
        }
        for (const std::string& w : report.warnings)
            std::fprintf(stderr, "%s: warning: %s\n", label.c_str(), w.c_str());
        SimplifyOptions o = options;
        o.method = a.method.for_mesh(base, scene.skinned_or_morphed(k));
        used.add(o.method);
        ChainResult r = make_chain(base, o, percents, label, false, a.pixel_error, screen_area);
        if (a.json) {
            Json j;
            j.str("name", scene.mesh_name(k))
                .str("method", o.method.name())
                .integer("instances", (long long)scene.instance_count(k))
                .integer("input_faces", (long long)base.triangle_count())
                .value("levels", levels_json(r, percents, {a.output}));
            meshes.push_back(j.json());
        } else {
            std::printf("%s: %zu triangles, drawn by %zu node%s\n", scene.mesh_name(k).c_str(), base.triangle_count(),
                        scene.instance_count(k), scene.instance_count(k) == 1 ? "" : "s");
            print_levels(r, percents);
        }
        if (r.chosen.front() != 0) scene.set_level(k, r.chain.levels.front());
        std::vector<Mesh> coarser(std::make_move_iterator(r.chain.levels.begin() + 1),
                                  std::make_move_iterator(r.chain.levels.end()));
        scene.set_lod_chain(k, std::move(coarser), r.chain.screen_coverage);
        ++done;
    }
    if (done == 0) throw InputError(a.input, "the scene draws no mesh with triangles");
    for (const std::string& w : scene.write(a.output))
        std::fprintf(stderr, "%s: warning: %s\n", a.output.c_str(), w.c_str());
    const std::string names = used.names();
    if (a.json) {
        Json j;
        j.str("method", names).str("input", a.input).str("scene", "kept").value("meshes", meshes);
        std::cout << j.dump() << "\n";
    } else {
        std::printf("Method : %s; scene kept, %zu mesh%s with MSFT_lod\nwrote %s\n", names.c_str(), done,
                    done == 1 ? "" : "es", a.output.c_str());
    }
    return 0;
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

    const double screen_area = screen_w * screen_h;
    if (is_gltf_path(a.output) && !a.split && !a.flatten && a.input_args.keeps_scene() && is_gltf_path(a.input))
        return run_export_scene(a, method, percents, screen_area);

    Mesh base = read_input(a.input, a.input_args);
    method = a.method.for_mesh(base);
    const size_t input_triangles = base.triangle_count();
    SimplifyOptions options;
    options.method = method;
    a.legality.apply(options);
    a.attributes.apply(options);
    ChainResult r = make_chain(base, options, percents, a.input, !a.split, a.pixel_error, screen_area);
    LodChain& chain = r.chain;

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
        Json j;
        j.str("method", method.name())
            .str("input", a.input)
            .integer("input_faces", (long long)input_triangles)
            .value("levels", levels_json(r, percents, outputs))
            .str("vertices", chain.shared_vertices ? "shared" : "per level");
        std::cout << j.dump() << "\n";
    } else {
        std::printf("Method : %s, %zu input triangles\n", method_label(method).c_str(), input_triangles);
        print_levels(r, percents);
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
    cmd->add_flag("--flatten", a->flatten,
                  "glTF to glTF: read the scene as one mesh in world space, one chain for all of it (by default the "
                  "scene is kept and every mesh gets its own chain)");
    cmd->add_option("--pixel-error", a->pixel_error,
                    "The screen-coverage hints switch to a coarser level where its measured error projects to this "
                    "many pixels (default 1)");
    cmd->add_option("--screen", a->screen, "The screen those hints assume, WIDTHxHEIGHT (default 1920x1080)");
    cmd->add_flag("--json", a->json, "Print one JSON object");
    cmd->callback([a, run] { *run = [a] { return run_export(*a); }; });
}

} // namespace lodcli
