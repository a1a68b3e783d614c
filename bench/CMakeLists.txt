# Benchmarks print figures; they never fail a build or a test on timing.
#
# wsr_aoa_bench: the AOA engine benchmark, registered as a CLI11 subcommand by 'wsr bench' (tools/wsr)
# and by the standalone wsr-bench, which links only the AOA core.
add_library(wsr_aoa_bench STATIC aoa_bench.cpp)
target_include_directories(wsr_aoa_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wsr_aoa_bench PUBLIC wsr_aoa CLI11::CLI11 PRIVATE nlohmann_json::nlohmann_json)
wsr_target_defaults(wsr_aoa_bench)

add_executable(wsr-bench bench_main.cpp)
target_link_libraries(wsr-bench PRIVATE wsr_aoa_bench)
wsr_target_defaults(wsr-bench)

# Smoke tests of 'wsr bench': they check the JSON fields and the exactness bound
# (max_abs_diff_rel ≤ 1e-4, the same argmax), never timing. (No spaces in names: CMP0110.)
if(WSR_BUILD_TESTS)
  set(_check ${CMAKE_CURRENT_SOURCE_DIR}/check_bench_json.cmake)
  add_test(NAME bench_smoke_3d
           COMMAND ${CMAKE_COMMAND} -DWSR=$<TARGET_FILE:wsr> "-DARGS=bench;--reps;3;--baseline-reps;1"
                   -DPROFILE_OUT=${CMAKE_CURRENT_BINARY_DIR}/bench_smoke_profile.bin -DNPHI=360 -DNTHETA=180
                   -DEXPECT_PHI=40 -DEXPECT_THETA=70
                   -P ${_check})
  add_test(NAME bench_smoke_2d_threads_portable
           COMMAND ${CMAKE_COMMAND} -DWSR=$<TARGET_FILE:wsr>
                   "-DARGS=bench;--mode;2d;--threads;1,2;--reps;3;--packets;220,441;--incremental"
                   -DEXPECT_LINES=4 -DEXPECT_ISA=portable -P ${_check})
  set_tests_properties(bench_smoke_2d_threads_portable PROPERTIES
                       ENVIRONMENT "WSR_AOA_ISA=portable")
  add_test(NAME bench_smoke_input_multigrid
           COMMAND ${CMAKE_COMMAND} -DWSR=$<TARGET_FILE:wsr>
                   "-DARGS=bench;--grid;360x180,72x36;--reps;3;--input;${CMAKE_CURRENT_SOURCE_DIR}/data/helix_200.csv"
                   -DEXPECT_LINES=2 -DEXPECT_PHI=-75 -DEXPECT_THETA=120 "-DEXPECT_STDERR=helix_200.csv:104: field 'y'.*1 bad record"
                   -P ${_check})
  # The benchmark scripts' percentile rule, against the hand-computed values in its docstring.
  add_test(NAME bench_sample_stats COMMAND ${Python3_EXECUTABLE} -m doctest ${CMAKE_CURRENT_SOURCE_DIR}/sample_stats.py)
  # The standalone program: the same subcommand, the same fields.
  add_test(NAME bench_smoke_standalone
           COMMAND ${CMAKE_COMMAND} -DWSR=$<TARGET_FILE:wsr-bench> "-DARGS=bench;--mode;2d;--reps;3;--packets;220"
                   -DEXPECT_LINES=1 -P ${_check})
  set_tests_properties(bench_smoke_3d bench_smoke_2d_threads_portable
                       bench_smoke_input_multigrid bench_smoke_standalone PROPERTIES TIMEOUT 300)
endif()

# The DDS services benchmark (bench/dds_services_bench.py): `wsr demo` replays through every service
# process; prints last packet -> bearing latency and CPU / RSS / peak RSS per service. A custom target,
# never a test (timing). The first target simulates the default scenario, the second replays the dev
# dataset run (WSR_DEV_DATASET_DIR).
if(WSR_BUILD_DDS)
  set(_dds_bench ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/dds_services_bench.py --wsr $<TARGET_FILE:wsr> --runs 5)
  set(_dds_bench_deps wsr wsr-csi-capture wsr-pose-provider wsr-pairing-service wsr-aoa-engine wsr-localizer)
  add_custom_target(dds_services_bench COMMAND ${_dds_bench} DEPENDS ${_dds_bench_deps} USES_TERMINAL)
  add_custom_target(dds_services_bench_dev COMMAND ${_dds_bench} --dataset ${WSR_DEV_DATASET_DIR}
                    DEPENDS ${_dds_bench_deps} USES_TERMINAL)
endif()

# wsr-pairing-parts-bench: the pairing core's cost of link window parts (a Poll making one part per link
# of a ~1000-frame window, and the closing Poll with parts on and off). Prints figures; never a test.
add_executable(wsr-pairing-parts-bench pairing_parts_bench.cpp)
target_link_libraries(wsr-pairing-parts-bench PRIVATE wsr_pairing)
wsr_target_defaults(wsr-pairing-parts-bench)

# wsr-streaming-bench: a real link's close computed at the close against summed from its parts (figures only).
add_executable(wsr-streaming-bench streaming_bench.cpp)
target_link_libraries(wsr-streaming-bench PRIVATE wsr_pipeline)
target_compile_definitions(wsr-streaming-bench PRIVATE WSR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
wsr_target_defaults(wsr-streaming-bench)
