#!/usr/bin/env bash
# Schema test: validates the bundled examples and fresh outputs of every `ird` subcommand
# against docs/schemas/*.schema.json (JSON Schema draft 2020-12). Prints one line per file;
# exits non-zero on any validation error, a failing command, an invalid schema, a schema
# property without a "description", or a schema that no file exercised.
#
# Usage: tests/schemas/validate.sh IRD_CLI [SOURCE_DIR]
#   IRD_CLI     the built `ird` binary
#   SOURCE_DIR  the repository (default: two folders up from this script); its docs/schemas/
#               and examples/grid/ are used
# Needs Debian's /usr/bin/python3 with python3-jsonschema (scripts/setup.sh installs it).
set -euo pipefail

cli=${1:?usage: validate.sh IRD_CLI [SOURCE_DIR]}
src=${2:-$(dirname "${BASH_SOURCE[0]}")/../..}
# Absolute paths: the commands run in a temporary folder.
cli=$(cd "$(dirname "$cli")" && pwd)/$(basename "$cli")
src=$(cd "$src" && pwd)
py=/usr/bin/python3
schemas="$src/docs/schemas"
examples="$src/examples/grid"

if ! "$py" -c 'import jsonschema' 2>/dev/null; then
  echo "validate.sh: $py cannot import jsonschema; run scripts/setup.sh (python3-jsonschema)" >&2
  exit 1
