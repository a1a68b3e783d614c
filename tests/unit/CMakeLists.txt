# One test file per core header.
wsr_add_catch_test(unit_statistics SOURCES statistics_test.cpp LIBS wsr_base)
wsr_add_catch_test(unit_csi SOURCES csi_record_test.cpp dat_io_test.cpp LIBS wsr_csi)
wsr_add_catch_test(unit_trajectory SOURCES trajectory_test.cpp plausibility_test.cpp LIBS wsr_trajectory)
wsr_add_catch_test(unit_channel SOURCES pairing_test.cpp LIBS wsr_channel)
wsr_add_catch_test(unit_aoa SOURCES bartlett_profile_test.cpp peaks_test.cpp channel_compression_test.cpp LIBS wsr_aoa)
wsr_add_catch_test(unit_fast_aoa SOURCES fast_bartlett_test.cpp LIBS wsr_aoa)
wsr_add_catch_test(unit_near_field SOURCES near_field_test.cpp LIBS wsr_aoa)
wsr_add_catch_test(unit_near_field_data SOURCES near_field_data_test.cpp LIBS wsr_dataset)
wsr_add_catch_test(unit_localization SOURCES ray_intersection_test.cpp ray_weight_test.cpp LIBS wsr_localization)
wsr_add_catch_test(unit_pipeline SOURCES bearing_pipeline_test.cpp streaming_bearing_test.cpp LIBS wsr_pipeline)
wsr_add_catch_test(unit_evaluation SOURCES evaluation_test.cpp team_test.cpp LIBS wsr_dataset)
add_subdirectory(capture)
add_subdirectory(pairing)
# The pose-provider's DDS-free sources (trajectory file, static, simulated).
wsr_add_catch_test(unit_pose_sources SOURCES pose_provider/pose_sources_test.cpp LIBS wsr_pose_sources)
if(WSR_BUILD_DDS)
  add_subdirectory(dds)
  # idl/type_hash.py against the type hashes ROS 2 publishes for its standard messages.
  add_test(NAME unit_type_hash_published
           COMMAND ${WSR_ROSIDL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/idl/type_hash_test.py
                   ${CMAKE_SOURCE_DIR}/idl/type_hash.py ${WSR_ROS2_PACKAGES})
  # The service shell's logging: Fast DDS's log through our logger, the journal choice.
  wsr_add_catch_test(unit_service_log SOURCES service/log_setup_test.cpp LIBS wsr_service)
endif()
wsr_add_catch_test(unit_service_base SOURCES service/replay_clock_test.cpp service/config_node_test.cpp
                   LIBS wsr_service_base)
# Every service's config loader on the shipped and the broken configs (DDS-free: every configuration).
wsr_add_catch_test(unit_service_config SOURCES service/config_files_test.cpp
                   LIBS wsr_aoa_engine_config wsr_csi_capture_config wsr_localizer_config wsr_pairing_config
                        wsr_pose_provider_config)
