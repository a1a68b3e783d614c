// wsr simulate — placeholder until the simulator lands.
#include "commands.hpp"
namespace wsr::cli {
void RegisterSimulateCommand(CLI::App&) {}
}  // namespace wsr::cli
