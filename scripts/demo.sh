#!/usr/bin/env bash
# The main job: PPO on CartPole with and without a protective boundary (the paper's best ring,
# 10.8 degrees with penalty -10, pushed back), over a few seeds, and the comparison.
#
#   SPOTTER_DEMO_SEEDS="1 2 3"  SPOTTER_DEMO_STEPS=100000  SPOTTER_DEMO_OUT=runs/demo
#
# Finished runs are kept and skipped, unfinished ones resumed: rerunning continues.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
spotter=${SPOTTER_BUILD_DIR:-build}/bin/spotter
out=${SPOTTER_DEMO_OUT:-runs/demo}
steps=${SPOTTER_DEMO_STEPS:-100000}
seeds=${SPOTTER_DEMO_SEEDS:-"1 2 3"}
mkdir -p "$out"

runs=()
for seed in $seeds; do
  for setting in none ring; do
    dir="$out/$setting-s$seed"
    runs+=("$dir")
    if [ -f "$dir/summary.json" ]; then continue; fi
    if [ -f "$dir/config.json" ]; then
      "$spotter" train --resume "$dir"
      continue
    fi
    boundary=()
    if [ "$setting" = ring ]; then
      boundary=(--boundary ring-angle --set boundary.limit=10.8 --set boundary.penalty=-10)
    fi
    echo "== $setting, seed $seed"
    "$spotter" train --config configs/ppo/cartpole.yaml "${boundary[@]}" \
      --steps "$steps" --seed "$seed" --out "$dir"
  done
done
echo
"$spotter" compare "${runs[@]}"
