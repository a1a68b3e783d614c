# wsr-csi-capture. Sources behind wsr::capture::CsiSource: the .dat replay and the simulator (here),
# the OS sources in src/sources/ (netlink: wsr_capture_sources) and the radio side in src/radio/
# (requester, responder, mon0 injection, loopback air: wsr_capture_radio), which the service drives
# from radio_session.cpp. Both libraries are added by services/CMakeLists.txt. The config loader is a
# DDS-free library (tested without DDS).
add_library(wsr_csi_capture_config STATIC src/csi_capture_config.cpp)
target_include_directories(wsr_csi_capture_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wsr_csi_capture_config PUBLIC wsr_service_base wsr_capture_radio wsr_capture_sources wsr_sim)
wsr_target_defaults(wsr_csi_capture_config)
if(WSR_BUILD_DDS)
  set(csi_sources src/main.cpp src/csi_capture_app.cpp src/dat_replay_source.cpp src/source_factory.cpp
                  src/simulated_source.cpp src/radio_session.cpp)
  wsr_add_service(csi-capture wsr-csi-capture SOURCES ${csi_sources} LIBS wsr_csi_capture_config wsr_csi wsr_sim)
  target_link_libraries(wsr-csi-capture PRIVATE wsr_capture_radio wsr_capture_sources nlohmann_json::nlohmann_json)
endif()
