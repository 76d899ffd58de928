// lodlab menu: the paper's Fig. 17 text dialogue on stdin and stdout.
#include "commands.h"
#include "lodlab/io.h"
#include "lodlab/sequence.h"
#include "lodlab/simplify.h"

#include <cstdio>
#include <iostream>
#include <memory>
#include <unistd.h>

using namespace lod;
using lodapp::UsageError;

namespace lodcli {

namespace {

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
    if (!output.empty()) write_output(output, out);
    print_paper_summary(std::cout, mesh.vertex_count(), mesh.triangle_count(), percent, seq.collapse_count(),
                        trace.seconds, out.triangle_count());
    if (!output.empty()) std::cout << "Written to " << output << "\n";
    return 0;
}

} // namespace

void add_menu_command(CLI::App& app, Command* run) {
    struct MenuArgs {
        std::string input, output;
    };
    auto a = std::make_shared<MenuArgs>();
    CLI::App* cmd = app.add_subcommand("menu", "The paper's Fig. 17 dialogue on stdin/stdout");
    cmd->add_option("input", a->input, "Input mesh (asked for when missing)");
    cmd->add_option("-o,--output", a->output, "Write the simplified mesh here");
    cmd->callback([a, run] { *run = [a] { return run_menu(a->input, a->output); }; });
}

} // namespace lodcli
