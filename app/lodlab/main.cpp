// lodlab: the command-line face of the core (docs/cli.md). Each subcommand is a file of this
// folder; this one is the command line only.
//
// Exit codes: 0 success, 1 bad input (one line "FILE: problem" on stderr, no output file),
// 2 usage error.
#include "cli_main.h"
#include "cli_support.h"
#include "commands.h"

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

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
    lodcli::Command run;
    lodcli::add_simplify_command(app, &run);
    lodcli::add_build_command(app, &run);
    lodcli::add_extract_command(app, &run);
    lodcli::add_export_command(app, &run);
    lodcli::add_info_command(app, &run);
    lodcli::add_metro_command(app, &run);
    lodcli::add_bake_command(app, &run);
    app.add_subcommand("bench", "The paper's experiments beside meshoptimizer, speed figures (lodlab bench --help)")
        ->allow_extras();
    lodcli::add_menu_command(app, &run);
    int exit_code = 0;
    if (!lodapp::parse_command_line(app, argc, argv, &exit_code)) return exit_code;
    return lodapp::run_reporting_errors("lodlab", [&] { return run ? run() : 2; });
}
