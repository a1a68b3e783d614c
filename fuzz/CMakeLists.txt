# libFuzzer harnesses (WSR_BUILD_FUZZERS, clang only), one file each: the byte parsers and every loader
# of untrusted input. With tests, each runs as a ctest for WSR_FUZZ_SECONDS from seeds made from the
# shipped files (make_seeds.py, and wsr-fuzz-dds-seeds for the DDS wire types); longer runs and where
# crash files go: docs/style.md, "Fuzzing".
set(WSR_FUZZ_SECONDS 6 CACHE STRING "Seconds each fuzz harness runs as a ctest")
set(WSR_FUZZ_DIR ${CMAKE_CURRENT_BINARY_DIR}/work)

# wsr_add_fuzzer(<name> MAX_LEN <bytes> SOURCES ... LIBS ...): the harness fuzz_<name> and its ctest.
function(wsr_add_fuzzer name)
  cmake_parse_arguments(ARG "" "MAX_LEN" "SOURCES;LIBS" ${ARGN})
  add_executable(fuzz_${name} ${ARG_SOURCES})
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS})
  wsr_target_defaults(fuzz_${name})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  if(WSR_BUILD_TESTS)
    add_test(NAME fuzz_${name}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:fuzz_${name}> ${WSR_FUZZ_DIR}/seeds/${name}
                     ${WSR_FUZZ_DIR}/${name} ${WSR_FUZZ_SECONDS} ${ARG_MAX_LEN})
    # Corpus loading and the final merge of the stats come on top of the fuzzing time.
    math(EXPR timeout "${WSR_FUZZ_SECONDS} * 3 + 60")
    set_tests_properties(fuzz_${name} PROPERTIES FIXTURES_REQUIRED fuzz_seeds TIMEOUT ${timeout} LABELS fuzz)
  endif()
endfunction()

wsr_add_fuzzer(dat_reader MAX_LEN 8192 SOURCES dat_reader_fuzzer.cpp LIBS wsr_csi)
wsr_add_fuzzer(dat_stream MAX_LEN 8192 SOURCES dat_stream_fuzzer.cpp LIBS wsr_csi)
wsr_add_fuzzer(netlink MAX_LEN 8192 SOURCES netlink_fuzzer.cpp LIBS wsr_capture_os)
wsr_add_fuzzer(trajectory_csv MAX_LEN 4096 SOURCES trajectory_csv_fuzzer.cpp LIBS wsr_trajectory)
wsr_add_fuzzer(ground_truth_json MAX_LEN 16384 SOURCES ground_truth_json_fuzzer.cpp LIBS wsr_dataset)
wsr_add_fuzzer(robot_config_yaml MAX_LEN 16384 SOURCES robot_config_yaml_fuzzer.cpp
               LIBS wsr_aoa_engine_config wsr_csi_capture_config wsr_localizer_config wsr_pairing_config
                    wsr_pose_provider_config)
wsr_add_fuzzer(scenario_yaml MAX_LEN 16384 SOURCES scenario_yaml_fuzzer.cpp LIBS wsr_service_base)
wsr_add_fuzzer(offline_config_yaml MAX_LEN 8192 SOURCES offline_config_yaml_fuzzer.cpp LIBS wsr_service_base)
if(WSR_BUILD_DDS)
  wsr_add_fuzzer(dds_conversions MAX_LEN 8192 SOURCES dds_conversions_fuzzer.cpp LIBS wsr_dds)
  add_executable(wsr-fuzz-dds-seeds dds_seed_writer.cpp)
  target_link_libraries(wsr-fuzz-dds-seeds PRIVATE wsr_dds)
  wsr_target_defaults(wsr-fuzz-dds-seeds)
endif()

if(WSR_BUILD_TESTS)
  add_test(NAME fuzz_seeds
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/make_seeds.py --source ${CMAKE_SOURCE_DIR}
                   --dataset ${WSR_DEV_DATASET_DIR} --csitool ${WSR_CSITOOL_SAMPLES_DIR} --out ${WSR_FUZZ_DIR}/seeds)
  set_tests_properties(fuzz_seeds PROPERTIES FIXTURES_SETUP fuzz_seeds LABELS fuzz)
  if(WSR_BUILD_DDS)
    add_test(NAME fuzz_seeds_dds COMMAND wsr-fuzz-dds-seeds ${WSR_FUZZ_DIR}/seeds/dds_conversions)
    set_tests_properties(fuzz_seeds_dds PROPERTIES FIXTURES_SETUP fuzz_seeds LABELS fuzz)
  endif()
endif()
