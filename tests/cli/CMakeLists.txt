# The 'wsr' command run as a process on real files, and its config loader.
wsr_add_catch_test(cli_wsr SOURCES wsr_cli_test.cpp LIBS wsr_base nlohmann_json::nlohmann_json)
target_compile_definitions(cli_wsr PRIVATE WSR_CLI_PATH="$<TARGET_FILE:wsr>")
add_dependencies(cli_wsr wsr)
wsr_add_catch_test(cli_config SOURCES config_test.cpp LIBS wsr_cli_commands)
wsr_add_catch_test(cli_plot SOURCES plot_test.cpp LIBS wsr_cli_commands)
target_compile_definitions(cli_plot PRIVATE WSR_CLI_PATH="$<TARGET_FILE:wsr>")
add_dependencies(cli_plot wsr)
# The demo's DDS-free units (team, configs read back by the services' loaders, report, supervisor).
wsr_add_catch_test(cli_demo_units SOURCES demo_units_test.cpp
                   LIBS wsr_cli_commands wsr_aoa_engine_config wsr_csi_capture_config wsr_localizer_config
                        wsr_pairing_config wsr_pose_provider_config)
if(WSR_BUILD_DDS)
  # The DDS subcommands as processes (wsr demo runs the services of this build tree).
  wsr_add_catch_test(cli_dds SOURCES dds_cli_test.cpp LIBS wsr_dataset nlohmann_json::nlohmann_json)
  target_compile_definitions(cli_dds PRIVATE WSR_CLI_PATH="$<TARGET_FILE:wsr>")
  add_dependencies(cli_dds wsr wsr-csi-capture wsr-pose-provider wsr-pairing-service wsr-aoa-engine wsr-localizer)
endif()
