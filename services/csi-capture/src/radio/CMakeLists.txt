# csi-capture OS adaptors, part 2: injection (mon0), the user-space responder, packet-id state, and
# the loopback radio with its channel model; wsr-radio-node runs one robot on the loopback air.
add_library(wsr_capture_radio STATIC mon0_injector.cpp responder_runner.cpp packet_id_state_file.cpp
                                     air_channel.cpp udp_loopback_radio.cpp requester_runner.cpp
                                     air_channel_factory.cpp sim_air_channel.cpp)
target_include_directories(wsr_capture_radio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(wsr_capture_radio PUBLIC wsr_capture_sources wsr_capture wsr_csi wsr_sim)
wsr_target_defaults(wsr_capture_radio)

add_executable(wsr-radio-node loopback_robot_main.cpp)
target_link_libraries(wsr-radio-node PRIVATE wsr_capture_radio CLI11::CLI11 nlohmann_json::nlohmann_json)
wsr_target_defaults(wsr-radio-node)
install(TARGETS wsr-radio-node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
