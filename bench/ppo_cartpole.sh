#!/usr/bin/env bash
# PPO on CartPole over five seeds (configs/ppo/cartpole.yaml): per seed the steps to a mean
# evaluation return of 475, the wall seconds and env steps/s of the whole training (updates and
# evaluations included), then the medians. One process at a time. Prints figures, asserts none.
#
#   bench/ppo_cartpole.sh [BUILD_DIR] [extra spotter train options...]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
shift || true
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
runs=()
for seed in 1 2 3 4 5; do
  "$build/bin/spotter" train --config configs/ppo/cartpole.yaml --seed "$seed" \
    --out "$out/seed$seed" "$@" >/dev/null 2>&1
  runs+=("$out/seed$seed")
done
"$build/bin/spotter" compare "${runs[@]}"
