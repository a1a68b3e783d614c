#include "commands.hpp"
namespace wsr::cli {
void RegisterAoaCommand(CLI::App&) {}
void RegisterProfilePngCommand(CLI::App&) {}
}  // namespace wsr::cli
