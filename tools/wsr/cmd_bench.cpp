// wsr bench — placeholder until the fast AOA engine lands.
#include "commands.hpp"
namespace wsr::cli {
void RegisterBenchCommand(CLI::App&) {}
}  // namespace wsr::cli
