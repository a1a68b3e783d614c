# wsr_sim_scenario: loads config/scenarios/*.yaml into wsr::sim::Scenario with named errors.
add_library(wsr_sim_scenario STATIC scenario_loader.cpp)
target_link_libraries(wsr_sim_scenario PUBLIC wsr_sim PRIVATE yaml-cpp)
target_include_directories(wsr_sim_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_target_properties(wsr_sim_scenario PROPERTIES POSITION_INDEPENDENT_CODE ON)
wsr_target_defaults(wsr_sim_scenario)
