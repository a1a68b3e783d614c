# Tests, all through ctest (docs/style.md, "Tests"):
#   unit/        the core's modules, the DDS conversions, the config loaders and the service shell (Catch2)
#   cli/         the 'wsr' command on real files (the dev dataset or the in-repo fixture; whole-subset cases skip with 77)
#   robustness/  truncated, bit-flipped and random inputs: errors, never crashes
#   sim/         the simulator end to end
#   integration/ real processes and real Fast DDS participants over loopback
#   system/      systemd units, compose files, network-namespace multi-host tests (root only)
#   ros2/        the ROS 2 interface package built with ROS 2's own tools


add_library(wsr_test_support INTERFACE)
target_include_directories(wsr_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(wsr_test_support INTERFACE
  WSR_TEST_DATASET_DIR="${WSR_DEV_DATASET_DIR}"
  WSR_TEST_CSITOOL_DIR="${WSR_CSITOOL_SAMPLES_DIR}"
  WSR_TEST_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/wsr-dataset-fixture"
  WSR_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  WSR_BINARY_DIR="${CMAKE_BINARY_DIR}")

# wsr_add_catch_test(<name> SOURCES ... LIBS ... [SANITIZE_SPEC <catch test spec>]): one executable, one
# ctest per TEST_CASE. A test case that lacks its data exits with 77, which ctest counts as skipped.
# SANITIZE_SPEC: in the sanitizer build (WSR_SANITIZE) only the test cases it selects become ctests, e.g.
# "[sanitize]" for the cases tagged so: the suites of real service processes cost 2-3x under ASan, so the
# sanitizer stage runs the cases that reach every service and every input boundary once, not all of them.
function(wsr_add_catch_test name)
  cmake_parse_arguments(ARG "" "SANITIZE_SPEC" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE Catch2::Catch2WithMain wsr_test_support ${ARG_LIBS})
  wsr_target_defaults(${name})
  # Test units are not the product, and CI is CPU-bound: the suites' units compile at -O0, the unit tests'
  # at -O1 (their own loops compare whole profiles); the libraries keep the build's level (docs/style.md,
  # "Build time", has the figures).
  if(NOT CMAKE_CURRENT_SOURCE_DIR MATCHES "/tests/unit(/|$)")
    target_compile_options(${name} PRIVATE -O0)
  else()
    target_compile_options(${name} PRIVATE -O1)
  endif()
  set(spec)
  if(WSR_SANITIZE AND ARG_SANITIZE_SPEC)
    set(spec TEST_SPEC "${ARG_SANITIZE_SPEC}")
  endif()
  # "-w NoTests": a ctest whose name selects no test case fails instead of passing empty. (A ';' in a
  # TEST_CASE name splits it into two ctest names that match nothing: six cases never ran that way.)
  catch_discover_tests(${name} ${spec} TEST_PREFIX "${name}: " EXTRA_ARGS -w NoTests
                       PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endfunction()

add_subdirectory(unit)
add_subdirectory(cli)
add_subdirectory(robustness)
add_subdirectory(sim)
add_subdirectory(integration)
# Installed units, containers, namespaces and the ROS 2 build test what is deployed: the Release build.
if(WSR_BUILD_DDS AND NOT WSR_SANITIZE)
  add_subdirectory(system)
  add_subdirectory(ros2)
endif()
