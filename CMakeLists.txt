cmake_minimum_required(VERSION 3.16)
project(wsr VERSION 0.1.0 LANGUAGES CXX)

# wsr: WiFi relative-bearing sensor for robot teams (see README.md).
# Every module is its own target; no global compile flags are set here.

option(WSR_BUILD_TESTS "Build the unit, CLI, robustness and integration tests" ON)
option(WSR_BUILD_DDS "Build the DDS adaptor, the IDL types and the five services" ON)
option(WSR_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(WSR_ENGINE_TESTS "Add the real-engine tests (ctest -L engine: a private dockerd, the compose team, systemd in a container; root, minutes)" OFF)
option(WSR_UNITY_BUILD "Compile the many-unit CLI, capture and service libraries as a few combined units" ON)
# libFuzzer harnesses (fuzz/): clang only (GCC has no libFuzzer); on by default in clang sanitizer builds,
# where they run as ctests (docs/style.md, "Fuzzing").
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND WSR_SANITIZE)
  set(_wsr_fuzzers_default ON)
else()
  set(_wsr_fuzzers_default OFF)
endif()
option(WSR_BUILD_FUZZERS "Build the libFuzzer harnesses of fuzz/ (needs clang)" ${_wsr_fuzzers_default})
if(WSR_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "WSR_BUILD_FUZZERS needs clang (libFuzzer): configure with CXX=clang++")
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(WsrTargetDefaults)

# Every dependency is found once, here (all from Debian 12's archive: tools/install-deps.sh).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)  # the CLI's plots
find_package(yaml-cpp REQUIRED)
find_package(Python3 COMPONENTS Interpreter REQUIRED)  # tests, benchmarks and deployment scripts
if(WSR_BUILD_DDS)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps 2.9 REQUIRED)
  find_package(spdlog REQUIRED)
  find_package(OpenSSL 3 REQUIRED)  # wsr security (the keystore); Fast DDS's own security plugins use it too
  pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
  # The wire types come from the ROS 2 interface package (idl/wsr_msgs) through ROS 2's own IDL tools,
  # which Debian ships for its python3 only.
  find_program(WSR_ROSIDL_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
  execute_process(COMMAND ${WSR_ROSIDL_PYTHON} -c "import rosidl_adapter, rosidl_parser"
                  RESULT_VARIABLE rosidl_missing OUTPUT_QUIET ERROR_QUIET)
  if(rosidl_missing)
    message(FATAL_ERROR "${WSR_ROSIDL_PYTHON} cannot import rosidl_adapter: install python3-rosidl "
                        "(tools/install-deps.sh)")
  endif()
endif()
if(WSR_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  if(WSR_BUILD_DDS)
    enable_language(C)                      # Cyclone's idlc generates C
    find_package(CycloneDDS 0.10 REQUIRED)  # the independent DDS side of the interop tests
  endif()
  include(CTest)
  include(Catch)
endif()

# Real data outside the repository (the development subset of the public dataset and the CSI tool's
# sample logs); the tests and benchmarks that need it skip when it is absent.
set(WSR_DEV_DATASET_DIR "${CMAKE_SOURCE_DIR}/../shared/data/wsr-dataset-dev" CACHE PATH
    "WSR development dataset (tests that need it skip when absent)")
set(WSR_CSITOOL_SAMPLES_DIR "${CMAKE_SOURCE_DIR}/../shared/data/csitool-samples" CACHE PATH
    "CSI-tool sample logs (tests that need them skip when absent)")

add_subdirectory(common)
if(WSR_BUILD_DDS)
  add_subdirectory(idl)
  add_subdirectory(common/dds)
endif()
add_subdirectory(services)
add_subdirectory(tools)
add_subdirectory(bench)
add_subdirectory(deploy)
if(WSR_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(WSR_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

