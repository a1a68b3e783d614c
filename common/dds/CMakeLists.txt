# DDS adaptor target (wsr_dds): participant/QoS helpers, typed endpoints, status heartbeat and the
# conversions between core types and the IDL types. Besides services/, the only code that sees Fast DDS.
add_library(wsr_dds STATIC
  src/codes.cpp
  src/conversions.cpp
  src/markers.cpp
  src/participant.cpp
  src/qos.cpp
  src/security.cpp
  src/status.cpp)
target_include_directories(wsr_dds PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# OpenSSL: the enclave check (security.cpp); Fast DDS's security plugins link the same libcrypto.
target_link_libraries(wsr_dds PUBLIC wsr_idl wsr_core wsr_pairing Threads::Threads fastrtps fastcdr PRIVATE OpenSSL::Crypto)
wsr_target_defaults(wsr_dds)
# Sanitizer builds: the one ASan default of processes that contain Fast DDS (the file says which and why).
# An interface source of executables only, so that it is compiled into every executable linking wsr_dds,
# where the runtime looks for it (in a static library's unity batch it would be linked twice).
if(WSR_SANITIZE)
  target_sources(wsr_dds INTERFACE
    $<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:${CMAKE_CURRENT_SOURCE_DIR}/src/asan_fastdds_options.cpp>)
endif()
