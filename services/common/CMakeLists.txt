# What every service shares.
#   wsr_service_base  no DDS: the host clocks, replay pacing (and the YAML config reader). The OS
#                     adaptors of csi-capture link it too, so it is built in every configuration.
#   wsr_service       the DDS shell of a service process: arguments, one logger, signals, sd_notify.
add_library(wsr_service_base STATIC src/replay_clock.cpp)
target_include_directories(wsr_service_base PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(wsr_service_base PUBLIC wsr_base)
wsr_target_defaults(wsr_service_base)
if(NOT WSR_BUILD_DDS)
  return()
endif()

add_library(wsr_service STATIC src/config.cpp src/service_main.cpp)
target_link_libraries(wsr_service PUBLIC wsr_service_base wsr_dds yaml-cpp spdlog::spdlog PkgConfig::SYSTEMD
                                         Threads::Threads)
wsr_target_defaults(wsr_service)
