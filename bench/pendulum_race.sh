#!/usr/bin/env bash
# The pendulum race (issue 8): PPO on Pendulum-v1 with RLtools' benchmark settings
# (configs/ppo/pendulum-race.yaml: 4 envs x 1024 steps, 75 iterations = 307,200 env steps,
# minibatch 256, 2 epochs), against RLtools' 0.62 s on one core (return -172 +- 114).
#
# Five seeds, one process at a time, on one core (taskset, when there is one) with one BLAS and
# OpenMP thread. Per seed it prints:
#   train s     wall seconds of the training loop itself (acting, env steps, updates): the run's
#               train_seconds (summary.json), which is its wall time without evaluations and
#               checkpoint writes, so also without process start and plugin loading
#   process s   wall seconds of the whole `spotter train` process, for honesty
#   steps/s     env steps per second of the training loop
#   return      the final evaluation: mean +- std of the task return over 1000 deterministic
#               episodes (from the run's eval.csv)
# then the medians and the ratio of the median training time to RLtools' 0.62 s. It also prints
# the machine's load average before and after: wall times on a busy machine are not comparable.
#
# It races twice: with the pendulum's closed-form dynamics (Gymnasium's equations, as RLtools
# steps them), then on ODE (the plugin's default; 0.3 to 0.5 s more of env stepping, as ODE's
# dWorldStep costs about 1 us a step). Set RACE_DYNAMICS="closed-form" (or "ode") to run one of
# them. Then, unless RACE_RLTOOLS=0, once more in closed form with RLtools' own handling of the
# two details the config takes from Spotter's continuous-control PPO (no gradient clipping, no
# reward scaling), for comparison.
# Prints figures, asserts none.
#
#   bench/pendulum_race.sh [BUILD_DIR] [extra spotter train options...]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
shift || true
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
pin=()
if command -v taskset >/dev/null 2>&1 && taskset -c 0 true 2>/dev/null; then pin=(taskset -c 0); fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
config=configs/ppo/pendulum-race.yaml
race() {
local dynamics=$1 label=$2
shift 2
echo "pendulum race: $config, env.dynamics=$dynamics$label, seeds 1-5, ${pin[*]:-no taskset}, load average $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-5s %9s %10s %10s %22s\n' seed "train s" "process s" "steps/s" "return (1000 episodes)"
rows=()
for seed in 1 2 3 4 5; do
  run="$out/$dynamics${label:+-rltools}-seed$seed"
  start=$(date +%s.%N)
  "${pin[@]}" "$build/bin/spotter" train --config "$config" --seed "$seed" --out "$run" \
    --set env.dynamics="$dynamics" "$@" >"$run.log" 2>&1 || { cat "$run.log" >&2; exit 1; }
  end=$(date +%s.%N)
  row=$(python3 - "$run" "$start" "$end" <<'EOF'
import csv, json, sys
run, start, end = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
s = json.load(open(run + "/summary.json"))
train = s["train_seconds"]
last = list(csv.DictReader(open(run + "/eval.csv")))[-1]
print(train, end - start, s["steps"] / train, float(last["mean_return"]), float(last["std_return"]),
      int(last["episodes"]))
EOF
  )
  rows+=("$row")
  read -r train process rate mean std episodes <<<"$row"
  printf '%-5s %9.3f %10.3f %10.0f %13.1f +- %5.1f%s\n' "$seed" "$train" "$process" "$rate" \
    "$mean" "$std" "$([ "$episodes" = 1000 ] || echo " ($episodes episodes)")"
done
python3 - "${rows[@]}" <<'EOF'
import statistics, sys
rows = [list(map(float, r.split())) for r in sys.argv[1:]]
med = [statistics.median(c) for c in zip(*rows)]
print("%-5s %9.3f %10.3f %10.0f %13.1f +- %5.1f" % ("median", med[0], med[1], med[2], med[3], med[4]))
print("median training time / RLtools' 0.62 s = %.2f (%s); median return %.1f (RLtools -172)"
      % (med[0] / 0.62, "faster" if med[0] < 0.62 else "slower", med[3]))
EOF
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
}
for dynamics in ${RACE_DYNAMICS:-closed-form ode}; do
  race "$dynamics" "" "$@"
done
if [ "${RACE_RLTOOLS:-1}" != 0 ]; then
  race closed-form ", agent.max_grad_norm=0, agent.norm_reward=false (RLtools' way)" \
    --set agent.max_grad_norm=0 --set agent.norm_reward=false "$@"
fi
