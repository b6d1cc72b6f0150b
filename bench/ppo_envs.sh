#!/usr/bin/env bash
# The learning benchmark: PPO with configs/ppo/ENV.yaml on each env for a step budget and a set
# of seeds, one `spotter train` process at a time. Per env and seed it prints the final
# evaluation return (deterministic, without boundary: summary.json's final_eval_return), the
# mean task return of the last 10 training episodes (episodes.csv; what CleanRL reports), the
# wall seconds and env steps/s of the whole training (updates and evaluations included); then
# per env the medians over seeds next to CleanRL's PPO reference (ppo_continuous_action.py on the
# MuJoCo v4 envs, docs/envs.md section 9). Prints figures, asserts none.
#
#   bench/ppo_envs.sh [BUILD_DIR] [STEPS] [SEEDS] [ENVS] [OUT_DIR]
#
#   BUILD_DIR  default build
#   STEPS      env steps per training, default 1000000 (the references' budget; IDP's is 8M)
#   SEEDS      comma-separated, default 1,2,3 (CleanRL's benchmark used 3)
#   ENVS       comma-separated, default inverted-pendulum,hopper,inverted-double-pendulum,walker2d
#   OUT_DIR    keep the run folders there as OUT_DIR/ENV-sSEED (default: a temporary folder)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
steps=${2:-1000000}
seeds=${3:-1,2,3}
envs=${4:-inverted-pendulum,hopper,inverted-double-pendulum,walker2d}
out=${5:-}
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
if [[ -z $out ]]; then
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
fi
mkdir -p "$out"

reference() {  # CleanRL's return and its step budget
  case $1 in
    inverted-pendulum) echo "963.09 1M" ;;
    hopper) echo "2382.86 1M" ;;
    walker2d) echo "2287.95 1M" ;;
    inverted-double-pendulum) echo "5626.22 8M" ;;
    *) echo "- -" ;;
  esac
}
field() {  # a number of summary.json (one "key": value per line), "nan" for null
  sed -n "s/^ *\"$2\": *\([^,]*\),\{0,1\}$/\1/p" "$1/summary.json" | sed 's/^null$/nan/'
}
median() { sort -g | awk '{v[NR] = $1} END {if (NR == 0) print "-"; else if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
last10() {  # mean task_return of the last 10 training episodes
  awk -F, 'NR > 1 {r[++n] = $3} END {k = n < 10 ? n : 10; s = 0; for (i = n - k + 1; i <= n; ++i) s += r[i]; print k ? s / k : "nan"}' "$1/episodes.csv"
}

echo "ppo_envs: $steps env steps per training, seeds $seeds, load average $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-26s %5s %12s %12s %9s %10s\n' env seed final_eval last10_train wall_s steps/s
declare -A eval_of train_of wall_of rate_of
IFS=, read -ra env_list <<<"$envs"
IFS=, read -ra seed_list <<<"$seeds"
for env in "${env_list[@]}"; do
  for seed in "${seed_list[@]}"; do
    run="$out/$env-s$seed"
    rm -rf "$run"
    if ! "$build/bin/spotter" train --config "configs/ppo/$env.yaml" --steps "$steps" \
        --seed "$seed" --out "$run" >"$out/$env-s$seed.log" 2>&1; then
      echo "ppo_envs: training $env seed $seed failed:" >&2
      tail -5 "$out/$env-s$seed.log" >&2
      continue
    fi
    e=$(field "$run" final_eval_return)
    t=$(last10 "$run")
    w=$(field "$run" wall_seconds)
    r=$(field "$run" steps_per_second)
    printf '%-26s %5s %12.1f %12.1f %9.1f %10.0f\n' "$env" "$seed" "$e" "$t" "$w" "$r"
    eval_of[$env]+="$e "
    train_of[$env]+="$t "
    wall_of[$env]+="$w "
    rate_of[$env]+="$r "
  done
done

echo
echo "medians over seeds, against CleanRL PPO (ppo_continuous_action.py, MuJoCo v4, mean over seeds)"
printf '%-26s %12s %12s %9s %10s %12s %8s %10s\n' env final_eval last10_train wall_s steps/s \
  reference at eval/ref
for env in "${env_list[@]}"; do
  [[ -n ${eval_of[$env]:-} ]] || continue
  e=$(tr ' ' '\n' <<<"${eval_of[$env]}" | grep . | median)
  t=$(tr ' ' '\n' <<<"${train_of[$env]}" | grep . | median)
  w=$(tr ' ' '\n' <<<"${wall_of[$env]}" | grep . | median)
  r=$(tr ' ' '\n' <<<"${rate_of[$env]}" | grep . | median)
  read -r ref at <<<"$(reference "$env")"
  ratio=$(awk -v e="$e" -v r="$ref" 'BEGIN {if (r == "-") print "-"; else printf "%.2f", e / r}')
  printf '%-26s %12.1f %12.1f %9.1f %10.0f %12s %8s %10s\n' "$env" "$e" "$t" "$w" "$r" "$ref" \
    "$at" "$ratio"
done
