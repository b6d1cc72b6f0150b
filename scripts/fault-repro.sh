#!/usr/bin/env bash
# Reproduces the failures listed in issue 14 ("Nothing lost, nothing silent") with an old build
# and shows what a new build does instead, through the command line only:
#
#   scripts/fault-repro.sh OLD_BUILD_DIR NEW_BUILD_DIR [CASE...]
#
# OLD_BUILD_DIR is a build of a7012b7 (the tree the issue was filed against), NEW_BUILD_DIR a
# build of this tree; CASE names rows to run (default: all). Each row runs the same commands
# against both builds and prints what happened; PASS means the old build shows the failure and
# the new one does not. Faults at an exact moment come from an LD_PRELOAD library
# (fault-repro/shim.c: SIGKILL or ENOSPC right after a given rename), so no build needs a test
# hook. Hostile plugins are compiled against each build's own SDK headers (tests/fixtures/plugins/hostile_env.cc,
# and the fixtures of tests/fixtures/plugins). A tool for people, not run by CI; it needs g++,
# cc, jq and coreutils' timeout, and takes a few minutes.
set -uo pipefail
[ $# -ge 2 ] || { echo "usage: scripts/fault-repro.sh OLD_BUILD_DIR NEW_BUILD_DIR [CASE...]" >&2; exit 2; }
OLD=$(realpath "$1")
NEW=$(realpath "$2")
shift 2
ONLY=("$@")
HERE=$(cd "$(dirname "$0")" && pwd)
FIXTURES=$HERE/../tests/fixtures/plugins
WORK=$(mktemp -d /tmp/fault-repro.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
unset SPOTTER_PLUGIN_PATH SPOTTER_ALLOW_THREADS

for b in "$OLD" "$NEW"; do
  [ -x "$b/bin/spotter" ] || { echo "fault-repro: no '$b/bin/spotter'" >&2; exit 2; }
done
cc -O1 -shared -fPIC -o "$WORK/shim.so" "$HERE/fault-repro/shim.c" -ldl || exit 2

# --- helpers ------------------------------------------------------------------------------------

side_dir() { echo "$WORK/$1"; }                     # scratch folder of side old|new
build_of() { [ "$1" = old ] && echo "$OLD" || echo "$NEW"; }

# plugin SIDE NAME SOURCE [FLAGS...]: compiles a plugin against that build's SDK into
# $WORK/SIDE/plugins/NAME.so (printed). An SDK without kWritesState (a7012b7) gets it as
# kSetsAction, which only the fixture's declared-state mode uses.
plugin() {
  local side=$1 name=$2 source=$3
  shift 3
  local build src out extra=()
  build=$(build_of "$side")
  src=$(sed -n 's/^Spotter_SOURCE_DIR:STATIC=//p' "$build/CMakeCache.txt")
  out=$(side_dir "$side")/plugins/$name.so
  mkdir -p "$(dirname "$out")"
  grep -q kWritesState "$src/core/include/spotter/intervention.h" || extra+=(-DkWritesState=kSetsAction)
  if [ ! -f "$out" ]; then
    g++ -std=c++17 -O1 -fPIC -shared -fvisibility=hidden -DBOOST_DLL_USE_STD_FS \
      -I"$src/core/include" -I/usr/include/eigen3 -I"$FIXTURES" "${extra[@]}" "$@" "$source" \
      -L"$build/lib" -lspotter_core -Wl,-rpath,"$build/lib" -o "$out" 2>"$out.log" ||
      { echo "fault-repro: cannot build $name against $build (see $out.log)" >&2; return 1; }
  fi
  echo "$out"
}

# run SIDE SECONDS ARGS...: spotter ARGS with that build, SIGTERM after SECONDS, SIGKILL 5 s
# later. Sets RC (the process's own status), OUT, ERR (files), SECS and LIMIT.
run() {
  local side=$1
  LIMIT=$2
  shift 2
  local d
  d=$(side_dir "$side")
  OUT=$d/stdout ERR=$d/stderr
  local t0=$SECONDS
  (cd "$d" && timeout --preserve-status -k 5 "$LIMIT" "$(build_of "$side")/bin/spotter" "$@" \
    >"$OUT" 2>"$ERR" </dev/null)
  RC=$?
  SECS=$((SECONDS - t0))
}

# A short line for the table: exit status and the line of stderr that says what went wrong (the
# CLI's "spotter CMD: ..." line, or the C++ runtime's or libc's), else its first line or stdout's.
said() {
  local text
  text=$(tr '\r' '\n' <"$ERR" | sed 's/\x1b\[K//g' |
    grep -m1 -E '^spotter|terminate|what\(\)|free\(\)|corrupt|Abort|error|Error|warning')
  # A finished command: what it printed last (a run's result line, say).
  [ -n "$text" ] || [ "$RC" -ne 0 ] || text=$(grep -v '^\s*$' "$OUT" | tail -1)
  [ -n "$text" ] || text=$(tr '\r' '\n' <"$ERR" | grep -m1 -v '^\s*$')
  [ -n "$text" ] || text=$(grep -m1 -v '^\s*$' "$OUT")
  local signal=""
  [ "$RC" -gt 128 ] && signal=" ($(kill -l $((RC - 128)) 2>/dev/null))"
  if [ "$SECS" -lt "$LIMIT" ]; then
    echo "exit $RC$signal${text:+: ${text:0:150}}"
  elif [ "$RC" -eq 137 ]; then
    echo "still running after $LIMIT s, ignored SIGTERM, SIGKILL 5 s later${text:+: ${text:0:100}}"
  else
    echo "still running after $LIMIT s, SIGTERM: exit $RC${text:+: ${text:0:100}}"
  fi
}

has() { grep -qE -- "$1" "$ERR" "$OUT"; }           # stderr or stdout matches
same_tables() {                                      # same_tables RUN_A RUN_B
  local f
  for f in episodes.csv eval.csv updates.csv; do cmp -s "$1/$f" "$2/$f" || return 1; done
}

ROWS=()
# row ITEM CASE OLD_BAD(0|1) OLD_TEXT NEW_GOOD(0|1) NEW_TEXT: PASS, FAIL, or N/A when the case
# set NOT_A_FAILURE (what the old build already did right).
row() {
  local verdict=FAIL
  [ "$3" = 1 ] && [ "$5" = 1 ] && verdict=PASS
  local old_text=$4
  [ -z "$NOT_A_FAILURE" ] || { verdict=N/A old_text="$4 [$NOT_A_FAILURE]"; }
  ROWS+=("$1|$2|${old_text//$WORK\//}|${6//$WORK\//}|$verdict")
  printf '%s\n' "[$verdict] $1 $2" >&2
}

wanted() {
  [ ${#ONLY[@]} -eq 0 ] && return 0
  local c
  for c in "${ONLY[@]}"; do [ "$c" = "$1" ] && return 0; done
  return 1
}

# Both sides of one case: case_NAME SIDE sets BAD (the failure shows) and TEXT.
both() {
  local item=$1 name=$2 fn=$3 old_bad old_text
  wanted "$name" || return 0
  mkdir -p "$WORK/old" "$WORK/new"
  NOT_A_FAILURE=""
  "$fn" old
  old_bad=$BAD old_text=$TEXT
  "$fn" new
  row "$item" "$name" "$old_bad" "$old_text" "$((1 - BAD))" "$TEXT"
}

TRAIN=(train --env cartpole --agent random --steps 3000 --eval-every 500 --checkpoint-every 500
  --eval-episodes 2 --seed 3)

# The uninterrupted run of TRAIN, once per side.
whole() {
  local d
  d=$(side_dir "$1")/whole
  [ -f "$d/summary.json" ] || run "$1" 120 "${TRAIN[@]}" --out "$d"
  echo "$d"
}

# with_fault SIDE SUFFIX NTH ACTION ARGS...: run ARGS with the shim armed.
with_fault() {
  local side=$1 suffix=$2 nth=$3 action=$4
  shift 4
  LD_PRELOAD=$WORK/shim.so FAULT_AFTER_RENAME_TO=$suffix FAULT_NTH=$nth FAULT_ACTION=$action \
    run "$side" 120 "$@"
}

# --- item 1: a kill or a full disk during a checkpoint ------------------------------------------

case_kill_between_checkpoint_and_tables() {
  local d w
  d=$(side_dir "$1")/killed
  w=$(whole "$1")
  rm -rf "$d"
  with_fault "$1" /checkpoints/latest 2 kill "${TRAIN[@]}" --out "$d"
  local killed=$RC
  run "$1" 120 train --resume "$d"
  if [ $RC -eq 0 ] && same_tables "$d" "$w"; then
    BAD=0 TEXT="SIGKILL (exit $killed); resume: exit 0, CSVs equal an uninterrupted run's"
  else
    BAD=1 TEXT="SIGKILL (exit $killed); resume: $(said)"
  fi
}

case_full_disk_during_checkpoint() {
  local d w
  d=$(side_dir "$1")/full
  w=$(whole "$1")
  rm -rf "$d"
  with_fault "$1" /checkpoints/latest 2 enospc "${TRAIN[@]}" --out "$d"
  local first
  first="train: $(said)"
  cp "$ERR" "$(side_dir "$1")/full.err"
  run "$1" 120 train --resume "$d"
  if [ $RC -eq 0 ] && same_tables "$d" "$w"; then
    BAD=0 TEXT="$first; resume: exit 0, CSVs equal an uninterrupted run's"
  else
    BAD=1 TEXT="$first; resume: $(said)"
  fi
}

# --- item 2: a plugin built with -march=haswell ------------------------------------------------

case_march_haswell_plugin() {
  local so
  so=$(plugin "$1" eigen_haswell "$FIXTURES/eigen_flags.cc" -march=haswell \
    -DFIXTURE_NAME='"fixture-haswell"') || { BAD=0 TEXT="could not build the plugin"; return; }
  run "$1" 60 train --env cartpole --agent random --steps 200 --boundary fixture-haswell \
    --plugin-path "$so" --out "$(side_dir "$1")/haswell"
  BAD=0
  [ $RC -ne 2 ] && BAD=1
  has 'EIGEN_MAX_ALIGN_BYTES=32' || BAD=1
  TEXT=$(said)
}

# --- item 3: hostile plugins ----------------------------------------------------------------------

case_non_std_exception() {
  local so
  so=$(plugin "$1" throwing_check "$FIXTURES/throwing_check.cc") || { BAD=0 TEXT="no plugin"; return; }
  run "$1" 60 train --env cartpole --agent random --steps 2000 --boundary fixture-throws-in-check \
    --set boundary.what=int --set boundary.at_call=50 --plugin-path "$so" \
    --out "$(side_dir "$1")/int"
  BAD=1
  [ $RC -eq 1 ] && has "fixture-throws-in-check" && BAD=0
  TEXT=$(said)
}

hostile_train() {  # hostile_train SIDE MODE NAME
  local so
  so=$(plugin "$1" "hostile_$2" "$HERE/../tests/fixtures/plugins/hostile_env.cc" -DHOSTILE_MODE="$2" \
    -DHOSTILE_NAME="\"$3\"") || { RC=99; return; }
  run "$1" 60 train --env "$3" --agent random --steps 2000 --eval-every 500 --eval-episodes 2 \
    --plugin-path "$so" --out "$(side_dir "$1")/$3"
}

case_nan_observations() {
  hostile_train "$1" 1 hostile-nan
  BAD=1
  [ $RC -eq 1 ] && has "env 'hostile-nan'" && BAD=0
  TEXT=$(said)
}

case_wrong_size_observations() {
  hostile_train "$1" 2 hostile-wrong-size
  BAD=1
  [ $RC -eq 1 ] && has "env 'hostile-wrong-size'" && BAD=0
  TEXT=$(said)
}

# --- item 4: malformed run-folder internals -------------------------------------------------------

# damaged SIDE NAME: a run stopped at step 1000, its latest checkpoint's folder printed.
damaged() {
  local d
  d=$(side_dir "$1")/$2
  rm -rf "$d"
  run "$1" 60 "${TRAIN[@]}" --out "$d" --stop-at-step 1000
  echo "$d"
}

# edit_trainer_json RUN JQ_FILTER
edit_trainer_json() {
  local f=$1/checkpoints/latest/trainer.json
  jq -c "$2" "$f" >"$f.new" && mv "$f.new" "$f"
}

# The resume refuses within seconds, naming the file it read.
resume_refuses_naming() {  # resume_refuses_naming SIDE RUN FILE
  run "$1" 20 train --resume "$2"
  BAD=1
  [ $RC -ne 0 ] && [ "$SECS" -lt "$LIMIT" ] && has "$3" && BAD=0
  TEXT="resume: $(said)"
}

case_next_eval_far_in_the_past() {
  local d
  d=$(damaged "$1" next_eval)
  edit_trainer_json "$d" '.next_eval = -9000000000000000000'
  resume_refuses_naming "$1" "$d" trainer.json
}

case_short_running_entry() {
  local d
  d=$(damaged "$1" short_running)
  edit_trainer_json "$d" '.running[0] |= .[0:2]'
  resume_refuses_naming "$1" "$d" trainer.json
}

case_short_observations_entry() {
  local d
  d=$(damaged "$1" short_obs)
  edit_trainer_json "$d" '.observations[0] |= .[0:2]'
  resume_refuses_naming "$1" "$d" trainer.json
}

case_nan_in_cartpole_state() {
  local d
  d=$(damaged "$1" nan_state)
  # The first double after the tag (4 bytes of length, "cartpole/1"): the cart's x, as a NaN.
  printf '\x00\x00\x00\x00\x00\x00\xf8\x7f' |
    dd of="$d/checkpoints/latest/env_0.state" bs=1 seek=14 conv=notrunc status=none
  resume_refuses_naming "$1" "$d" env_0.state
}

# --- item 5: discovery ---------------------------------------------------------------------------

case_symlink_loop_in_plugin_path() {
  local p
  p=$(side_dir "$1")/loop
  mkdir -p "$p"
  ln -sfn b.so "$p/a.so"
  ln -sfn a.so "$p/b.so"
  SPOTTER_PLUGIN_PATH=$p run "$1" 30 list
  BAD=1
  [ $RC -eq 0 ] && has '^cartpole ' && BAD=0
  TEXT="list: $(said)"
}

case_static_constructor_exits() {
  local so
  so=$(plugin "$1" exits_at_load "$FIXTURES/exits_at_load.cc") || { BAD=0 TEXT="no plugin"; return; }
  mkdir -p "$(side_dir "$1")/exits"
  cp "$so" "$(side_dir "$1")/exits/"
  SPOTTER_PLUGIN_PATH=$(side_dir "$1")/exits run "$1" 30 list
  BAD=1
  [ $RC -eq 0 ] && has '^cartpole ' && has 'fixture-exits-at-load' && BAD=0
  TEXT="list: $(said)"
  [ $RC -eq 0 ] && TEXT="list: exit 0, $(grep -c . "$OUT") lines: $(grep -m1 exits "$OUT" | tr -s ' ')"
}

# --- item 6: limits -------------------------------------------------------------------------------

case_threads_100000() {
  run "$1" 20 train --env cartpole --agent ppo --threads 100000 --steps 1000 \
    --out "$(side_dir "$1")/threads"
  BAD=1
  [ $RC -eq 2 ] && [ $SECS -lt 10 ] && BAD=0
  TEXT=$(said)
}

# grid_file SIDE NAME KEYS: a sweep file of one seed x 1000^KEYS settings (KEYS 2 or 3).
grid_file() {
  local f values key n=0
  f=$(side_dir "$1")/$2.yaml
  values=$(seq -f '0.9%04g' 1 1000 | paste -sd, | sed 's/,/, /g')
  {
    printf 'env: cartpole\nagent: ppo\nsteps: 1000\nsweep:\n  seeds: 1\n  grid:\n'
    for key in gamma gae_lambda ent_coef; do
      n=$((n + 1))
      [ $n -le "$3" ] || break
      printf '    %s agent.%s: [%s]\n' "$([ $n -eq 1 ] && echo - || echo ' ')" "$key" "$values"
    done
  } >"$f"
  echo "$f"
}

# list_grid SIDE FILE SECONDS KB: `sweep FILE --list` in at most KB of address space; time and
# peak memory from /usr/bin/time.
list_grid() {
  local d
  d=$(side_dir "$1")
  (ulimit -v "$4" && cd "$d" && /usr/bin/time -f '%e s, %M KB' -o "$d/time" \
    timeout --preserve-status -k 5 "$3" "$(build_of "$1")/bin/spotter" sweep "$2" --list \
    >"$d/stdout" 2>"$d/stderr")
  RC=$?
  OUT=$d/stdout ERR=$d/stderr LIMIT=$3
  SECS=$(tail -1 "$d/time" | cut -d. -f1)
  USAGE=$(tail -1 "$d/time")
}

case_grid_of_a_million_runs() {
  list_grid "$1" "$(grid_file "$1" million 2)" 120 8000000
  BAD=1
  [ $RC -eq 2 ] && has 'max-runs|max_runs' && BAD=0
  TEXT="$(said | cut -c1-150) [$USAGE; $(grep -c . "$OUT") runs listed]"
}

# 10^9 runs, in 3 GB of address space (the machine would take long to run out of its memory).
case_grid_of_a_billion_runs() {
  list_grid "$1" "$(grid_file "$1" billion 3)" 120 3000000
  BAD=1
  [ $RC -eq 2 ] && has 'max-runs|max_runs' && BAD=0
  TEXT="$(said | cut -c1-150) [$USAGE; limit 3 GB]"
}

case_sigterm_during_a_long_evaluation() {
  local d
  d=$(side_dir "$1")/long_eval
  rm -rf "$d"
  # 10^8 evaluation episodes where they are allowed, else the most allowed (10^5).
  local episodes=100000000
  run "$1" 5 train --env cartpole --agent random --steps 300 --eval-every 100 \
    --eval-episodes "$episodes" --out "$d"
  if [ $RC -eq 2 ] && has 'eval-episodes'; then
    local refused
    refused=$(said)
    rm -rf "$d"
    run "$1" 5 train --env cartpole --agent random --steps 200 --eval-every 100 \
      --eval-episodes 100000 --out "$d"
    TEXT="$refused; with 100000: SIGTERM after 5 s: exit $RC in $SECS s"
  else
    TEXT="SIGTERM after 5 s: $(said)"
  fi
  BAD=1
  [ $RC -eq $((128 + 15)) ] && BAD=0
}

case_hung_run_in_a_sweep() {
  local so f d
  so=$(plugin "$1" hostile_3 "$HERE/../tests/fixtures/plugins/hostile_env.cc" -DHOSTILE_MODE=3 \
    -DHOSTILE_NAME='"hostile-hangs"') || { BAD=0 TEXT="no plugin"; return; }
  d=$(side_dir "$1")
  mkdir -p "$d/hangs"
  cp "$so" "$d/hangs/"
  f=$d/hangs.yaml
  printf 'env: hostile-hangs\nagent: random\nsteps: 1000\nsweep:\n  seeds: 1\n' >"$f"
  rm -rf "$d/hang_sweep"
  SPOTTER_PLUGIN_PATH=$d/hangs run "$1" 40 sweep "$f" --run-timeout 3 --out "$d/hang_sweep"
  BAD=1
  [ "$SECS" -lt "$LIMIT" ] && has "TIMED OUT" && BAD=0
  TEXT="sweep --run-timeout 3: $(said)"
  if [ $RC -eq 2 ] && has "run-timeout"; then
    rm -rf "$d/hang_sweep"
    SPOTTER_PLUGIN_PATH=$d/hangs run "$1" 40 sweep "$f" --out "$d/hang_sweep"
    TEXT="$TEXT; without it: $(said | cut -c1-60)"
  fi
  has "TIMED OUT" &&
    TEXT="sweep --run-timeout 3: exit $RC in $SECS s: $(grep -h -m1 'TIMED OUT' "$OUT" "$ERR" | cut -c1-120)"
}

# --- item 7: smaller ones -------------------------------------------------------------------------

case_disk_full_after_final() {
  local d
  d=$(side_dir "$1")/final_full
  rm -rf "$d"
  # No checkpoint before the end: the final one is the only one.
  with_fault "$1" /checkpoints/final 1 enospc train --env cartpole --agent random --steps 400 \
    --eval-every 500 --eval-episodes 2 --seed 3 --out "$d"
  local first="train: $(said)"
  run "$1" 60 train --resume "$d"
  BAD=1
  [ $RC -eq 0 ] && BAD=0
  TEXT="$first; resume: $(said)"
}

case_write_error_names_the_reason() {
  ERR=$(side_dir "$1")/full.err OUT=/dev/null RC=1
  [ -f "$ERR" ] || { TEXT="(needs full_disk_during_checkpoint)"; BAD=0; return; }
  BAD=1
  has 'No space left on device' && BAD=0
  TEXT="the full-disk run of item 1 said: $(said)"
}

case_config_is_a_folder() {
  mkdir -p "$(side_dir "$1")/a_folder"
  run "$1" 30 train --config "$(side_dir "$1")/a_folder" --steps 100 --out "$(side_dir "$1")/cf"
  BAD=1
  [ $RC -eq 2 ] && has 'a_folder' && BAD=0
  TEXT=$(said)
}

case_duplicate_key_in_train_config() {
  local f=$(side_dir "$1")/dup.yaml d=$(side_dir "$1")/dup
  rm -rf "$d"
  printf 'env: cartpole\nagent: random\nsteps: 100\nsteps: 200\neval-every: 50\n' >"$f"
  run "$1" 30 train --config "$f" --out "$d"
  BAD=1
  [ $RC -eq 2 ] && has 'steps' && BAD=0
  TEXT=$(said)
}

case_duplicate_key_in_sweep_file() {
  local f=$(side_dir "$1")/dup_sweep.yaml
  printf 'env: cartpole\nagent: random\nsteps: 100\nsweep:\n  seeds: 2\n  seeds: 3\n' >"$f"
  run "$1" 30 sweep "$f" --list
  BAD=1
  [ $RC -eq 2 ] && has 'seeds' && BAD=0
  TEXT="$(said) ($(grep -c . "$OUT") runs listed)"
}

case_seed_minus_one() {
  local d=$(side_dir "$1")/seed
  rm -rf "$d"
  run "$1" 30 train --env cartpole --agent random --steps 100 --eval-every 50 --seed -1 --out "$d"
  BAD=1
  [ $RC -eq 2 ] && BAD=0
  local recorded=""
  [ -f "$d/config.json" ] && recorded=" (config.json: $(grep -o '"seed": [0-9]*' "$d/config.json"))"
  TEXT="$(said)$recorded"
}

# small_run SIDE NAME SEED: a finished run of 600 steps with evaluations at 200, 400, 600.
small_run() {
  local d=$(side_dir "$1")/$2
  rm -rf "$d"
  run "$1" 60 train --env cartpole --agent random --steps 600 --eval-every 200 --eval-episodes 2 \
    --seed "$3" --out "$d"
  echo "$d"
}

# small_sweep SIDE NAME: a finished sweep of 2 seeds like small_run; its second run's eval.csv is
# printed.
small_sweep() {
  local d=$(side_dir "$1")/$2
  rm -rf "$d"
  mkdir -p "$d"
  printf 'env: cartpole\nagent: random\nsteps: 600\neval-every: 200\neval-episodes: 2\n' >"$d/s.yaml"
  printf 'sweep:\n  seeds: 2\n' >>"$d/s.yaml"
  run "$1" 120 sweep "$d/s.yaml" --out "$d/sweep"
  find "$d/sweep" -name eval.csv | sort | tail -1
}

# report_row SIDE NAME: `spotter report` of that sweep; TEXT gets report.csv's seeds, incomplete
# and reached columns and the first warning.
report_row() {
  local d=$(side_dir "$1")/$2
  run "$1" 60 report "$d/sweep" --out "$d/report"
  SEEDS=$(sed -n 2p "$d/report/report.csv" | cut -d, -f5)
  INCOMPLETE=$(sed -n 2p "$d/report/report.csv" | cut -d, -f6)
  REACHED=$(sed -n 2p "$d/report/report.csv" | cut -d, -f7)
  TEXT="report.csv: seeds $SEEDS, incomplete $INCOMPLETE, reached $REACHED; $(said)"
}

case_report_counts_a_run_without_evaluations() {
  local e
  e=$(small_sweep "$1" rep)
  head -1 "$e" >"$e.tmp" && mv "$e.tmp" "$e"  # finished, but no evaluation row
  report_row "$1" rep
  BAD=1
  [ "$SEEDS" = 1 ] && [ "$INCOMPLETE" = 1 ] && BAD=0
}

case_inf_evaluation_reaches_the_threshold() {
  local e
  e=$(small_sweep "$1" inf)
  printf '700,inf,0,2,500\n' >>"$e"  # cartpole's threshold is 475
  report_row "$1" inf
  BAD=1
  [ "$REACHED" = 0 ] && BAD=0
}

case_corrupt_summary_in_compare() {
  local a
  a=$(small_run "$1" corrupt 1)
  printf '{"steps": ' >"$a/summary.json"
  run "$1" 60 compare "$a"
  BAD=1
  [ $RC -ne 0 ] && has 'summary.json' && BAD=0
  TEXT=$(said)
}

# --- item 8: conformance holes, through spotter check -------------------------------------------

# check_run SIDE SO: `spotter check SO`; sets FAILS (failed checks), BOX_FAILS (those on an env
# with a Box action space: every built-in env but cartpole) and TEXT.
check_run() {
  run "$1" 600 check "$2"
  FAILS=$(grep -c '^fail' "$OUT")
  BOX_FAILS=$(grep '^fail' "$OUT" | grep -vc ' on cartpole ')
  TEXT="check: exit $RC, $(tail -1 "$OUT"), $BOX_FAILS failed on Box-action envs"
  [ "$FAILS" -eq 0 ] || TEXT="$TEXT; first: $(grep -m1 '^fail' "$OUT" | cut -c7-130)"
}

# check_intervention SIDE NAME MODE: a fixture of sloppy_intervention.cc, checked.
check_intervention() {
  local so
  so=$(plugin "$1" "$2" "$FIXTURES/sloppy_intervention.cc" -DFIXTURE_MODE="$3") ||
    { FAILS=0 BOX_FAILS=0 TEXT="could not build it against this SDK"; return; }
  check_run "$1" "$so"
}

# Declares kSetsAction and leaves the action alone: on Box actions the old check asserted nothing.
case_check_claims_action() {
  check_intervention "$1" claims_action 1
  BAD=1
  [ "$BOX_FAILS" -gt 0 ] && BAD=0
}

# Executes the full restoring action whatever its magnitude: push's magnitude was tested nowhere.
case_check_ignores_magnitude() {
  check_intervention "$1" ignores_magnitude 4
  BAD=1
  [ "$BOX_FAILS" -gt 0 ] && BAD=0
}

# Sets the action as declared and halves the velocities undeclared.
case_check_hidden_state_write() {
  check_intervention "$1" hidden_state_write 2
  BAD=1
  [ "$FAILS" -gt 0 ] && BAD=0
}

# A boundary whose contacts pay the agent: a sloppy boundary fixture (the old tree had none).
case_check_sloppy_boundary() {
  local so
  so=$(plugin "$1" sloppy_boundary "$FIXTURES/sloppy_boundary.cc") || { BAD=0 TEXT="no plugin"; return; }
  check_run "$1" "$so"
  BAD=1
  [ "$FAILS" -gt 0 ] && BAD=0
  # At a7012b7 the checks already fail it (contact-counted): the hole was the missing fixture.
  [ "$1" = old ] && [ "$BAD" = 0 ] && NOT_A_FAILURE="a7012b7's checks already fail it"
}

# --- the table ------------------------------------------------------------------------------------

both 1 kill_between_checkpoint_and_tables case_kill_between_checkpoint_and_tables
both 1 full_disk_during_checkpoint case_full_disk_during_checkpoint
both 2 march_haswell_plugin case_march_haswell_plugin
both 3 non_std_exception case_non_std_exception
both 3 nan_observations case_nan_observations
both 3 wrong_size_observations case_wrong_size_observations
both 4 next_eval_far_in_the_past case_next_eval_far_in_the_past
both 4 short_running_entry case_short_running_entry
both 4 short_observations_entry case_short_observations_entry
both 4 nan_in_cartpole_state case_nan_in_cartpole_state
both 5 symlink_loop_in_plugin_path case_symlink_loop_in_plugin_path
both 5 static_constructor_exits case_static_constructor_exits
both 6 threads_100000 case_threads_100000
both 6 grid_of_a_million_runs case_grid_of_a_million_runs
both 6 grid_of_a_billion_runs case_grid_of_a_billion_runs
both 6 sigterm_during_a_long_evaluation case_sigterm_during_a_long_evaluation
both 6 hung_run_in_a_sweep case_hung_run_in_a_sweep
both 7 disk_full_after_final case_disk_full_after_final
both 7 write_error_names_the_reason case_write_error_names_the_reason
both 7 config_is_a_folder case_config_is_a_folder
both 7 duplicate_key_in_train_config case_duplicate_key_in_train_config
both 7 duplicate_key_in_sweep_file case_duplicate_key_in_sweep_file
both 7 seed_minus_one case_seed_minus_one
both 7 report_counts_a_run_without_evaluations case_report_counts_a_run_without_evaluations
both 7 inf_evaluation_reaches_the_threshold case_inf_evaluation_reaches_the_threshold
both 7 corrupt_summary_in_compare case_corrupt_summary_in_compare
both 8 check_claims_action case_check_claims_action
both 8 check_ignores_magnitude case_check_ignores_magnitude
both 8 check_hidden_state_write case_check_hidden_state_write
both 8 check_sloppy_boundary case_check_sloppy_boundary

echo
echo "old: $OLD ($(git -C "$(sed -n 's/^Spotter_SOURCE_DIR:STATIC=//p' "$OLD/CMakeCache.txt")" rev-parse --short HEAD 2>/dev/null))"
echo "new: $NEW ($(git -C "$(sed -n 's/^Spotter_SOURCE_DIR:STATIC=//p' "$NEW/CMakeCache.txt")" rev-parse --short HEAD 2>/dev/null))"
echo
pass=0 na=0
for r in "${ROWS[@]}"; do
  IFS='|' read -r item name old new verdict <<<"$r"
  [ "$verdict" = PASS ] && pass=$((pass + 1))
  [ "$verdict" = N/A ] && na=$((na + 1))
  printf '%-4s %-42s %s\n     old: %s\n     new: %s\n' "$verdict" "$item $name" "" "$old" "$new"
done
echo
echo "fault-repro: $pass of $((${#ROWS[@]} - na)) rows PASS (old build shows the failure, new" \
  "build does not); $na N/A (the old build already did it right)"
[ "$pass" -eq $((${#ROWS[@]} - na)) ]