fi
[ -x "$cli" ] || { echo "validate.sh: $cli is not an executable" >&2; exit 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"

# run ARGS...: runs `ird ARGS...`, stdout and stderr kept aside; a failure stops the test.
run() {
  local rc=0
  "$cli" "$@" >"$tmp/cmd.out" 2>"$tmp/cmd.err" || rc=$?
  if [ "$rc" -ne 0 ]; then
    echo "FAIL  ird $* exited with $rc"
    sed 's/^/      /' "$tmp/cmd.err"
    exit 1
  fi
}

# Inputs written by hand, as a user would.
cat >truth.json <<'JSON'
{"format": "ird.weights", "weights": {"road": -0.1, "grass": -0.35, "sand": -0.5, "water": -0.7, "lava": -0.95}}
JSON
cat >spec.json <<'JSON'
{"kind": "grid", "random": {"rows": 8, "cols": 10, "patches": 8, "wall_fraction": 0.1}}
JSON
cat >prior.json <<'JSON'
{"kind": "gaussian",
 "mean": {"road": -0.5, "grass": -0.5, "sand": -0.5, "water": -0.5, "lava": -0.5},
 "sd": {"road": 0.5, "grass": 0.5, "sand": 0.5, "water": 0.5, "lava": 0.5}}
JSON

# Fresh outputs of every subcommand, small enough to take seconds.
run generate -n 3 --seed 3 -o world.json
run generate --spec spec.json -n 2 -o walls.json
run generate --training -n 3 --proxies 500 --truth truth.json -o training.json
run plan -w world.json --weights truth.json -o plans.json
run tables -w world.json -m 200 -o tables.json
run tables -w world.json -m 200 -o tables.npz
"$py" -c 'import zipfile; open("tables_npz_header.json", "wb").write(zipfile.ZipFile("tables.npz").read("header.json"))'
run design -w world.json --truth truth.json --candidates 500 -o proxies_independent.json
run design -w world.json --truth truth.json --candidates 500 --mode joint --joint-beta 4 -o proxies_joint.json
run infer -w world.json -d proxies_independent.json -t tables.json --samples 100 --warmup 100 -o posterior_independent.json
run infer -w world.json -d proxies_joint.json -m 200 --samples 100 --warmup 100 --prior prior.json -o posterior_joint.json
run evaluate -w world.json --truth truth.json -n 5 --weights truth.json \
    --posterior posterior_independent.json --posterior posterior_joint.json -o regret.json
run feasible -w world.json --truth truth.json -m 200 -o feasible.json
run demo --out-dir demo -n 5
# A study export as the studio writes it (CSV, two between factors, one participant still
# being scored), analysed; and the bundled example export.
{
  echo "study,participant,participant_index,stage,condition,position,started_at,submitted_at,total_seconds,seconds_a,unattributed_seconds,runs_total,runs_a,slider_events,reversals_total,reversals_road,regret_state,regret_nominal,regret_augmented,regret_risk_averse,sampler_status,q1,q2,q3,q4,q5,q6,proxies,num_envs,feasible_size"
  for i in 0 1 2 3 4 5; do
    envs=$((3 + 2 * (i % 2))); fs=$((10 + 7 * i))
    echo "s,p$i,$i,done,independent,1,,,$((100 + 17 * i)),50,$((50 + 17 * i)),$((4 + i)),$((4 + i)),9,2,2,done,0.$((10 + i)),,0.$((9 + i)),ok,6,2,5,5,3,2,,$envs,$fs"
    echo "s,p$i,$i,done,joint,2,,,$((250 + 9 * i * i)),,$((250 + 9 * i * i)),$((9 - i)),,14,5,5,done,0.$((40 - 3 * i)),0.$((30 - i)),0.$((28 - i)),ok,$((2 + i % 3)),5,3,2,5,6,,$envs,$fs"
  done
  echo "s,p6,6,condition,independent,1,,,120,60,60,3,3,5,1,1,pending,,,,,,,,,,,,3,20"
} >study.csv
run analyze study.csv --out-dir analysis
run analyze study.csv --factors num_envs --out-dir analysis_num_envs
run analyze "$src/examples/study/study.csv" --out-dir analysis_example
# Nobody answered the questionnaire (as in a simulated study): ease of use and alpha without data.
"$py" -c 'import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
qs = [rows[0].index("q%d" % i) for i in range(1, 7)]
for r in rows[1:]:
    for i in qs: r[i] = ""
csv.writer(open(sys.argv[2], "w", newline="")).writerows(rows)' study.csv quiet.csv
run analyze quiet.csv --out-dir analysis_quiet

# Each bundled arm scene, and a random one, against the scene schema.
"$py" -c 'import json, sys
w = json.load(open(sys.argv[1]))
for i, e in enumerate(w["environments"]): json.dump(e, open("arm_scene_%d.json" % i, "w"))' "$(dirname "$examples")/arm/train3.json"
run generate --spec <(echo '{"kind": "arm"}') -n 1 --seed 4 -o arm_world.json
"$py" -c 'import json; json.dump(json.load(open("arm_world.json"))["environments"][0], open("arm_scene_random.json", "w"))'

# SCHEMA[#POINTER]  FILE  LABEL (a pointer validates against a part of a schema).
cat >pairs.txt <<LIST
environments $examples/train5.json examples/grid/train5.json
experiment $examples/demo.json examples/grid/demo.json
study $src/examples/studies/main.json examples/studies/main.json
study $src/examples/studies/environments.json examples/studies/environments.json
study $src/examples/studies/features.json examples/studies/features.json
study $src/examples/studies/factorial.json examples/studies/factorial.json
environments world.json ird-generate
environments walls.json ird-generate-spec
environments#/\$defs/grid_domain spec.json hand-written-spec
environments training.json ird-generate-training
weights truth.json hand-written-weights
plans plans.json ird-plan
proxy_tables tables.json ird-tables
proxy_tables_npz tables_npz_header.json ird-tables-npz-header
proxies proxies_independent.json ird-design-independent
proxies proxies_joint.json ird-design-joint
experiment#/properties/prior prior.json hand-written-prior
posterior posterior_independent.json ird-infer-independent
posterior posterior_joint.json ird-infer-joint
regret regret.json ird-evaluate
feasible_sets feasible.json ird-feasible
experiment_result demo/results.json ird-demo-results
arm_scene arm_scene_0.json examples/arm/train3.json[0]
arm_scene arm_scene_1.json examples/arm/train3.json[1]
arm_scene arm_scene_2.json examples/arm/train3.json[2]
arm_scene arm_scene_random.json ird-generate-arm
project $src/examples/studio/grid.json examples/studio/grid.json
analysis analysis/analysis.json ird-analyze
analysis analysis_num_envs/analysis.json ird-analyze-factors
analysis analysis_example/analysis.json ird-analyze-examples/study
analysis analysis_quiet/analysis.json ird-analyze-no-questionnaire
project $src/examples/studio/arm.json examples/studio/arm.json
LIST

"$py" - "$schemas" pairs.txt <<'PY'
import json, os, sys
import jsonschema

schema_dir, pairs_file = sys.argv[1], sys.argv[2]
failed = False
Validator = jsonschema.Draft202012Validator

def lint(node, where, root):
    """Every entry of every "properties" map has a description (its own or its $ref target's)."""
    bad = []
    if isinstance(node, dict):
        for name, sub in (node.get("properties") or {}).items():
            target = sub
            if isinstance(sub, dict) and "description" not in sub and "$ref" in sub:
                ref = sub["$ref"]
                if ref.startswith("#/"):
                    target = root
                    for part in ref[2:].split("/"):
                        target = target.get(part, {})
            if not (isinstance(target, dict) and "description" in target):
                bad.append(f"{where}/properties/{name}")
        for key, sub in node.items():
            bad += lint(sub, f"{where}/{key}", root)
    elif isinstance(node, list):
        for i, sub in enumerate(node):
            bad += lint(sub, f"{where}/{i}", root)
    return bad

schemas = {}
for name in sorted(os.listdir(schema_dir)):
    if not name.endswith(".schema.json"):
        continue
    path = os.path.join(schema_dir, name)
    try:
        with open(path) as f:
            s = json.load(f)
        Validator.check_schema(s)
    except Exception as e:  # malformed JSON or an invalid schema
        print(f"FAIL  schema {name}: {e}".splitlines()[0])
        failed = True
        continue
    for where in lint(s, "#", s):
        print(f"FAIL  schema {name}: {where} has no description")
        failed = True
    schemas[name[: -len(".schema.json")]] = s

used = set()
for line in open(pairs_file):
    if not line.strip():
        continue
    spec, rest = line.split(None, 1)
    path, label = rest.rsplit(None, 1)  # the path may contain spaces
    name, _, pointer = spec.partition("#")
    used.add(name)
    if name not in schemas:
        print(f"FAIL  {label}: no valid schema {name}.schema.json")
        failed = True
        continue
    root = schemas[name]
    sub = root
    for part in pointer.strip("/").split("/") if pointer else []:
        sub = sub[part]
    validator = Validator(sub, resolver=jsonschema.RefResolver.from_schema(root))
    try:
        with open(path) as f:
            instance = json.load(f)
    except Exception as e:
        print(f"FAIL  {label} ({path}): cannot read JSON: {e}")
        failed = True
        continue
    errors = sorted(validator.iter_errors(instance), key=lambda e: list(e.absolute_path))
    if errors:
        failed = True
        print(f"FAIL  {label} against {spec}: {len(errors)} error(s)")
        for e in errors[:5]:
            print(f"      at {e.json_path}: {e.message[:300]}")
    else:
        print(f"ok    {label} against {spec}")

for name in sorted(set(schemas) - used):
    print(f"FAIL  schema {name}.schema.json: no file was validated against it")
    failed = True
sys.exit(1 if failed else 0)
PY
