# The pure core: signal processing over value types. Links Eigen (and nlohmann-json for the dataset
# reader) only: no DDS, no YAML, no logging. One target per module; 'wsr::core' aggregates them.

add_library(wsr_base INTERFACE)
target_include_directories(wsr_base INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(wsr_base INTERFACE cxx_std_17)
target_link_libraries(wsr_base INTERFACE Eigen3::Eigen)

add_subdirectory(src/csi)
add_subdirectory(src/trajectory)
add_subdirectory(src/channel)
add_subdirectory(src/aoa)
add_subdirectory(src/localization)
add_subdirectory(src/pipeline)
add_subdirectory(src/pairing)
add_subdirectory(src/dataset)
add_subdirectory(src/sim)
add_subdirectory(src/capture)

add_library(wsr_core INTERFACE)
target_link_libraries(wsr_core INTERFACE wsr_csi wsr_trajectory wsr_channel wsr_aoa
                                          wsr_localization wsr_pipeline)
add_library(wsr::core ALIAS wsr_core)

install(DIRECTORY include/wsr DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
