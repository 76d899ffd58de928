// lodlab extract: one level of a stored sequence as a mesh.
#include "cli_support.h"
#include "commands.h"
#include "lodlab/io.h"
#include "lodlab/lodseq.h"
#include "lodlab/sequence.h"

#include <cstdio>
#include <iostream>
#include <memory>

using namespace lod;
using lodapp::Json;
using lodapp::UsageError;

namespace lodcli {

namespace {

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
    write_output(a.output, out);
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

} // namespace

void add_extract_command(CLI::App& app, Command* run) {
    auto a = std::make_shared<ExtractArgs>();
    CLI::App* cmd = app.add_subcommand("extract", "Write one level of a .lodseq as a mesh");
    cmd->add_option("input", a->input, "Input .lodseq")->required();
    cmd->add_option("-o,--output", a->output, "Output mesh")->required();
    cmd->add_option("--method", a->method, "Method name as 'lodlab info' lists it, or #INDEX (default: the first)");
    cmd->add_option("--percent", a->percent, "Percentage of vertices removed")->check(CLI::Range(0.0, 100.0));
    cmd->add_option("--faces", a->faces, "Coarsest level with at most this many triangles")
        ->check(CLI::NonNegativeNumber);
    cmd->add_flag("--json", a->json, "Print one JSON object");
    cmd->callback([a, run] { *run = [a] { return run_extract(*a); }; });
}

} // namespace lodcli
