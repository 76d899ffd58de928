// lodlab simplify: one mesh in, one simplified mesh out (the paper's Fig. 17 run).
#include "lodlab/simplify.h"
#include "cli_support.h"
#include "commands.h"
#include "lodlab/io.h"
#include "lodlab/scene.h"
#include "lodlab/sequence.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

using namespace lod;
using lodapp::Json;
using lodapp::Progress;
using lodapp::UsageError;

namespace lodcli {

namespace {

struct SimplifyArgs {
    std::string input, output;
    MethodArgs method;
    double percent = -1;
    long long faces = -1;
    LegalityArgs legality;
    AttributeArgs attributes;
    InputArgs input_args;
    bool flatten = false;
    bool json = false;
};

// A glTF written from a glTF keeps its scene (lodlab/scene.h) unless asked to flatten it.
bool keeps_scene(const SimplifyArgs& a) {
    return is_gltf_path(a.input) && is_gltf_path(a.output) && !a.flatten && a.input_args.keeps_scene();
}

// Each mesh of the scene simplified alike, to the same share of its own vertices (or of the
// scene's triangles with --faces), in its own space; every node that draws it draws the level.
int run_simplify_scene(const SimplifyArgs& a, const MethodDescriptor& method, double percent) {
    std::vector<std::string> warnings;
    GltfScene scene = GltfScene::read(a.input, &warnings);
    for (const std::string& w : warnings)
        std::fprintf(stderr, "%s: warning: %s\n", a.input.c_str(), w.c_str());
    size_t total_faces = 0;
    for (size_t k = 0; k < scene.mesh_count(); ++k)
        total_faces += scene.triangle_count(k);
    size_t in_vertices = 0, in_faces = 0, removed = 0, out_vertices = 0, out_faces = 0, asked = 0, meshes = 0;
    double seconds = 0, error = 0;
    uint32_t fold_refusals = 0; // summed over the meshes: did the fold check stop any of them
    MethodsUsed used;
    SimplifyOptions options;
    options.method = method;
    a.legality.apply(options);
    a.attributes.apply(options);
    Progress progress("simplify");
    for (size_t k = 0; k < scene.mesh_count(); ++k) {
        if (!scene.has_triangles(k) || scene.instance_count(k) == 0) continue;
        FilterReport report;
        Mesh mesh = scene.mesh(k, &report);
        if (mesh.triangle_count() == 0) {
            std::fprintf(stderr, "%s: warning: %s has no valid triangle; it is written as it was\n", a.input.c_str(),
                         scene.mesh_name(k).c_str());
            continue;
        }
        for (const std::string& w : report.warnings)
            std::fprintf(stderr, "%s: warning: %s: %s\n", a.input.c_str(), scene.mesh_name(k).c_str(), w.c_str());
        SimplifyOptions o = options;
        o.method = a.method.for_mesh(mesh, scene.skinned_or_morphed(k));
        used.add(o.method);
        size_t n = mesh.vertex_count();
        if (a.faces >= 0) {
            o.min_triangles = faces_for_mesh(a.faces, scene.triangle_count(k), total_faces);
        } else {
            o.max_collapses = collapses_for_percent(percent, n);
            asked += o.max_collapses;
        }
        o.progress = progress.callback();
        CollapseTrace trace = simplify(mesh, o);
        if (trace.cancelled) throw InputError(a.input, "interrupted; nothing written");
        ProgressiveSequence seq = build_sequence(mesh, trace, o.method);
        size_t level = seq.collapse_count();
        Mesh out = extract_level(mesh, seq, level);
        scene.set_level(k, out);
        ++meshes;
        in_vertices += n;
        in_faces += mesh.triangle_count();
        removed += level;
        out_vertices += out.vertex_count();
        out_faces += out.triangle_count();
        seconds += trace.seconds;
        fold_refusals += trace.fold_refusals_at_end;
        error = std::max(error, double(seq.level_error(level)));
    }
    progress.finish();
    if (meshes == 0) throw InputError(a.input, "the scene draws no mesh with triangles");
    for (const std::string& w : scene.write(a.output))
        std::fprintf(stderr, "%s: warning: %s\n", a.output.c_str(), w.c_str());
    double achieved = 100.0 * double(removed) / double(in_vertices);
    if (a.faces < 0 && removed < asked)
        std::fprintf(stderr, "%s: only %zu of %zu collapses are legal (%.2f%% of the vertices)\n", a.input.c_str(),
                     removed, asked, achieved);
    if (a.faces >= 0 && out_faces > size_t(a.faces) + meshes)
        std::fprintf(stderr, "%s: no legal collapse left at %zu faces (asked for %lld)%s\n", a.input.c_str(), out_faces,
                     a.faces, fold_stop_reason(fold_refusals, options).c_str());
    if (a.json) {
        Json j;
        j.str("method", used.names())
            .str("ratio_mode", method.ratio_mode == RatioMode::Paper ? "paper" : "auto")
            .str("input", a.input)
            .str("output", a.output)
            .str("scene", "kept")
            .integer("meshes", (long long)meshes)
            .integer("input_vertices", (long long)in_vertices)
            .integer("input_faces", (long long)in_faces)
            .integer("removed_vertices", (long long)removed)
            .integer("output_vertices", (long long)out_vertices)
            .integer("output_faces", (long long)out_faces)
            .num("percent", achieved)
            .num("error", error)
            .num("seconds", seconds)
            .num("fold_budget_percent", options.fold_budget_percent);
        std::cout << j.dump() << "\n";
    } else {
        std::cout << "Method : " << used.labels()
                  << (a.method.named() || used.methods.size() < 2 ? "" : " (each mesh's default)") << "\n";
        std::cout << "Scene  : kept, " << meshes << " mesh" << (meshes == 1 ? "" : "es")
                  << " simplified alike, each in its own space (--flatten: one mesh, one budget)\n";
        if (options.fold_budget_percent > 0)
            std::cout << "Folds  : at most " << options.fold_budget_percent
                      << " % of the surface (--fold-budget off: the paper's plain reading)\n";
        print_paper_summary(std::cout, in_vertices, in_faces, a.faces >= 0 ? std::round(achieved * 100) / 100 : percent,
                            removed, seconds, out_faces);
    }
    return 0;
}

int run_simplify(const SimplifyArgs& a) {
    MethodDescriptor method = parse_method(a.method.method, a.method.blend, a.method.ratios);
    require_output_format(a.output);
    a.legality.fold_budget_percent(); // a bad value is a usage error before any work
    if (a.percent >= 0 && a.faces >= 0) throw UsageError("give --percent or --faces, not both");
    double percent = a.percent < 0 && a.faces < 0 ? 90.0 : a.percent;
    if (keeps_scene(a)) return run_simplify_scene(a, method, percent);
    FilterReport report;
    Mesh mesh = read_input(a.input, a.input_args, &report);
    method = a.method.for_mesh(mesh);

    SimplifyOptions options;
    options.method = method;
    a.legality.apply(options);
    a.attributes.apply(options);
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
    write_output(a.output, out);

    double achieved = 100.0 * double(level) / double(n);
    if (a.faces < 0 && level < options.max_collapses)
        std::fprintf(stderr, "%s: only %zu of %zu collapses are legal (%.2f%% of the vertices)\n", a.input.c_str(),
                     level, options.max_collapses, achieved);
    if (a.faces >= 0 && out.triangle_count() > size_t(a.faces))
        std::fprintf(stderr, "%s: no legal collapse left at %zu faces (asked for %lld)%s\n", a.input.c_str(),
                     out.triangle_count(), a.faces, fold_stop_reason(trace.fold_refusals_at_end, options).c_str());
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
            .integer("locked_vertices", (long long)trace.classification.locked_count)
            .num("fold_budget_percent", options.fold_budget_percent); // 0: off
        std::cout << j.dump() << "\n";
    } else {
        std::cout << "Method : " << method_label(method) << "\n";
        if (options.fold_budget_percent > 0)
            std::cout << "Folds  : at most " << options.fold_budget_percent
                      << " % of the surface (--fold-budget off: the paper's plain reading)\n";
        print_paper_summary(std::cout, n, mesh.triangle_count(),
                            a.faces >= 0 ? std::round(achieved * 100) / 100 : percent, level, trace.seconds,
                            out.triangle_count());
    }
    return 0;
}

} // namespace

