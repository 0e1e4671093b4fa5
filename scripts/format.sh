#!/usr/bin/env bash
# Formats every C++ file of the tree, new ones not yet added too, with .clang-format
# (tests/format_test.sh checks it).
set -euo pipefail
cd "$(dirname "$0")/.."
git ls-files --cached --others --exclude-standard '*.cpp' '*.hpp' '*.h' | xargs clang-format -i
