# Tests at three levels, all through ctest:
#   unit/        one file per core header (Catch2)
#   cli/         the 'wsr' command on real files (dataset when present, else skipped with code 77)
#   robustness/  truncated, bit-flipped and random inputs: errors, never crashes
#   integration/ real processes and a real Fast DDS participant over loopback
#   system/      network-namespace multi-host tests (root only)

# Where the shared data lives; a user's clone has none of it and those tests skip.
set(WSR_TEST_DATASET_DIR "${CMAKE_SOURCE_DIR}/../shared/data/wsr-dataset-dev" CACHE PATH
    "WSR development dataset (tests skip when absent)")
set(WSR_TEST_CSITOOL_DIR "${CMAKE_SOURCE_DIR}/../shared/data/csitool-samples" CACHE PATH
    "CSI-tool sample logs (tests skip when absent)")

add_library(wsr_test_support INTERFACE)
target_include_directories(wsr_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(wsr_test_support INTERFACE
  WSR_TEST_DATASET_DIR="${WSR_TEST_DATASET_DIR}"
  WSR_TEST_CSITOOL_DIR="${WSR_TEST_CSITOOL_DIR}"
  WSR_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  WSR_BINARY_DIR="${CMAKE_BINARY_DIR}")

# wsr_add_catch_test(<name> SOURCES ... LIBS ...): one executable, one ctest per TEST_CASE.
# A test case that lacks its data exits with 77, which ctest counts as skipped.
function(wsr_add_catch_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE Catch2::Catch2WithMain wsr_test_support ${ARG_LIBS})
  wsr_target_defaults(${name})
  catch_discover_tests(${name} TEST_PREFIX "${name}: " PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endfunction()

add_subdirectory(unit)
add_subdirectory(cli)
add_subdirectory(robustness)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt)
  add_subdirectory(sim)
endif()
if(WSR_BUILD_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt)
  add_subdirectory(integration)
endif()
if(WSR_BUILD_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/system/CMakeLists.txt)
  add_subdirectory(system)
endif()
