#!/usr/bin/env bash
# Configures and builds Spotter into ./build (or $SPOTTER_BUILD_DIR). Installs nothing.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${SPOTTER_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE:-RelWithDebInfo} >/dev/null
ninja -C "$build_dir" -j "${SPOTTER_JOBS:-2}"
