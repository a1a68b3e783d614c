#pragma once
// Subcommands of 'wsr'. Each Register* adds one subcommand to 'app'; the callback ends through
// CLI::RuntimeError(exit code) on failure, after printing one clear line to stderr (exit_codes.hpp).
// ('wsr bench' is registered by the benchmark library, bench/aoa_bench.hpp.)

#include <CLI/CLI.hpp>

#include "doctor_probes.hpp"

namespace wsr::cli {

void RegisterAoaCommand(CLI::App& app);         // wsr aoa
void RegisterEvalCommand(CLI::App& app);        // wsr eval
void RegisterProfilePngCommand(CLI::App& app);  // wsr profile-png
void RegisterSimulateCommand(CLI::App& app);    // wsr simulate
// wsr doctor: 'dds' holds the DDS probes (MakeDoctorDdsProbes in a DDS build, empty otherwise).
void RegisterDoctorCommand(CLI::App& app, doctor::DdsProbes dds);
#ifdef WSR_WITH_DDS
void RegisterRequestCommand(CLI::App& app);   // wsr request
void RegisterEchoCommand(CLI::App& app);      // wsr echo
void RegisterStatusCommand(CLI::App& app);    // wsr status
void RegisterDemoCommand(CLI::App& app);      // wsr demo
void RegisterSecurityCommand(CLI::App& app);  // wsr security (cmd_security.cpp)
doctor::DdsProbes MakeDoctorDdsProbes();      // doctor_dds.cpp
#endif

}  // namespace wsr::cli
