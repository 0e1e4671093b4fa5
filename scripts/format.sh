#!/usr/bin/env bash
# Formats every C++ file of the tree with .clang-format (tests/format_test.sh checks it).
set -euo pipefail
cd "$(dirname "$0")/.."
git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format -i
