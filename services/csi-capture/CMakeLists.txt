# wsr-csi-capture. Sources behind wsr::capture::CsiSource: the .dat replay and the simulator (here),
# the OS sources in src/sources/ (netlink: wsr_capture_sources) and the radio side in src/radio/
# (requester, responder, mon0 injection, loopback air: wsr_capture_radio), which the service drives
# from radio_session.cpp. Both libraries are added by services/CMakeLists.txt.
set(csi_sources src/main.cpp src/csi_capture_app.cpp src/dat_replay_source.cpp src/source_factory.cpp
                src/simulated_source.cpp src/radio_config.cpp src/radio_session.cpp)
wsr_add_service(csi-capture wsr-csi-capture SOURCES ${csi_sources} LIBS wsr_csi wsr_sim wsr_sim_scenario)
target_link_libraries(wsr-csi-capture PRIVATE wsr_capture_radio wsr_capture_sources nlohmann_json::nlohmann_json)
