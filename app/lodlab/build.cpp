// lodlab build: every method's whole progressive sequence into a .lodseq (docs/lodseq.md).
#include "cli_support.h"
#include "commands.h"
#include "lodlab/io.h"
#include "lodlab/level_error.h"
#include "lodlab/lodseq.h"
#include "lodlab/parallel.h"
#include "lodlab/sequence.h"
#include "lodlab/simplify.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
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
    bool json = false;
};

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
    file.base = read_input(a.input, a.input_args, &file.filter);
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
            a.attributes.apply(options);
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
    cmd->add_option("--threads", a->threads, "Methods built at once (default: the hardware's threads)")
        ->check(CLI::Range(1, 1024));
    cmd->add_option("--measure-samples", a->measure_samples,
                    "Face samples per level of the measured error that automatic LOD uses (default " +
                        std::to_string(LevelErrorOptions{}.samples) +
                        "; 0: store none, the viewer then falls back to the estimate)");
    cmd->add_flag("--json", a->json, "Print one JSON object");
    cmd->callback([a, run] { *run = [a] { return run_build(*a); }; });
}

} // namespace lodcli
