# wsr_target_defaults(<target>): the project's per-target settings (C++17, warnings, sanitizers).
# Applied target by target so that nothing leaks into imported or generated code.
function(wsr_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_17)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  get_target_property(_source_dir ${target} SOURCE_DIR)
  string(FIND "${_source_dir}/" "${PROJECT_SOURCE_DIR}/common/" _in_core)
  string(FIND "${_source_dir}/" "${PROJECT_SOURCE_DIR}/services/" _in_services)
  if(WSR_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                              -fno-sanitize-recover=undefined)
    # UBSan's null and alignment checks instrument every reference binding: in the CLI's and the tests'
    # nlohmann-json/CLI11/Catch2 templates they make one unit compile 3-4x slower (cmd_eval.cpp 41 s -> 150 s
    # here) and find nothing ASan would not (a null dereference faults under ASan with its stack). The
    # pure core, where the byte parsers live, keeps both.
    if(NOT _in_core EQUAL 0)
      target_compile_options(${target} PRIVATE -fno-sanitize=null,alignment)
    endif()
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
  # The harnesses' coverage feedback comes from the libraries they call: instrument those, the static
  # libraries of common/ and services/ (not the CLI's or the benchmarks', which no harness links; the
  # executables, tests included, need no coverage and link no fuzzer runtime).
  get_target_property(_type ${target} TYPE)
  if(WSR_BUILD_FUZZERS AND _type STREQUAL "STATIC_LIBRARY" AND (_in_core EQUAL 0 OR _in_services EQUAL 0))
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()

# wsr_unity_build(<target>): compiles the target's units in combined batches of 6 (WSR_UNITY_BUILD).
# For the libraries with many units that each include CLI11, Fast DDS or the capture headers: their
# headers' inline code is optimized once per batch instead of once per unit, which cuts the CLI
# library from ~118 to ~35 s of CPU (docs/style.md, "Build time"). The units must therefore not share
# names at namespace scope, anonymous namespaces included.
function(wsr_unity_build target)
  if(WSR_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
  endif()
endfunction()
