# The multi-robot CSI simulator (issue: csi-capture without a robot).
# wsr_sim: pure core (no clocks, no logging; seeded RNG), plus the dataset-layout writer (JSON).
add_library(wsr_sim STATIC
  channel_model.cpp
  csi_synth.cpp
  dataset_writer.cpp
  motion.cpp
  scenario.cpp
  simulated_team.cpp)
target_link_libraries(wsr_sim PUBLIC wsr_base wsr_csi wsr_trajectory
                              PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(wsr_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
wsr_target_defaults(wsr_sim)
wsr_unity_build(wsr_sim)

# YAML scenario files -> typed Scenario: services/common (wsr_service_base), outside the pure core.
