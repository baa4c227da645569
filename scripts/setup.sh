#!/usr/bin/env bash
# Installs the Debian 12 packages ifs needs and builds it in ./build.
set -euo pipefail
cd "$(dirname "$0")/.."
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
# (opencv-doc: the graffiti images and homography of tests/opencv/surf_test.cpp)
PKGS="build-essential cmake pkg-config libeigen3-dev libopencv-dev libflann-dev libnanoflann-dev libopenni2-dev
      libgtest-dev libcli11-dev nlohmann-json3-dev libceres-dev chromium python3 libdeflate-dev libturbojpeg0-dev libspng-dev
      clang-14 libfuzzer-14-dev opencv-doc"
missing=""
for p in $PKGS; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
if [ -n "$missing" ]; then
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing
fi
# The report's interactive viewer: three.js from npm (MIT), into the build tree, never into the
# repository; installed with ifs as share/ifs/viewer/three.min.js. Without npm (or offline) the
# reports keep their static model pictures and say that the viewer is missing.
if ! command -v npm >/dev/null 2>&1; then
  { $SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends nodejs npm; } ||
    echo "setup: warning: could not install nodejs and npm" >&2
fi
THREE_VERSION=0.149.0  # a release that still ships a single-file, non-module build/three.min.js
THREE_JS=build/viewer/node_modules/three/build/three.min.js
if [ ! -f "$THREE_JS" ] || ! grep -q "\"version\": \"$THREE_VERSION\"" build/viewer/node_modules/three/package.json 2>/dev/null; then
  if command -v npm >/dev/null 2>&1 &&
     npm install --prefix build/viewer "three@$THREE_VERSION" --no-save --no-package-lock --no-audit --no-fund >/dev/null 2>&1 &&
     [ -f "$THREE_JS" ]; then
    echo "setup: three@$THREE_VERSION for the report's viewer in $THREE_JS"
  else
    echo "setup: warning: could not fetch three@$THREE_VERSION with npm; reports will have no interactive viewer" >&2
  fi
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release ${IFS_CMAKE_ARGS:-}
cmake --build build -j"$(nproc)"
