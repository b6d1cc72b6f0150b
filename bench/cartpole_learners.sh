#!/usr/bin/env bash
# A2C and PPO on CartPole over five seeds each (configs/a2c/cartpole.yaml, 500k steps, and
# configs/ppo/cartpole.yaml, 100k steps): per seed the steps to a mean evaluation return of 475,
# the wall seconds and env steps/s of the whole training (updates and evaluations included),
# then the medians, one `spotter compare` table per agent. One process at a time. Prints
# figures, asserts none.
#
#   bench/cartpole_learners.sh [BUILD_DIR] [extra spotter train options...]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
shift || true
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for agent in a2c ppo; do
  runs=()
  for seed in 1 2 3 4 5; do
    "$build/bin/spotter" train --config "configs/$agent/cartpole.yaml" --seed "$seed" \
      --out "$out/$agent-seed$seed" "$@" >/dev/null 2>&1
    runs+=("$out/$agent-seed$seed")
  done
  echo "== $agent (configs/$agent/cartpole.yaml)"
  "$build/bin/spotter" compare "${runs[@]}"
done
