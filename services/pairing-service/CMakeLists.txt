# wsr-pairing-service. The pairing itself is the core's WindowAssembler (wsr_pairing); the config
# loader is a DDS-free library (tested without DDS); the service adds the DDS readers and writer.
add_library(wsr_pairing_config STATIC src/pairing_config.cpp)
target_include_directories(wsr_pairing_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wsr_pairing_config PUBLIC wsr_service_base wsr_pairing)
wsr_target_defaults(wsr_pairing_config)
if(WSR_BUILD_DDS)
  wsr_add_service(pairing-service wsr-pairing-service SOURCES src/main.cpp src/pairing_app.cpp
                  LIBS wsr_pairing_config wsr_pairing)
endif()
