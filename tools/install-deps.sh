#!/usr/bin/env bash
# Installs everything wsr needs to build, run and test, from Debian 12's own archive.
# Run as root (or through sudo). Safe to run again. clang, its sanitizer and libFuzzer runtimes
# (libclang-rt-14-dev) and llvm (llvm-symbolizer, for the reports' stacks) serve the sanitizer stage.
set -euo pipefail
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: needs root for apt-get (run: sudo $0)" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends \
  cmake g++ make ninja-build pkg-config clang-format \
  clang libclang-rt-14-dev llvm \
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools default-jre-headless \
  libeigen3-dev libyaml-cpp-dev libspdlog-dev catch2 libcli11-dev nlohmann-json3-dev \
  libsystemd-dev libcairo2-dev fonts-dejavu-core libssl-dev \
  cyclonedds-dev cyclonedds-tools python3-rosidl rosidl-cmake rosidl-generator-c-cpp \
  iproute2 python3 systemd docker-compose >/dev/null
echo "install-deps: done"
