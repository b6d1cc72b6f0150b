#!/usr/bin/env bash
# One owner per fact: no C++ file in core/ or apps/ but core/src/run_folder.cc spells a run
# folder's file names, checkpoint names or CSV headers, and none keeps a table of env thresholds
# (they come from the env's reward_threshold(), summary.json or --threshold). Prints each
# offending line; exit 1 if there is one. With FILE arguments, checks those files instead (the
# test suite shows on a fixture that the check can fail).
set -euo pipefail
cd "$(dirname "$0")/.."
owner=core/src/run_folder.cc
if [ $# -gt 0 ]; then
  files="$*"
else
  files=$(git ls-files 'core/*.cc' 'core/*.h' 'apps/*.cc' 'apps/*.h' 2>/dev/null ||
    find core apps -name '*.cc' -o -name '*.h')
fi
names='"(config|summary|settings|trainer)\.json"|"(episodes|eval|updates|schedule)\.csv"|"DONE"|'
names+='"\.lock"|"(train|attempts)\.log"|"run\.yaml"|"checkpoints"|"env_"|'
names+='Checkpoint\("(latest|final)"|"step,(episode|mean_return|update|key)'
thresholds='DefaultThreshold|\{"(cartpole|hopper|walker2d|pendulum)", *-?[0-9]'
bad=0
for f in $files; do
  [ "$f" = "$owner" ] && continue
  if grep -nE "$names|$thresholds" "$f" | sed "s|^|$f:|"; then bad=1; fi
done
if [ "$bad" -ne 0 ]; then
  echo "check-run-folder-names: the lines above name run-folder files or thresholds outside $owner"
  exit 1
fi
echo "check-run-folder-names: $(echo "$files" | wc -w) files; run-folder names only in $owner"
