#!/usr/bin/env bash
# Trains the same configurations with two builds of spotter (for example a build of an earlier
# commit and the current one) and compares every CSV of each run byte for byte: a change that
# should not change numbers is shown not to. Prints one line per run and a summary; exit 1 if
# any CSV differs.
#
#   bench/same_numbers.sh BASE_BUILD_DIR NEW_BUILD_DIR [OUT_DIR]
set -euo pipefail
base=${1:?usage: same_numbers.sh BASE_BUILD_DIR NEW_BUILD_DIR [OUT_DIR]}
new=${2:?usage: same_numbers.sh BASE_BUILD_DIR NEW_BUILD_DIR [OUT_DIR]}
out=${3:-$(mktemp -d)}
src=$(cd "$(dirname "$0")/.." && pwd)
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
runs=(
  "ppo-ring|--config $src/configs/ppo/cartpole.yaml --boundary ring-angle --set boundary.limit=10.8 --set boundary.penalty=-10 --steps 20000 --seed 3"
  "ppo-plain|--config $src/configs/ppo/cartpole.yaml --steps 20000 --seed 1"
  "hopper-band|--config $src/configs/ppo/hopper.yaml --boundary height-band --set boundary.signal=torso_angle --set boundary.low=-0.15 --set boundary.high=0.15 --steps 8192 --seed 2"
  "idp-flex|--config $src/configs/ppo/inverted-double-pendulum.yaml --boundary joint-flex --steps 6000 --seed 4 --eval-every 2000"
  "random-ring|--env cartpole --agent random --boundary ring-angle --set boundary.limit=6 --steps 5000 --seed 7 --eval-every 1000"
  "pendulum-race|--config $src/configs/ppo/pendulum-race.yaml --set env.dynamics=closed-form --steps 20480 --seed 1"
)
mkdir -p "$out"
same=0 differ=0
for entry in "${runs[@]}"; do
  name=${entry%%|*} args=${entry#*|}
  for side in base new; do
    dir=$out/$side/$name
    rm -rf "$dir"
    bin=$base/bin/spotter
    [ "$side" = new ] && bin=$new/bin/spotter
    # shellcheck disable=SC2086
    "$bin" train $args --out "$dir" >/dev/null 2>"$out/$side-$name.log"
  done
  result=same
  for csv in episodes.csv eval.csv updates.csv; do
    cmp -s "$out/base/$name/$csv" "$out/new/$name/$csv" || result="DIFFERS in $csv"
  done
  rows=$(($(wc -l <"$out/new/$name/episodes.csv") - 1))
  echo "$name: $result ($rows episodes; $out/{base,new}/$name)"
  if [ "$result" = same ]; then same=$((same + 1)); else differ=$((differ + 1)); fi
done
echo "same_numbers: $same runs byte-identical, $differ differ"
[ "$differ" -eq 0 ]
