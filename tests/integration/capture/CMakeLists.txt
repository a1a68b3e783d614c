# Capture protocol tests: several wsr-radio-node processes on the loopback radio (127.0.0.1 only).
if(NOT TARGET wsr-radio-node)
  add_subdirectory(${CMAKE_SOURCE_DIR}/services/csi-capture/src/radio ${CMAKE_BINARY_DIR}/capture_os/radio)
endif()
set(_capture_protocol_libs wsr_capture_radio wsr_channel nlohmann_json::nlohmann_json)
if(TARGET wsr_pipeline AND EXISTS ${CMAKE_SOURCE_DIR}/common/src/pipeline/bearing_pipeline.cpp)
  list(APPEND _capture_protocol_libs wsr_pipeline)
  set(_capture_have_pipeline 1)
endif()
wsr_add_catch_test(integration_capture_protocol SOURCES protocol_test.cpp LIBS ${_capture_protocol_libs})
target_compile_definitions(integration_capture_protocol PRIVATE
  WSR_RADIO_NODE="$<TARGET_FILE:wsr-radio-node>")
if(_capture_have_pipeline)
  target_compile_definitions(integration_capture_protocol PRIVATE WSR_HAVE_PIPELINE=1)
endif()
add_dependencies(integration_capture_protocol wsr-radio-node)
# Sanitizer builds start processes several times slower: the tests give them more time before t0.
if(WSR_SANITIZE)
  target_compile_definitions(integration_capture_protocol PRIVATE WSR_SLOW_BUILD=1)
endif()

# The same protocol through the real service: wsr-csi-capture processes started from the shipped
# config/robots/loopback-*.yaml, CSI checked over DDS as well.
if(TARGET wsr-csi-capture)
  set(_capture_service_libs wsr_dds wsr_capture_radio wsr_channel yaml-cpp nlohmann_json::nlohmann_json)
  if(_capture_have_pipeline)
    list(APPEND _capture_service_libs wsr_pipeline)
  endif()
  wsr_add_catch_test(integration_capture_service SOURCES service_protocol_test.cpp LIBS ${_capture_service_libs})
  target_compile_definitions(integration_capture_service PRIVATE
    WSR_CSI_CAPTURE="$<TARGET_FILE:wsr-csi-capture>")
  if(_capture_have_pipeline)
    target_compile_definitions(integration_capture_service PRIVATE WSR_HAVE_PIPELINE=1)
  endif()
  add_dependencies(integration_capture_service wsr-csi-capture)
  if(WSR_SANITIZE)
    target_compile_definitions(integration_capture_service PRIVATE WSR_SLOW_BUILD=1)
  endif()
endif()
