#!/usr/bin/env bash
# The transfer benchmark: PPO (configs/ppo/TASK.yaml) trained on the ODE port and on the MuJoCo
# backend of each task, then every final policy evaluated (deterministic, 10 episodes, the run's
# evaluation seeds) on both backends. Prints, per task, trained-on and seed, the return on each
# backend and the share it keeps on the other; then per task and direction the median share over
# the seeds. A policy that only works on the engine it was trained on keeps little. Prints
# figures, asserts none.
#
#   bench/fidelity_transfer.sh [BUILD_DIR] [STEPS] [SEEDS] [TASKS] [OUT_DIR] [JOBS]
#
#   STEPS default 1000000; SEEDS default 1,2,3; TASKS default hopper,walker2d (each needs its
#   mujoco-TASK twin); OUT_DIR keeps the run folders (default: a temporary folder); JOBS the
#   trainings run at once (default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
build=$(cd "${1:-build}" && pwd)
steps=${2:-1000000}
seeds=${3:-1,2,3}
tasks=${4:-hopper,walker2d}
out=${5:-}
jobs=${6:-2}
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
if [[ -z $out ]]; then
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
fi
mkdir -p "$out"
spotter=$build/bin/spotter
echo "fidelity_transfer: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc --all) cores, $steps steps, seeds $seeds, $jobs at once"

# Every training that has no finished run folder yet, JOBS at a time.
list=()
for task in ${tasks//,/ }; do
  for env in "$task" "mujoco-$task"; do
    for seed in ${seeds//,/ }; do
      [[ -f $out/$env-s$seed/summary.json ]] || list+=("$task $env $seed")
    done
  done
done
train() {
  read -r task env seed <<<"$1"
  "$spotter" train --config "configs/ppo/$task.yaml" --env "$env" --steps "$steps" \
    --seed "$seed" --out "$out/$env-s$seed" >"$out/$env-s$seed.log" 2>&1
}
export -f train
export spotter steps out
start=$(date +%s)
if ((${#list[@]})); then
  printf '%s\n' "${list[@]}" | xargs -P "$jobs" -I{} bash -c 'train "$@"' _ {}
fi
echo "trainings: ${#list[@]} in $(($(date +%s) - start)) s"

# Each policy on both backends.
mean_return() { "$spotter" eval "$1" --episodes 10 --env "$2" | sed -n 's/.*mean return \([^ ]*\).*/\1/p'; }
printf '%-10s %-8s %4s %12s %12s %8s\n' task trained seed "on ODE" "on MuJoCo" kept
for task in ${tasks//,/ }; do
  for side in ode mujoco; do
    env=$task other=mujoco-$task
    [[ $side == mujoco ]] && env=mujoco-$task other=$task
    shares=()
    for seed in ${seeds//,/ }; do
      native=$(mean_return "$out/$env-s$seed" "$env")
      transfer=$(mean_return "$out/$env-s$seed" "$other")
      share=$(awk -v a="$transfer" -v b="$native" 'BEGIN { printf "%.0f", (b > 0 ? 100 * a / b : 0) }')
      shares+=("$share")
      ode=$native mj=$transfer
      [[ $side == mujoco ]] && ode=$transfer mj=$native
      printf '%-10s %-8s %4s %12s %12s %7s%%\n' "$task" "$side" "$seed" "$ode" "$mj" "$share"
    done
    median=$(printf '%s\n' "${shares[@]}" | sort -n | awk '{ v[NR] = $1 } END { print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) }')
    echo "$task: trained on $side keeps a median $median% on the other backend"
  done
done
