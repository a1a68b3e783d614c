#!/usr/bin/env bash
# One command on a fresh Debian 12 machine: install, check the formatting, build, run every test; then every
# test of the core, the CLI and the loaders again under AddressSanitizer + UndefinedBehaviorSanitizer (clang),
# with the fuzz harnesses.
# Tests that need ../shared/data skip (ctest reports them as skipped) when it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
tools/install-deps.sh
tools/check-format.sh
BUILD_DIR=build tools/build.sh -DWSR_BUILD_TESTS=ON
(cd build && ctest --output-on-failure -j"$(nproc)" --timeout 900)
# Sanitizer build with Debian's clang: the pure core, the CLI, the services' loaders and their tests, and the
# libFuzzer harnesses of fuzz/ (each runs a few seconds as a ctest; docs/style.md, "Fuzzing"). The DDS
# services are exercised above; under the sanitizers (-DWSR_BUILD_DDS=ON, which also builds the DDS
# conversions harness) they build and their Fast DDS report is handled (common/dds/src/asan_fastdds_options.cpp),
# but that suite's cost under ASan does not fit CI's time budget yet, so CI leaves it out.
# Under clang the fast kernels are built without FP contraction (common/src/aoa/CMakeLists.txt says why).
# -O1 -g1 (line tables for the reports): with ASan, -O2 -g compiles the CLI's templates ~3x slower
# (cmd_eval.cpp 102 s vs 35 s here) for no extra checking. UBSan's null and alignment checks instrument the
# pure core only (cmake/WsrTargetDefaults.cmake says why).
BUILD_DIR=build-asan tools/build.sh -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
  -DWSR_SANITIZE=ON -DWSR_BUILD_DDS=OFF -DWSR_BUILD_TESTS=ON
(cd build-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS="suppressions=$root/tools/sanitizers/lsan.supp:print_suppressions=0" ctest --output-on-failure -j"$(nproc)" --timeout 900)
