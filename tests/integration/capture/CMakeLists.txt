# Capture protocol tests on the loopback air (127.0.0.1 only), a team configured from the shipped
# config/robots/loopback-*.yaml (loopback_team.*): wsr-radio-node processes (no DDS: every
# configuration, the sanitizer stage included), and the same protocol through the real service when
# the DDS services are built.
wsr_add_catch_test(integration_capture_protocol SOURCES protocol_test.cpp loopback_team.cpp
  LIBS wsr_capture_os wsr_channel wsr_pipeline yaml-cpp nlohmann_json::nlohmann_json)
target_compile_definitions(integration_capture_protocol PRIVATE
  WSR_RADIO_NODE="$<TARGET_FILE:wsr-radio-node>")
add_dependencies(integration_capture_protocol wsr-radio-node)
# Sanitizer builds start processes several times slower: the tests give them more time before t0.
if(WSR_SANITIZE)
  target_compile_definitions(integration_capture_protocol PRIVATE WSR_SLOW_BUILD=1)
endif()
if(NOT WSR_BUILD_DDS)
  return()
endif()

# wsr-csi-capture processes, CSI checked over DDS as well.
wsr_add_catch_test(integration_capture_service SOURCES service_protocol_test.cpp loopback_team.cpp
  LIBS wsr_dds wsr_capture_os wsr_channel wsr_pipeline yaml-cpp nlohmann_json::nlohmann_json
  SANITIZE_SPEC "[sanitize]")
target_compile_definitions(integration_capture_service PRIVATE
  WSR_CSI_CAPTURE="$<TARGET_FILE:wsr-csi-capture>")
add_dependencies(integration_capture_service wsr-csi-capture)
if(WSR_SANITIZE)
  target_compile_definitions(integration_capture_service PRIVATE WSR_SLOW_BUILD=1)
endif()
