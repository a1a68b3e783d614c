# wsr-csi-capture. Sources behind wsr::capture::CsiSource: the .dat replay and the simulator (here),
# the OS sources in src/sources/ (netlink: wsr_capture_sources) and the radio side in src/radio/
# (requester, responder, mon0 injection, loopback air: wsr_capture_radio), which the service drives
# from radio_session.cpp. tests/{unit,integration}/capture add the same two directories only when the
# service tree has not (one definition of each target, whatever configures first).
set(csi_sources src/main.cpp src/csi_capture_app.cpp src/dat_replay_source.cpp src/source_factory.cpp
                src/simulated_source.cpp src/radio_config.cpp src/radio_session.cpp)
wsr_add_service(csi-capture wsr-csi-capture SOURCES ${csi_sources} LIBS wsr_csi wsr_sim wsr_sim_scenario)
if(NOT TARGET wsr_capture_sources)
  add_subdirectory(src/sources)
endif()
if(NOT TARGET wsr_capture_radio)
  add_subdirectory(src/radio)
endif()
target_link_libraries(wsr-csi-capture PRIVATE wsr_capture_radio wsr_capture_sources nlohmann_json::nlohmann_json)
target_compile_definitions(wsr-csi-capture PRIVATE WSR_HAVE_NETLINK_SOURCE=1)