void add_simplify_command(CLI::App& app, Command* run) {
    auto a = std::make_shared<SimplifyArgs>();
    CLI::App* cmd = app.add_subcommand("simplify", "Simplify a mesh and write the result");
    cmd->add_option("input", a->input, "Input mesh (" + mesh_extension_list() + ")")->required();
    cmd->add_option("-o,--output", a->output, "Output mesh (" + mesh_extension_list() + ")")->required();
    add_method_options(cmd, a->method);
    cmd->add_option("--percent", a->percent, "Percentage of vertices to remove (default 90)")
        ->check(CLI::Range(0.0, 100.0));
    cmd->add_option("--faces", a->faces, "Stop at this many triangles instead")->check(CLI::NonNegativeNumber);
    add_legality_options(cmd, a->legality);
    add_attribute_options(cmd, a->attributes);
    add_input_options(cmd, a->input_args);
    cmd->add_flag("--flatten", a->flatten,
                  "glTF to glTF: read the scene as one mesh in world space and spend one error budget over all of it "
                  "(the output is that one mesh; by default the scene is kept: each mesh simplified alike, nodes, "
                  "skins, animations and every attribute kept)");
    cmd->add_flag("--json", a->json, "Print one JSON object instead of the paper's summary");
    cmd->callback([a, run] { *run = [a] { return run_simplify(*a); }; });
}

} // namespace lodcli
