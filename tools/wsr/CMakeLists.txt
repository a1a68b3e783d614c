# The 'wsr' command line: offline bearings and evaluation, benchmark, simulator, and DDS tools.
add_library(wsr_cli_commands STATIC
  cmd_aoa.cpp
  cmd_eval.cpp
  cmd_simulate.cpp
  bearing_options.cpp
  results_json.cpp
  plot.cpp
  canvas.cpp
  progress_bar.cpp)
target_link_libraries(wsr_cli_commands PUBLIC wsr_core wsr_dataset wsr_sim wsr_service_base CLI11::CLI11
                                       nlohmann_json::nlohmann_json PkgConfig::CAIRO)
target_include_directories(wsr_cli_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
wsr_target_defaults(wsr_cli_commands)

add_executable(wsr main.cpp)
target_link_libraries(wsr PRIVATE wsr_cli_commands wsr_aoa_bench)  # wsr bench: bench/aoa_bench.hpp
wsr_target_defaults(wsr)
if(WSR_BUILD_DDS)
  target_sources(wsr PRIVATE dds_commands.cpp)
  target_link_libraries(wsr PRIVATE wsr_dds)
  target_compile_definitions(wsr PRIVATE WSR_WITH_DDS=1)
endif()
install(TARGETS wsr RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
