#!/usr/bin/env bash
# Configures and builds wsr into BUILD_DIR (default ./build). Extra arguments go to cmake.
# A new build directory uses Ninja (tools/install-deps.sh installs it): on this 2-core class of machine
# it keeps both cores busy across targets where make waits; an existing directory keeps its generator.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
generator=()
if [ ! -f "$build_dir/CMakeCache.txt" ]; then generator=(-G Ninja); fi
cmake -S . -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$build_dir" -j"$(nproc)"
