#!/usr/bin/env bash
# Sets up (Debian packages), builds and runs every test. The README's test command.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
# One BLAS/OpenMP thread per process: PPO's small networks gain nothing from more, and with
# ctest -j 2 extra threads contend for the cores (a PPO update then slows from ~0.3 ms to ~20 ms).
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
ctest --test-dir "${SPOTTER_BUILD_DIR:-build}" -j 2 --output-on-failure --timeout 600
