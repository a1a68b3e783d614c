#pragma once
// Subcommands of 'wsr'. Each Register* adds one subcommand to 'app'; the callback returns through
// CLI::RuntimeError(exit_code) on failure, after printing one clear line to stderr. ('wsr bench' is
// registered by the benchmark library, bench/aoa_bench.hpp.)

#include <CLI/CLI.hpp>

namespace wsr::cli {

void RegisterAoaCommand(CLI::App& app);         // wsr aoa
void RegisterEvalCommand(CLI::App& app);        // wsr eval
void RegisterProfilePngCommand(CLI::App& app);  // wsr profile-png
void RegisterSimulateCommand(CLI::App& app);    // wsr simulate
#ifdef WSR_WITH_DDS
void RegisterDdsCommands(CLI::App& app);  // wsr request | echo | status | demo
#endif

}  // namespace wsr::cli
