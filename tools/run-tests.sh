#!/usr/bin/env bash
# One command on a fresh Debian 12 machine: install, check the formatting, build, run every test; then every
# test of the core, the CLI and the loaders again under AddressSanitizer + UndefinedBehaviorSanitizer.
# Tests that need ../shared/data skip (ctest reports them as skipped) when it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
tools/install-deps.sh
tools/check-format.sh
BUILD_DIR=build tools/build.sh -DWSR_BUILD_TESTS=ON
(cd build && ctest --output-on-failure -j"$(nproc)" --timeout 900)
# Sanitizer build: the pure core, the CLI, the services' loaders and their tests (the DDS services are
# exercised above). GCC: under clang 14 two of the fast engine's bitwise-identity tests fail (its equal-
# wavenumber path and the direct path round differently there), so the clang build with the libFuzzer
# harnesses (fuzz/, docs/style.md "Fuzzing") is run by hand until that is resolved.
# -O1 -g1 (line tables for the reports): with ASan, -O2 -g compiles the CLI's templates ~3x slower
# (cmd_eval.cpp 102 s vs 35 s here) for no extra checking. UBSan's null and alignment checks instrument the
# pure core only (cmake/WsrTargetDefaults.cmake says why).
BUILD_DIR=build-asan tools/build.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
  -DWSR_SANITIZE=ON -DWSR_BUILD_DDS=OFF -DWSR_BUILD_TESTS=ON
(cd build-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS="suppressions=$root/tools/sanitizers/lsan.supp:print_suppressions=0" ctest --output-on-failure -j"$(nproc)" --timeout 900)
