#!/usr/bin/env bash
# Installs the Debian packages ird builds with, only those missing. Idempotent.
set -euo pipefail
packages=(cmake ninja-build g++ make libeigen3-dev nlohmann-json3-dev libcli11-dev
          clang clang-format libgtest-dev libgmock-dev libbenchmark-dev python3-jsonschema
          python3-scipy python3-statsmodels  # the analysis tests' references (tests/analysis/reference_check.py)
          pybind11-dev python3-dev python3-numpy python3-pytest  # the Python module (python/) and its tests
          coinor-libipopt-dev pkg-config libcpp-httplib-dev libsqlite3-dev libboost-dev
          chromium chromium-driver zlib1g-dev nginx-core openssl curl
          libopenmpi-dev openmpi-bin  # `ird tables` and `ird study` under mpirun (docs/scaling.md)
          libzip-dev  # the binary proxy tables (.npz archives; docs/formats.md)
          libclang-rt-14-dev)  # clang's sanitizer runtimes (docs/robustness.md)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm (the studio's front end): the machine's own when it has both (the image's
# Node.js 20 ships npm, and Debian's npm package conflicts with it), else Debian's nodejs npm.
command -v node >/dev/null && command -v npm >/dev/null || missing+=(nodejs npm)
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi
# The studio's front end: its npm packages, pinned by web/package-lock.json (again when the
# lockfile is newer than the installed tree).
web="$(cd "$(dirname "$0")/.." && pwd)/web"
if [ -f "$web/package-lock.json" ] && { [ ! -d "$web/node_modules" ] || [ "$web/package-lock.json" -nt "$web/node_modules" ]; }; then
  echo "setup: npm ci in web/" >&2
  (cd "$web" && npm ci --no-audit --no-fund --loglevel=error && touch node_modules)
fi
