// lodlab's front ends (lodlab, lodview, lodlab_bench): one way to parse the command line and
// one mapping from what went wrong to the message and exit code a user sees.
//
// Exit codes: 0 done; 1 the input could not be used (a one-line "FILE: problem"), out of
// memory, or an internal error; 2 the command line was wrong.
#pragma once

#include "lodlab/mesh.h"
#include "lodlab/version.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <functional>
#include <new>
#include <stdexcept>
#include <string>

namespace lodapp {

/// The command line asks for something that cannot be done; the message is printed after the
/// program's name, exit code 2.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Adds --version, which prints "PROGRAM VERSION".
inline void add_version_flag(CLI::App& app, const std::string& program) {
    app.set_version_flag("--version", program + " " + lod::version_string(), "Print the version and exit");
}

/// Parses the command line. Returns true to go on; false when the program should end now with
/// *exit_code: 0 after --help or --version, 2 after a parse error (CLI11 prints what went wrong).
inline bool parse_command_line(CLI::App& app, int argc, char** argv, int* exit_code) {
    try {
        app.parse(argc, argv);
        return true;
    } catch (const CLI::ParseError& e) {
        *exit_code = app.exit(e) == 0 ? 0 : 2;
        return false;
    }
}

/// Runs `body` and turns what it throws into one line on stderr and an exit code.
inline int run_reporting_errors(const char* program, const std::function<int()>& body) {
    try {
        return body();
    } catch (const UsageError& e) {
        std::fprintf(stderr, "%s: %s\n", program, e.what());
        return 2;
    } catch (const lod::InputError& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "%s: out of memory\n", program);
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: internal error: %s\n", program, e.what());
        return 1;
    }
}

} // namespace lodapp
