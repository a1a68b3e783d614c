# Simulator tests (wsr_sim): formats, channel physics, protocol/pairing, bearings, scenarios.
set(WSR_SIM_LIBS wsr_sim wsr_csi wsr_trajectory wsr_channel wsr_pipeline)
foreach(t channel format pairing bearing live multi_requester)
  wsr_add_catch_test(sim_${t} SOURCES sim_${t}_test.cpp LIBS ${WSR_SIM_LIBS} wsr_dataset wsr_service_base
                     nlohmann_json::nlohmann_json)
endforeach()
wsr_add_catch_test(sim_scenario SOURCES sim_scenario_test.cpp LIBS ${WSR_SIM_LIBS} wsr_service_base)
# The real binary: wsr simulate, then wsr eval on its output.
wsr_add_catch_test(sim_cli SOURCES sim_cli_test.cpp LIBS wsr_dataset nlohmann_json::nlohmann_json)
add_dependencies(sim_cli wsr)
# Not a test: prints the accuracy table of docs/simulation.md.
add_executable(sim_accuracy_table sim_accuracy_table.cpp)
target_link_libraries(sim_accuracy_table PRIVATE ${WSR_SIM_LIBS} wsr_service_base wsr_test_support)
wsr_target_defaults(sim_accuracy_table)
# csi-capture's simulated source (in its OS adaptors library).
wsr_add_catch_test(sim_live_source SOURCES sim_live_source_test.cpp LIBS ${WSR_SIM_LIBS} wsr_capture_os)
# Not a test: prints the near-field tables of docs/accuracy.md (range by distance and aperture).
add_executable(sim_near_field_table sim_near_field_table.cpp)
target_link_libraries(sim_near_field_table PRIVATE ${WSR_SIM_LIBS} wsr_service_base wsr_test_support)
wsr_target_defaults(sim_near_field_table)
