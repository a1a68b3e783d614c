# The 'wsr' command line: offline bearings and evaluation, simulator, and the DDS tools (request, echo,
# status, demo). `wsr bench` comes from bench/.
add_library(wsr_cli_commands STATIC
  exit_codes.cpp
  cmd_aoa.cpp
  cmd_eval.cpp
  eval_report.cpp
  cmd_profile_png.cpp
  cmd_simulate.cpp
  cmd_doctor.cpp
  doctor_checks.cpp
  doctor_probes.cpp
  bearing_options.cpp
  results_json.cpp
  plot.cpp
  canvas.cpp
  progress_bar.cpp
  demo_team.cpp
  demo_config.cpp
  demo_report.cpp
  process_supervisor.cpp)
# wsr doctor reads a robot config with every service's loader and probes with csi-capture's own
# netlink and capability code (wsr_capture_os, through the csi-capture config library).
target_link_libraries(wsr_cli_commands PUBLIC wsr_core wsr_dataset wsr_sim wsr_service_base CLI11::CLI11
                                       wsr_csi_capture_config wsr_pose_provider_config wsr_pairing_config
                                       wsr_aoa_engine_config wsr_localizer_config
                                       nlohmann_json::nlohmann_json PkgConfig::CAIRO PRIVATE yaml-cpp)
target_include_directories(wsr_cli_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
wsr_target_defaults(wsr_cli_commands)
wsr_unity_build(wsr_cli_commands)

add_executable(wsr main.cpp)
target_link_libraries(wsr PRIVATE wsr_cli_commands wsr_aoa_bench)  # wsr bench: bench/aoa_bench.hpp
target_compile_definitions(wsr PRIVATE WSR_VERSION="${PROJECT_VERSION}")
wsr_target_defaults(wsr)
install(TARGETS wsr RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(WSR_BUILD_DDS)
  add_library(wsr_cli_dds_commands STATIC
    dds_options.cpp
    dds_json.cpp
    cmd_request.cpp
    cmd_echo.cpp
    cmd_status.cpp
    cmd_demo.cpp
    doctor_dds.cpp
    demo_run.cpp
    cmd_security.cpp
    security_keystore.cpp)
  # wsr security: certificates and S/MIME signatures with Debian's OpenSSL (libcrypto).
  target_link_libraries(wsr_cli_dds_commands PUBLIC wsr_cli_commands wsr_dds PRIVATE OpenSSL::Crypto)
  target_compile_definitions(wsr_cli_dds_commands PUBLIC WSR_WITH_DDS=1)
  # wsr demo's default scenario, for a wsr run from this build tree (wherever the build directory is).
  target_compile_definitions(wsr_cli_dds_commands PRIVATE WSR_SOURCE_TREE_DIR="${PROJECT_SOURCE_DIR}"
                                                          WSR_BUILD_TREE_DIR="${PROJECT_BINARY_DIR}")
  wsr_target_defaults(wsr_cli_dds_commands)
  wsr_unity_build(wsr_cli_dds_commands)
  target_link_libraries(wsr PRIVATE wsr_cli_dds_commands)
endif()
