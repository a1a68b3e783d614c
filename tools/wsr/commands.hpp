#pragma once
// Subcommands of 'wsr'. Each Register* adds one subcommand to 'app'; the callback ends through
// CLI::RuntimeError(exit code) on failure, after printing one clear line to stderr (exit_codes.hpp).
// ('wsr bench' is registered by the benchmark library, bench/aoa_bench.hpp.)

#include <CLI/CLI.hpp>

namespace wsr::cli {

void RegisterAoaCommand(CLI::App& app);         // wsr aoa
void RegisterEvalCommand(CLI::App& app);        // wsr eval
void RegisterProfilePngCommand(CLI::App& app);  // wsr profile-png
void RegisterSimulateCommand(CLI::App& app);    // wsr simulate
#ifdef WSR_WITH_DDS
void RegisterRequestCommand(CLI::App& app);  // wsr request
void RegisterEchoCommand(CLI::App& app);     // wsr echo
void RegisterStatusCommand(CLI::App& app);   // wsr status
void RegisterDemoCommand(CLI::App& app);     // wsr demo
#endif

}  // namespace wsr::cli
