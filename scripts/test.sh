#!/usr/bin/env bash
# Sets up (Debian packages), builds and runs every test. The README's test command.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
# Small networks gain nothing from threads and suffer under contention (TOOLCHAIN.md).
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
ctest --test-dir "${SPOTTER_BUILD_DIR:-build}" -j 2 --output-on-failure --timeout 600
