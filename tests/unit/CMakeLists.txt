# One test file per core header.
wsr_add_catch_test(unit_csi SOURCES csi_record_test.cpp dat_io_test.cpp LIBS wsr_csi)
wsr_add_catch_test(unit_trajectory SOURCES trajectory_test.cpp LIBS wsr_trajectory)
wsr_add_catch_test(unit_channel SOURCES pairing_test.cpp LIBS wsr_channel)
wsr_add_catch_test(unit_aoa SOURCES bartlett_profile_test.cpp peaks_test.cpp LIBS wsr_aoa)
wsr_add_catch_test(unit_localization SOURCES ray_intersection_test.cpp LIBS wsr_localization)
wsr_add_catch_test(unit_pipeline SOURCES bearing_pipeline_test.cpp LIBS wsr_pipeline)
# Fast engine (owned with common/src/aoa/fast_bartlett*):
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fast_bartlett_test.cpp)
  wsr_add_catch_test(unit_fast_aoa SOURCES fast_bartlett_test.cpp LIBS wsr_aoa)
endif()
# Capture (owned with common/src/capture):
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/capture/CMakeLists.txt)
  add_subdirectory(capture)
endif()
# pairing-service's WindowAssembler (owned with services/pairing-service):
if(TARGET wsr_pairing_assembler AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pairing/CMakeLists.txt)
  add_subdirectory(pairing)
endif()
wsr_add_catch_test(unit_evaluation SOURCES evaluation_test.cpp LIBS wsr_dataset)
