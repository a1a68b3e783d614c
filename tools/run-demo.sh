#!/usr/bin/env bash
# One command on a fresh Debian 12 machine: install, build, run the main job — a whole simulated
# robot team on this machine (all five services per robot over DDS on loopback), bearings to every
# neighbour with their errors, and the localization. Arguments go to 'wsr demo'.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
tools/build.sh -DWSR_BUILD_TESTS=OFF
exec ./build/tools/wsr/wsr demo "$@"
