#!/usr/bin/env bash
# The installed SDK, end to end (issue: plugins for out-of-tree authors): install Spotter to a
# fresh prefix, move the prefix (an installed spotter finds its plugins relative to itself), build
# examples/out-of-tree-boundary against it with nothing of this repository but the package, then
# list, check and train with the new boundary through the installed spotter. The example is
# built without a build type (-O0; the documented line adds -DCMAKE_BUILD_TYPE=Release): this
# checks that it builds, loads and trains, not its speed.
#
#   out_of_tree.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake --install "$build" --prefix "$work/first" >/dev/null
mv "$work/first" "$work/prefix"
S="$work/prefix/bin/spotter"
"$S" list --kind env | grep -q '^cartpole ' || { echo "installed spotter lacks cartpole"; exit 1; }

# A plugin is built with the host's sanitizer flags or refused (docs/abi.md): a sanitized build
# (scripts/sanitize.sh) builds the example with its own compile and link flags (none otherwise).
cached() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt"; }
cmake -S "$src/examples/out-of-tree-boundary" -B "$work/example" -G Ninja \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_CXX_FLAGS="$(cached CMAKE_CXX_FLAGS)" \
  -DCMAKE_MODULE_LINKER_FLAGS="$(cached CMAKE_MODULE_LINKER_FLAGS)" \
  -DCMAKE_SHARED_LINKER_FLAGS="$(cached CMAKE_SHARED_LINKER_FLAGS)" >/dev/null
cmake --build "$work/example" >/dev/null
"$S" list --plugin-path "$work/example" | grep -q '^velocity-band  *boundary' \
  || { echo "velocity-band not listed"; exit 1; }
"$S" check velocity-band --plugin-path "$work/example"
OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 "$S" train --plugin-path "$work/example" \
  --env cartpole --agent ppo --boundary velocity-band --steps 20000 --out "$work/run" 2>/dev/null
contacts=$(awk -F, 'NR > 1 { n += $6 } END { print n + 0 }' "$work/run/episodes.csv")
echo "velocity-band training: $contacts contacts"
[ "$contacts" -gt 0 ] || { echo "the out-of-tree boundary was never touched"; exit 1; }
