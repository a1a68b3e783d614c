#!/usr/bin/env bash
# One command on a fresh Debian 12 machine: install, check the formatting, build, run every test; then the
# tests again under AddressSanitizer + UndefinedBehaviorSanitizer (clang): every test of the core, the CLI and
# the loaders, the fuzz harnesses, and the DDS services' cases tagged [sanitize].
# Tests that need ../shared/data skip (ctest reports them as skipped) when it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
tools/install-deps.sh
tools/check-format.sh
BUILD_DIR=build tools/build.sh -DWSR_BUILD_TESTS=ON

# Sanitizer build with Debian's clang: everything, the DDS services included, and the libFuzzer harnesses of
# fuzz/ (each runs a few seconds as a ctest; docs/style.md, "Fuzzing"). Its ctests are every test of the core,
# the CLI, the loaders and the fuzzers, and of the suites that run service processes only the cases tagged
# [sanitize] (wsr_add_catch_test's SANITIZE_SPEC: those reach every service and every input boundary once;
# the whole of them under ASan does not fit CI's time). The installed-system and ROS 2 tests stay Release-only.
# The processes that load libfastrtps turn off ASan's new_delete_type_mismatch, a report inside Debian's
# libfastrtps 2.9 (common/dds/src/asan_fastdds_options.cpp says why it cannot be suppressed by name).
# Under clang the fast kernels are built without FP contraction (common/src/aoa/CMakeLists.txt says why).
# -O1 -g1 (line tables for the reports): with ASan, -O2 -g compiles the CLI's templates ~3x slower
# (cmd_eval.cpp 102 s vs 35 s here) for no extra checking. UBSan's null and alignment checks instrument the
# pure core only (cmake/WsrTargetDefaults.cmake says why).
#
# It compiles while the Release suite runs, at nice 19: most of that suite waits on real processes and paced
# replays, so the compiler gets the idle core time and the tests keep priority (~4 min of CI saved).
mkdir -p build-asan
BUILD_DIR=build-asan nice -n 19 tools/build.sh -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
  -DWSR_SANITIZE=ON -DWSR_BUILD_DDS=ON -DWSR_BUILD_TESTS=ON >build-asan/build.log 2>&1 &
asan_build=$!
release_rc=0
(cd build && ctest --output-on-failure -j"$(nproc)" --timeout 900) || release_rc=$?
asan_build_rc=0
wait "$asan_build" || asan_build_rc=$?
if [ "$release_rc" -ne 0 ]; then
  echo "run-tests: the Release suite failed (exit $release_rc)" >&2
  exit "$release_rc"
fi
if [ "$asan_build_rc" -ne 0 ]; then
  tail -n 80 build-asan/build.log >&2
  echo "run-tests: the sanitizer build failed (exit $asan_build_rc; whole log: build-asan/build.log)" >&2
  exit "$asan_build_rc"
fi
(cd build-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS="suppressions=$root/tools/sanitizers/lsan.supp:print_suppressions=0" ctest --output-on-failure -j"$(nproc)" --timeout 900)
