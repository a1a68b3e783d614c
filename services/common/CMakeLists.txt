# What every service shares.
#   wsr_service_base  no DDS: the host clocks, replay pacing, and the one YAML reader (wsr/config/) with
#                     the loaders every service and tool shares: robot and dds sections, bearing
#                     settings, config/offline.yaml, simulator scenarios. Built in every configuration
#                     (the CLI, csi-capture's OS adaptors and the per-service config libraries use it).
#   wsr_service       the DDS shell of a service process: arguments (CLI11), one logger (journal or
#                     stderr, Fast DDS's log routed into it), signals, sd_notify.
add_library(wsr_service_base STATIC
  src/replay_clock.cpp
  src/node.cpp
  src/robot_config.cpp
  src/bearing_config.cpp
  src/offline_config.cpp
  src/scenario_loader.cpp)
target_include_directories(wsr_service_base PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(wsr_service_base PUBLIC wsr_base wsr_csi wsr_pipeline wsr_sim PRIVATE yaml-cpp)
wsr_target_defaults(wsr_service_base)
wsr_unity_build(wsr_service_base)
# Node::Impl (external linkage) holds node.cpp's file-local types: fine in its own unit, a
# -Wsubobject-linkage warning once included into a combined one.
set_source_files_properties(src/node.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
if(NOT WSR_BUILD_DDS)
  return()
endif()

add_library(wsr_service STATIC src/service_main.cpp src/log_setup.cpp)
target_link_libraries(wsr_service PUBLIC wsr_service_base wsr_dds spdlog::spdlog PkgConfig::SYSTEMD Threads::Threads
                                  PRIVATE CLI11::CLI11)
# --version prints the project's version.
target_compile_definitions(wsr_service PRIVATE WSR_VERSION="${PROJECT_VERSION}")
wsr_target_defaults(wsr_service)
