# Capture: pure logic (common/src/capture) and the OS adaptors (services/csi-capture/src/{sources,radio}).
wsr_add_catch_test(unit_capture
  SOURCES connector_test.cpp mpdu_test.cpp scheduler_test.cpp stock_pairing_test.cpp dat_logger_test.cpp
          channel_token_test.cpp
  LIBS wsr_capture nlohmann_json::nlohmann_json)

# The OS adaptors live with the service; add them here when the service tree has not (yet).
if(NOT TARGET wsr_capture_radio)
  add_subdirectory(${CMAKE_SOURCE_DIR}/services/csi-capture/src/radio ${CMAKE_BINARY_DIR}/capture_os/radio)
endif()
wsr_add_catch_test(unit_capture_os SOURCES netlink_source_test.cpp
  LIBS wsr_capture_sources Threads::Threads)
# The radio adaptors: packet-id state file, responder runner, two loopback radios in one process.
wsr_add_catch_test(unit_capture_radio SOURCES radio_test.cpp LIBS wsr_capture_radio)

# Until tests/integration/CMakeLists.txt adds it (add_subdirectory(capture)), build the capture
# protocol test from here.
set(_integration_lists ${CMAKE_SOURCE_DIR}/tests/integration/CMakeLists.txt)
set(_integration_has_capture -1)
if(EXISTS ${_integration_lists})
  file(READ ${_integration_lists} _integration_text)
  string(FIND "${_integration_text}" "add_subdirectory(capture" _integration_has_capture)
endif()
if(_integration_has_capture EQUAL -1 OR NOT WSR_BUILD_DDS)
  add_subdirectory(${CMAKE_SOURCE_DIR}/tests/integration/capture ${CMAKE_BINARY_DIR}/tests/integration/capture)
endif()
