#!/usr/bin/env bash
# A2C, PPO and TRPO on CartPole over five seeds each (configs/a2c/cartpole.yaml, 500k steps;
# configs/ppo/cartpole.yaml and configs/trpo/cartpole.yaml, 100k steps), the same seeds for
# every agent: per seed the steps to a mean evaluation return of 475, the wall seconds and env
# steps/s of the whole training (updates and evaluations included), then the medians, one
# `spotter compare` table per agent. One process at a time. Prints the CPU and the figures,
# asserts none. SPOTTER_BENCH_ENV=inverted-pendulum (or another env with configs for all three)
# runs that env instead; SPOTTER_BENCH_AGENTS="ppo trpo" a subset.
#
#   bench/cartpole_learners.sh [BUILD_DIR] [extra spotter train options...]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
shift || true
env=${SPOTTER_BENCH_ENV:-cartpole}
agents=${SPOTTER_BENCH_AGENTS:-a2c ppo trpo}
echo "CPU: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc --all) cores"
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for agent in $agents; do
  runs=()
  for seed in 1 2 3 4 5; do
    "$build/bin/spotter" train --config "configs/$agent/$env.yaml" --seed "$seed" \
      --out "$out/$agent-seed$seed" "$@" >/dev/null 2>&1
    runs+=("$out/$agent-seed$seed")
  done
  echo "== $agent (configs/$agent/$env.yaml)"
  "$build/bin/spotter" compare "${runs[@]}"
done
