# wsr-pose-provider. Sources behind wsr::pose_provider::PoseSource in src/sources/, one per kind. The
# config loader and the DDS-free sources (trajectory file, static, simulated) are libraries built and
# tested in every configuration; the odometry source, the factory and the app need DDS.
add_library(wsr_pose_provider_config STATIC src/pose_provider_config.cpp)
target_include_directories(wsr_pose_provider_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wsr_pose_provider_config PUBLIC wsr_service_base wsr_trajectory wsr_sim)
wsr_target_defaults(wsr_pose_provider_config)

add_library(wsr_pose_sources STATIC
  src/sources/trajectory_file_source.cpp
  src/sources/static_pose_source.cpp
  src/sources/simulated_pose_source.cpp)
target_link_libraries(wsr_pose_sources PUBLIC wsr_pose_provider_config wsr_service_base wsr_trajectory wsr_sim)
wsr_target_defaults(wsr_pose_sources)
wsr_unity_build(wsr_pose_sources)

if(WSR_BUILD_DDS)
  wsr_add_service(pose-provider wsr-pose-provider
                  SOURCES src/main.cpp src/pose_provider_app.cpp src/sources/odometry_source.cpp
                          src/sources/pose_source_factory.cpp
                  LIBS wsr_pose_sources)
endif()
