// wsr: WiFi relative-bearing sensor — command line.
#include "aoa_bench.hpp"
#include "commands.hpp"
#ifdef WSR_WITH_DDS
#include "dds_options.hpp"
#endif
#include "exit_codes.hpp"

int main(int argc, char** argv) {
  CLI::App app{"wsr: WiFi relative bearings for robot teams (synthetic-aperture AOA from CSI)"};
  app.set_version_flag("--version", std::string("wsr ") + WSR_VERSION);
  app.require_subcommand(1);
  wsr::cli::RegisterAoaCommand(app);
  wsr::cli::RegisterEvalCommand(app);
  wsr::cli::RegisterProfilePngCommand(app);
  wsr::bench::RegisterBenchCommand(app);
  wsr::cli::RegisterSimulateCommand(app);
#ifdef WSR_WITH_DDS
  wsr::cli::RouteFastDdsLogToStderr();
  wsr::cli::RegisterRequestCommand(app);
  wsr::cli::RegisterEchoCommand(app);
  wsr::cli::RegisterStatusCommand(app);
  wsr::cli::RegisterDemoCommand(app);
  wsr::cli::RegisterSecurityCommand(app);
  wsr::cli::RegisterDoctorCommand(app, wsr::cli::MakeDoctorDdsProbes());
#else
  wsr::cli::RegisterDoctorCommand(app, {});
#endif
  return wsr::cli::RunApp(app, argc, argv);
}
