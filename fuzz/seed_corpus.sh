#!/usr/bin/env bash
# Seeds each fuzzer's corpus folder, OUT/<fuzzer>/, from the bundled examples and from files the
# CLI writes (docs/robustness.md). Usage: seed_corpus.sh IRD_CLI SOURCE_DIR OUT. Idempotent:
# seeds are rewritten, inputs the fuzzers added are kept.
set -euo pipefail
ird="$1"; src="$2"; out="$3"
mkdir -p "$out"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
export IRD_CACHE_DIR="$tmp/cache"
ex="$src/examples"
for f in world plan weights proxies prior posterior tables tables_npz experiment study project studio; do mkdir -p "$out/$f"; done

# Files the CLI writes, on the bundled grid training set (small settings: seeds should be short).
cat >"$tmp/truth.json" <<'J'
{"format": "ird.weights", "weights": {"road": -0.1, "grass": -0.35, "sand": -0.5, "water": -0.7, "lava": -0.95}}
J
cat >"$tmp/arm-weights.json" <<'J'
{"format": "ird.weights", "weights": {"head": -0.6, "torso": -0.5, "vase": -0.3, "table": -0.2}}
J
cat >"$tmp/walls.json" <<'J'
{"kind": "grid", "terrains": [{"name": "a", "letter": "a"}, {"name": "b", "letter": "b"}], "weight_min": -2, "weight_max": -0.1,
 "random": {"rows": 5, "cols": 6, "min_present": 1, "max_present": 2, "patches": 3, "wall_fraction": 0.2, "min_start_goal_distance": 0.3}}
J
"$ird" generate -n 2 --seed 3 -o "$tmp/generated.json"
"$ird" generate --spec "$tmp/walls.json" -n 2 --seed 4 -o "$tmp/walls-world.json"
"$ird" tables -w "$ex/grid/train5.json" -m 12 --seed 2 -o "$tmp/tables.json" 2>/dev/null
"$ird" tables -w "$ex/grid/train5.json" -m 12 --seed 2 -o "$tmp/tables.npz" 2>/dev/null
"$ird" design -w "$ex/grid/train5.json" --truth "$tmp/truth.json" --candidates 50 -o "$tmp/independent.json"
"$ird" design -w "$ex/grid/train5.json" --truth "$tmp/truth.json" --mode joint --candidates 50 -o "$tmp/joint.json"
"$ird" infer -w "$ex/grid/train5.json" -d "$tmp/independent.json" -t "$tmp/tables.json" --chains 2 --warmup 10 \
  --samples 6 --thin 1 -o "$tmp/posterior.json" 2>/dev/null
"$ird" plan -w "$ex/grid/train5.json" --weights "$tmp/truth.json" -o "$tmp/plans.json"

cp "$ex/grid/train5.json" "$out/world/train5.json"
cp "$ex/arm/train3.json" "$out/world/train3.json"
cp "$tmp/generated.json" "$out/world/generated.json"
cp "$tmp/walls-world.json" "$out/world/walls.json"
{ cat "$tmp/generated.json"; printf '\0'; cat "$tmp/truth.json"; } >"$out/plan/grid"
{ cat "$ex/arm/train3.json"; printf '\0'; cat "$tmp/arm-weights.json"; } >"$out/plan/arm"
cp "$tmp/truth.json" "$out/weights/grid.json"
cp "$tmp/arm-weights.json" "$out/weights/arm.json"
cp "$tmp/independent.json" "$out/proxies/independent.json"
cp "$tmp/joint.json" "$out/proxies/joint.json"
echo '{"kind": "uniform"}' >"$out/prior/uniform.json"
echo '{"kind": "gaussian", "mean": {"road": -0.5, "grass": -0.5, "sand": -0.5, "water": -0.5, "lava": -0.5}, "sd": {"road": 0.2, "grass": 0.2, "sand": 0.2, "water": 0.2, "lava": 0.2}}' \
  >"$out/prior/gaussian.json"
cp "$tmp/posterior.json" "$out/posterior/posterior.json"
cp "$tmp/tables.json" "$out/tables/tables.json"
cp "$tmp/tables.npz" "$out/tables_npz/tables.npz"
cp "$ex/grid/demo.json" "$out/experiment/demo.json"
cp "$ex/grid/demo-harder-joint.json" "$out/experiment/demo-harder-joint.json"
for f in "$ex"/studies/*.json; do cp "$f" "$out/study/$(basename "$f")"; done
sed 's#"\.\./grid/#"../grid/#' "$ex/studio/grid.json" >"$out/project/grid.json"
cp "$ex/studio/arm.json" "$out/project/arm.json"

# Studio bodies: the first byte picks the route (fuzz_studio.cpp).
body() { printf "\\x$(printf %02x "$1")%s" "$2" >"$out/studio/$3"; }
body 0 '{"project": "grid"}' session
body 1 '{"type": "slider", "environment": "train-1", "feature": "road", "value": -0.3}' slider
body 1 '{"type": "slider", "environment": null, "feature": "lava", "value": -0.9}' slider-joint
body 2 '{"environment": "train-1"}' run
body 2 '{"environment": null, "weights": {"road": -0.1, "grass": -0.35, "sand": -0.5, "water": -0.7, "lava": -0.95}}' run-joint
body 3 "$(cat "$tmp/joint.json")" import-proxies
body 3 "$(cat "$tmp/truth.json")" import-weights
body 4 '{"title": "t", "project": "grid", "truth": {"road": -0.1, "grass": -0.35, "sand": -0.5, "water": -0.7, "lava": -0.95}, "order": "counterbalanced", "participants": 2}' study
body 5 '{"count": 2}' participants
body 6 '{"type": "slider", "environment": "train-1", "feature": "sand", "value": -0.4}' study-slider
body 7 '{"environment": "train-2"}' study-run
body 8 "{\"condition\": \"independent\", \"proxies\": $(python3 -c 'import json,sys; print(json.dumps(json.load(open(sys.argv[1]))["proxies"]))' "$tmp/independent.json")}" submit
body 9 '{"weights": {"road": -0.1, "grass": -0.35, "sand": -0.5, "water": -0.7, "lava": -0.95}}' goal
