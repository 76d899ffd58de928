// lodlab build: every method's whole progressive sequence into a .lodseq (docs/lodseq.md).
#include "cli_support.h"
#include "commands.h"
#include "lodlab/io.h"
#include "lodlab/level_error.h"
#include "lodlab/lodseq.h"
#include "lodlab/parallel.h"
#include "lodlab/scene.h"
#include "lodlab/sequence.h"
#include "lodlab/simplify.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>

using namespace lod;
using lodapp::Json;
using lodapp::JsonValue;
using lodapp::MultiProgress;
using lodapp::Progress;
using lodapp::UsageError;

namespace lodcli {

namespace {

struct BuildArgs {
    std::string input, output;
    std::string methods = "all";
    std::vector<std::string> blends;
    std::string ratios = "paper";
    LegalityArgs legality;
    AttributeArgs attributes;
    InputArgs input_args;
    unsigned threads = 0;
    size_t measure_samples = LevelErrorOptions{}.samples;
    bool flatten = false;
    bool json = false;
};

// A glTF input keeps its scene (docs/lodseq.md, "Scenes") unless asked to flatten it, as in
// lodlab simplify.
bool keeps_scene(const BuildArgs& a) { return is_gltf_path(a.input) && !a.flatten && a.input_args.keeps_scene(); }

// Every mesh some node draws, on its own and in its own space, with every method: what lodlab
// extract writes back into the scene. Unmeasured: a part's levels are picked by count.
bool build_parts(const BuildArgs& a, const std::vector<MethodDescriptor>& methods, LodFile* file) {
    std::string bytes = read_file(a.input);
    file->source_size = bytes.size();
    file->source_checksum = file_checksum(bytes);
    GltfScene scene = GltfScene::read(a.input); // its warnings were printed when the base was read
    for (size_t k = 0; k < scene.mesh_count(); ++k) {
        if (!scene.has_triangles(k) || scene.instance_count(k) == 0) continue;
        ScenePart part;
        part.mesh = uint32_t(k);
        part.base = scene.mesh(k, &part.filter);
        if (part.base.triangle_count() == 0) continue; // written as it was
        part.sequences.resize(methods.size());
        file->parts.push_back(std::move(part));
    }
    if (file->parts.empty()) return true;
    std::vector<char> cancelled(file->parts.size() * methods.size(), 0);
    Progress progress("scene meshes");
    std::function<bool(double)> draw = progress.callback();
    std::vector<double> done(cancelled.size(), 0.0);
    std::mutex mutex;
    const unsigned per_job = threads_per_job(a.threads, cancelled.size());
    parallel_for(cancelled.size(), a.threads, [&](size_t job) {
        ScenePart& part = file->parts[job / methods.size()];
        size_t i = job % methods.size();
        SimplifyOptions options;
        options.method = methods[i];
        a.legality.apply(options);
        a.attributes.apply(options);
        options.threads = per_job;
        options.progress = [&, job](double f) {
            std::lock_guard<std::mutex> lock(mutex);
            done[job] = f;
            double sum = 0;
            for (double d : done)
                sum += d;
            return draw(sum / double(done.size()));
        };
        CollapseTrace trace = simplify(part.base, options);
        if (trace.cancelled) {
            cancelled[job] = 1;
            return;
        }
        part.sequences[i] = build_sequence(part.base, trace, methods[i]);
    });
    progress.finish();
    return std::find(cancelled.begin(), cancelled.end(), 1) == cancelled.end();
}

int run_build(const BuildArgs& a) {
    if (file_extension(a.output) != "lodseq") throw UsageError(a.output + ": output must end in .lodseq");
    a.legality.fold_budget_percent(); // a bad value is a usage error before any work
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
    file.base = read_mesh(a.input, &file.filter, a.input_args.filter());
    for (const std::string& w : file.filter.warnings) {
        const std::string flat = "read as one mesh in world space";
        if (keeps_scene(a) && w.compare(0, flat.size(), flat) == 0)
            std::fprintf(stderr,
                         "%s: warning: the base mesh (what the viewer shows) is %s; the scene is kept whole "
                         "for lodlab extract\n",
                         a.input.c_str(), w.c_str());
        else
            std::fprintf(stderr, "%s: warning: %s\n", a.input.c_str(), w.c_str());
    }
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
    // fewer methods than threads: the threads left over share a method's fold estimates, and
    // then measure its levels (the same sequence and readings for any count)
    const unsigned per_method = threads_per_job(a.threads, order.size());
    {
        MultiProgress progress(labels);
        parallel_for(order.size(), a.threads, [&](size_t k) {
            size_t i = order[k];
            SimplifyOptions options;
            options.method = methods[i];
            a.legality.apply(options);
            a.attributes.apply(options);
            options.threads = per_method;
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
            if (!measure_levels(
                    meter, file.base, &file.sequences[i], [](double) { return !Progress::interrupted(); }, per_method))
                cancelled[i] = 1;
            measure_seconds[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        });
    }
    if (std::find(cancelled.begin(), cancelled.end(), 1) == cancelled.end() && !Progress::interrupted() &&
        keeps_scene(a) && !build_parts(a, methods, &file))
        cancelled[0] = 1;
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
    if (!a.json && !file.parts.empty())
        std::printf("scene kept: %zu mesh%s, each with every method in its own space (lodlab extract to "
                    ".gltf/.glb writes a level back into %s)\n",
                    file.parts.size(), file.parts.size() == 1 ? "" : "es", a.input.c_str());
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
        if (!file.parts.empty()) j.str("scene", "kept").integer("scene_meshes", (long long)file.parts.size());
        std::cout << j.dump() << "\n";
    } else {
        std::printf("wrote %s (%zu bytes, %.1f bytes per triangle)\n", a.output.c_str(), bytes.size(),
                    double(bytes.size()) / double(file.base.triangle_count()));
    }
    return 0;
}

} // namespace

void add_build_command(CLI::App& app, Command* run) {
    auto a = std::make_shared<BuildArgs>();
    CLI::App* cmd = app.add_subcommand("build", "Precompute progressive sequences into a .lodseq file");
    cmd->add_option("input", a->input, "Input mesh")->required();
    cmd->add_option("-o,--output", a->output, "Output .lodseq")->required();
    cmd->add_option("--methods", a->methods,
                    "all (the 8 canonical methods), none, or a comma list of: " + measure_names() + " fastest");
    cmd->add_option("--blend", a->blends, "Add a blended sequence (repeatable), e.g. pvlod=95,vollod=60");
    cmd->add_option("--ratios", a->ratios, "Ratios for blends: paper or auto")->check(CLI::IsMember({"paper", "auto"}));
    add_legality_options(cmd, a->legality);
    add_attribute_options(cmd, a->attributes);
    add_input_options(cmd, a->input_args);
    cmd->add_option("--threads", a->threads,
                    "Threads: methods built at once, and where threads are left over, the fold estimates and the "
                    "measured levels of one shared among them (default: the hardware's threads)")
        ->check(CLI::Range(1, 1024));
    cmd->add_option("--measure-samples", a->measure_samples,
                    "Face samples per level of the measured error that automatic LOD uses (default " +
                        std::to_string(LevelErrorOptions{}.samples) +
                        "; 0: store none, the viewer then falls back to the estimate)");
    cmd->add_flag("--flatten", a->flatten,
                  "From a glTF: store the flattened asset only, not each mesh of the scene for lodlab extract");
    cmd->add_flag("--json", a->json, "Print one JSON object");
    cmd->callback([a, run] { *run = [a] { return run_build(*a); }; });
}

} // namespace lodcli
