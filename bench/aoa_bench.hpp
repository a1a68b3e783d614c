#pragma once
// The AOA engine benchmark: times the fast Bartlett engine against the double-precision direct sum in
// one process and prints one JSON line per configuration. Registered as 'wsr bench' by the wsr tool
// and as 'wsr-bench bench' by the standalone program, from this one implementation.

#include <CLI/CLI.hpp>

namespace wsr::bench {

// Adds the 'bench' subcommand to 'app'. On bad options or input the callback prints one line to
// stderr and throws CLI::RuntimeError(2).
CLI::App* RegisterBenchCommand(CLI::App& app);

}  // namespace wsr::bench
