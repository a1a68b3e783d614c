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
  wsr_add_catch_test(cli_dds SOURCES dds_cli_test.cpp LIBS wsr_dataset nlohmann_json::nlohmann_json
                     SANITIZE_SPEC "[sanitize]")
  target_compile_definitions(cli_dds PRIVATE WSR_CLI_PATH="$<TARGET_FILE:wsr>")
  add_dependencies(cli_dds wsr wsr-csi-capture wsr-pose-provider wsr-pairing-service wsr-aoa-engine wsr-localizer)
endif()
# wsr doctor in a private network namespace (veth as mon0, a fake connector source): the healthy case and
# each missing piece with its own line (root and unshare; skipped with 77 otherwise).
if(WSR_BUILD_DDS)
  set(WSR_DOCTOR_DDS ON)
else()
  set(WSR_DOCTOR_DDS OFF)
endif()
foreach(case healthy no-interface interface-down no-records no-capability unit-ambient state-unwritable bad-profile
             bad-config)
  add_test(NAME cli_doctor_${case}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/doctor_test.py --wsr $<TARGET_FILE:wsr>
                   --source-dir ${CMAKE_SOURCE_DIR} --work ${CMAKE_BINARY_DIR}/test-output --dds ${WSR_DOCTOR_DDS}
                   --case ${case})
  set_tests_properties(cli_doctor_${case} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()
if(WSR_BUILD_DDS)
  # The team check: pose-providers in the namespace (loopback DDS), heard by the doctor.
  foreach(case team team-missing)
    add_test(NAME cli_doctor_${case}
             COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/doctor_test.py --wsr $<TARGET_FILE:wsr>
                     --source-dir ${CMAKE_SOURCE_DIR} --work ${CMAKE_BINARY_DIR}/test-output --dds ON --case ${case}
                     --pose-provider $<TARGET_FILE:wsr-pose-provider>)
    set_tests_properties(cli_doctor_${case} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  endforeach()
endif()
wsr_add_catch_test(cli_doctor_checks SOURCES doctor_checks_test.cpp LIBS wsr_cli_commands)
