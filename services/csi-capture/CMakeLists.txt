# csi-capture. Three targets:
#   wsr_capture_os          the OS adaptors, DDS-free: every CSI source behind wsr::capture::CsiSource
#                           (src/sources/: .dat replay, simulator, netlink connector, loopback air and the
#                           factory that says what it made) and the radio side (src/radio/: requester,
#                           responder, mon0 injection, packet-id state, RadioSession).
#   wsr_csi_capture_config  the csi_capture: section's loader (DDS-free, tested without DDS).
#   wsr-radio-node          RadioSession without DDS (the protocol test; built in every configuration).
# The service wsr-csi-capture (DDS) is built with WSR_BUILD_DDS.
add_library(wsr_capture_os STATIC
  src/sources/capabilities.cpp
  src/sources/dat_replay_source.cpp
  src/sources/simulated_source.cpp
  src/sources/netlink_connector_source.cpp
  src/sources/air_channel.cpp
  src/sources/sim_air_channel.cpp
  src/sources/udp_loopback_radio.cpp
  src/sources/source_factory.cpp
  src/radio/mon0_injector.cpp
  src/radio/packet_id_state_file.cpp
  src/radio/requester_runner.cpp
  src/radio/responder_runner.cpp
  src/radio/radio_session.cpp)
target_include_directories(wsr_capture_os PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wsr_capture_os PUBLIC wsr_service_base wsr_capture wsr_csi wsr_sim nlohmann_json::nlohmann_json)
wsr_target_defaults(wsr_capture_os)
wsr_unity_build(wsr_capture_os)

add_library(wsr_csi_capture_config STATIC src/csi_capture_config.cpp)
target_include_directories(wsr_csi_capture_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wsr_csi_capture_config PUBLIC wsr_capture_os wsr_service_base)
wsr_target_defaults(wsr_csi_capture_config)

add_executable(wsr-radio-node src/radio/radio_node_main.cpp)
target_link_libraries(wsr-radio-node PRIVATE wsr_csi_capture_config CLI11::CLI11)
target_compile_definitions(wsr-radio-node PRIVATE WSR_VERSION="${PROJECT_VERSION}")
wsr_target_defaults(wsr-radio-node)
install(TARGETS wsr-radio-node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(WSR_BUILD_DDS)
  wsr_add_service(csi-capture wsr-csi-capture SOURCES src/main.cpp src/csi_capture_app.cpp
                  LIBS wsr_csi_capture_config)
endif()
