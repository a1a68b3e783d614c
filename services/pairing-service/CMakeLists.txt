# wsr-pairing-service. Its config loader is a DDS-free library (tested without DDS); the assembler is
# a library so that tests can drive it without DDS traffic.
add_library(wsr_pairing_config STATIC src/pairing_config.cpp)
target_include_directories(wsr_pairing_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wsr_pairing_config PUBLIC wsr_service_base)
wsr_target_defaults(wsr_pairing_config)
if(WSR_BUILD_DDS)
  add_library(wsr_pairing_assembler STATIC src/window_assembler.cpp)
  target_include_directories(wsr_pairing_assembler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(wsr_pairing_assembler PUBLIC wsr_pairing_config wsr_service wsr_channel wsr_trajectory)
  wsr_target_defaults(wsr_pairing_assembler)
  wsr_add_service(pairing-service wsr-pairing-service SOURCES src/main.cpp src/pairing_app.cpp
                  LIBS wsr_pairing_assembler)
endif()
