# wsr-localizer. Its config loader is a DDS-free library (tested without DDS).
add_library(wsr_localizer_config STATIC src/localizer_config.cpp)
target_include_directories(wsr_localizer_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wsr_localizer_config PUBLIC wsr_service_base wsr_localization)
wsr_target_defaults(wsr_localizer_config)
if(WSR_BUILD_DDS)
  wsr_add_service(localizer wsr-localizer SOURCES src/main.cpp src/localizer_app.cpp
                  LIBS wsr_localizer_config wsr_localization)
endif()
