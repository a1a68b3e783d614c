#include "commands.hpp"
namespace wsr::cli {
void RegisterEvalCommand(CLI::App&) {}
}  // namespace wsr::cli
