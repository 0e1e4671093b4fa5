#!/usr/bin/env bash
# Every C++ file of the tree is formatted by the tree's .clang-format (applied once, 2026-12-20):
# a change that is not fails here. Fix with `scripts/format.sh`.
#   format_test.sh <source dir>
set -euo pipefail
cd "$1"
files=$(git ls-files --cached --others --exclude-standard '*.cpp' '*.hpp' '*.h' 2>/dev/null || find apps bench fuzz include src tests examples -name '*.[ch]pp')
count=$(echo "$files" | wc -w)
[ "$count" -gt 100 ] || { echo "FAIL: found only $count C++ files to check"; exit 1; }
if ! clang-format --dry-run --Werror $files; then
  echo "FAIL: the files above are not formatted (scripts/format.sh formats them)"
  exit 1
fi
echo "format: $count files formatted"
