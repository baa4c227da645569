#!/usr/bin/env bash
# Installs the Debian 12 packages ifs needs and builds it in ./build.
set -euo pipefail
cd "$(dirname "$0")/.."
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
PKGS="build-essential cmake pkg-config libeigen3-dev libopencv-dev libflann-dev libnanoflann-dev libopenni2-dev
      libgtest-dev libcli11-dev nlohmann-json3-dev libceres-dev chromium python3"
missing=""
for p in $PKGS; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
if [ -n "$missing" ]; then
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release ${IFS_CMAKE_ARGS:-}
cmake --build build -j"$(nproc)"
