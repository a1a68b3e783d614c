# wsr-aoa-engine. Its config loader is a DDS-free library (tested without DDS).
add_library(wsr_aoa_engine_config STATIC src/aoa_engine_config.cpp)
target_include_directories(wsr_aoa_engine_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wsr_aoa_engine_config PUBLIC wsr_service_base wsr_pipeline)
wsr_target_defaults(wsr_aoa_engine_config)
if(WSR_BUILD_DDS)
  wsr_add_service(aoa-engine wsr-aoa-engine SOURCES src/main.cpp src/aoa_engine_app.cpp
                  LIBS wsr_aoa_engine_config wsr_pipeline wsr_aoa)
endif()
