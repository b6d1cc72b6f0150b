#!/usr/bin/env bash
# Fails if a C++ file of the project is not formatted by the committed .clang-format.
set -euo pipefail
cd "$(dirname "$0")/.."
files=$(git ls-files '*.cc' '*.h' 2>/dev/null || find core apps plugins tests bench examples -name '*.cc' -o -name '*.h')
[ -n "$files" ] || { echo "check-format: no files"; exit 1; }
clang-format --dry-run --Werror $files
echo "check-format: $(echo "$files" | wc -w) files formatted"
