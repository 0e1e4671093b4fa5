#!/usr/bin/env bash
# The layers of src/CMakeLists.txt, checked on the sources: no file includes a header of a layer
# its library does not link (core knows no domain; grid and arm know neither each other nor the
# studio; the studio knows no domain). The link graph catches calls; this catches includes.
#   layers_test.sh <source dir>
set -euo pipefail
cd "$1"
core="core tables inference evaluation studies io analysis"
declare -A allowed=(
  [core]="$core" [tables]="$core" [inference]="$core" [evaluation]="$core" [studies]="$core" [io]="$core" [analysis]="$core"
  [grid]="$core grid" [arm]="$core arm" [domains]="$core grid arm domains" [studio]="$core studio")
failures=0 checked=0
for layer in "${!allowed[@]}"; do
  for f in $(find "src/$layer" "include/ird/$layer" -name '*.[ch]pp' 2>/dev/null); do
    checked=$((checked + 1))
    while IFS= read -r used; do
      case " ${allowed[$layer]} " in
        *" $used "*) ;;
        *) echo "FAIL: $f (layer $layer) includes a header of ird/$used"; failures=$((failures + 1)) ;;
      esac
    done < <(sed -n 's|^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]ird/\([a-z_]*\)/.*|\1|p' "$f" | sort -u)
  done
done
# The Python module (python/) links core and the built-in domains, not the studio.
for f in $(find python -name '*.[ch]pp' 2>/dev/null); do
  checked=$((checked + 1))
  while IFS= read -r used; do
    case " $core grid arm domains " in
      *" $used "*) ;;
      *) echo "FAIL: $f (the Python module) includes a header of ird/$used"; failures=$((failures + 1)) ;;
    esac
  done < <(sed -n 's|^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]ird/\([a-z_]*\)/.*|\1|p' "$f" | sort -u)
done
echo "layers: $checked files checked, $failures bad includes"
[ "$checked" -gt 50 ] && [ "$failures" -eq 0 ]
