#!/usr/bin/env bash
# The installed Python module: `cmake --install --prefix P`, then `import ird` with only
# P/lib/python3/dist-packages on PYTHONPATH (not the build tree), plan and infer with it.
#   install_test.sh <build dir> <scratch dir> <python>
set -euo pipefail
build="$1" work="$2" python="$3"
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
site="$work/prefix/lib/python3/dist-packages"
test -f "$site/ird/__init__.py" || { echo "FAIL: no ird/__init__.py in $site"; exit 1; }
test -f "$site/ird/__init__.pyi" || { echo "FAIL: no type stubs in $site/ird"; exit 1; }
ls "$site"/ird/_ird*.so >/dev/null || { echo "FAIL: no extension module in $site/ird"; exit 1; }
cd "$work"  # away from the source tree, so nothing else named ird is found
env -u PYTHONPATH PYTHONPATH="$site" PYTHONDONTWRITEBYTECODE=1 IRD_CACHE_DIR="$work/cache" "$python" - "$site" <<'PY'
import os, sys
import numpy as np
import ird
site = sys.argv[1]
assert os.path.realpath(ird.__file__).startswith(os.path.realpath(site)), ird.__file__
world = ird.GridDomain().random_environments(3, seed=1)
tables = ird.build_tables(world, proxies=100, seed=1)
truth = np.array([-0.1, -0.35, -0.5, -0.7, -0.95])
proxies = ird.simulate_designer(world, truth, candidates=100)
post = ird.infer(world, tables, proxies, chains=2, warmup=100, samples=100)
assert post.draws.shape == (200, 5), post.draws.shape
print("installed ird", ird.__version__, "from", os.path.dirname(ird.__file__), "draws", post.draws.shape)
PY
echo "install + import: ok"
