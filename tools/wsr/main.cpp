// wsr: WiFi relative-bearing sensor — command line.
#include <cstdio>
#include <exception>

#include "aoa_bench.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"wsr: WiFi relative bearings for robot teams (synthetic-aperture AOA from CSI)"};
  app.require_subcommand(1);
  wsr::cli::RegisterAoaCommand(app);
  wsr::cli::RegisterEvalCommand(app);
  wsr::cli::RegisterProfilePngCommand(app);
  wsr::bench::RegisterBenchCommand(app);
  wsr::cli::RegisterSimulateCommand(app);
#ifdef WSR_WITH_DDS
  wsr::cli::RegisterDdsCommands(app);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wsr: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
