#pragma once
// How `wsr` and every subcommand end: 0 ok, 1 runtime failure, 2 usage or config error. A subcommand's
// callback ends with CLI::RuntimeError(code) after one line on stderr; RunApp turns that, CLI11's own
// parse errors and --help/--version into the process's exit code.

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace wsr::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  // something failed at run time (a service, DDS, a write)
inline constexpr int kExitUsage = 2;    // bad flags, bad input files, bad config

// Prints "wsr <command>: error: <message>" to stderr and ends the command with 'exit_code'.
[[noreturn]] void Fail(const std::string& command, const std::string& message, int exit_code);

// A subcommand callback running 'run': an InputError (bad input: a file, a config, a flag) ends it
// with kExitUsage, any other exception with kExitFailure, each after one line on stderr.
std::function<void()> Guarded(const std::string& command, std::function<void()> run);

// Parses and runs 'app' and returns the process exit code: the subcommand's, kExitUsage for a parse
// error (after CLI11's message on stderr), kExitOk for --help and --version (printed to stdout).
int RunApp(CLI::App& app, int argc, char** argv);

}  // namespace wsr::cli
