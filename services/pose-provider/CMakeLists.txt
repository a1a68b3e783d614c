# wsr-pose-provider. Its config loader is a DDS-free library (tested without DDS).
add_library(wsr_pose_provider_config STATIC src/pose_provider_config.cpp)
target_include_directories(wsr_pose_provider_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wsr_pose_provider_config PUBLIC wsr_service_base wsr_trajectory wsr_sim)
wsr_target_defaults(wsr_pose_provider_config)
if(WSR_BUILD_DDS)
  wsr_add_service(pose-provider wsr-pose-provider SOURCES src/main.cpp src/pose_provider_app.cpp
                  LIBS wsr_pose_provider_config wsr_trajectory wsr_sim)
endif()
