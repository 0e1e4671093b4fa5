#!/usr/bin/env bash
# `ird tables`, `ird study` and `ird demo` under mpirun (issue 14, item 4): the files are the
# same as one process's for 2 and 3 ranks (3 on 2 cores: --oversubscribe), a killed `ird
# tables` resumes from the chunks it wrote, a damaged chunk is planned again, and one failing
# rank stops them all.
#   mpi_test.sh <ird> <source dir>
set -euo pipefail
ird=$(realpath "$1")
src=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
# mpirun refuses root unless told (CI runs as root); the test's ranks are not a security boundary.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Loopback only: no network interface is needed or probed.
export OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none
world="$src/examples/grid/train5.json"
fail() { echo "FAIL: $*"; exit 1; }

# 1. Tables: one process, then 2 and 3 ranks; byte-identical files, no chunks left behind.
"$ird" tables -w "$world" -m 3000 --chunk-proxies 400 --threads 1 -o one.json 2>/dev/null
mpirun -np 2 "$ird" tables -w "$world" -m 3000 --chunk-proxies 400 --threads 1 -o two.json 2>two.err
mpirun -np 3 --oversubscribe "$ird" tables -w "$world" -m 3000 --chunk-proxies 400 --threads 1 -o three.json 2>three.err
cmp one.json two.json || fail "2 ranks wrote other tables than one process"
cmp one.json three.json || fail "3 ranks wrote other tables than one process"
grep -q "(2 ranks)" two.err || fail "2 ranks: no rank count on stderr: $(cat two.err)"
[ "$(grep -c 'distinct trajectories' three.err)" -eq 5 ] || fail "3 ranks: expected one summary per environment from rank 0 only"
[ ! -e two.json.chunks ] && [ ! -e three.json.chunks ] || fail "the chunk folder was left behind"
# Other chunk sizes give the same tables too (chunks are joined exactly).
"$ird" tables -w "$world" -m 3000 --chunk-proxies 7 --threads 2 -o sevens.json 2>/dev/null
cmp one.json sevens.json || fail "chunks of 7 proxies gave other tables"

# The arm's tables share plans after the chunks are joined, the re-plans split across the
# ranks: the same file for 1, 2 and 3 ranks (byte for byte, as each rank's plans are parsed).
# (24 proxies: with the scenes bundled since 21 Dec, 12 or 18 share no plan; 24 share one.)
arm="$src/examples/arm/train3.json"
"$ird" tables -w "$arm" -m 24 --chunk-proxies 4 --threads 1 -o arm1.npz 2>/dev/null
mpirun -np 2 "$ird" tables -w "$arm" -m 24 --chunk-proxies 4 --threads 1 -o arm2.npz 2>arm2.err
grep -q "re-plans from other proxies' trajectories" arm2.err || fail "arm: no plan was shared, nothing was split: $(cat arm2.err)" 
mpirun -np 3 --oversubscribe "$ird" tables -w "$arm" -m 24 --chunk-proxies 4 --threads 1 -o arm3.npz 2>/dev/null
cmp arm1.npz arm2.npz || fail "arm: 2 ranks wrote other tables than one process"
cmp arm1.npz arm3.npz || fail "arm: 3 ranks wrote other tables than one process"

# Bad input: a chunk size out of range, or a chunk folder that is a file: exit 2 naming it, and
# the output left as it was.
echo keep > kept.json
for bad in 0 -3 abc 10000001; do
  set +e; "$ird" tables -w "$world" -m 100 --chunk-proxies "$bad" -o kept.json 2>bad.err; code=$?; set -e
  [ "$code" -eq 2 ] && grep -q -- "--chunk-proxies" bad.err || fail "--chunk-proxies $bad: exit $code: $(cat bad.err)"
done
touch kept.json.chunks
set +e; "$ird" tables -w "$world" -m 100 -o kept.json 2>bad.err; code=$?; set -e
[ "$code" -eq 2 ] && grep -q "chunk folder kept.json.chunks" bad.err || fail "chunk folder a file: exit $code: $(cat bad.err)"
[ "$(cat kept.json)" = keep ] || fail "a failed run changed its output"

# 2. A damaged chunk is planned again, with a note on stderr.
"$ird" tables -w "$world" -m 2000 --chunk-proxies 500 --threads 1 -o ref.json 2>/dev/null
mkdir damaged.json.chunks
printf 'PK\003\004 cut short' > damaged.json.chunks/chunk-0-500.npz
mpirun -np 2 "$ird" tables -w "$world" -m 2000 --chunk-proxies 500 --threads 1 -o damaged.json 2>damaged.err
cmp ref.json damaged.json || fail "tables after a damaged chunk differ"
grep -q "chunk-0-500.npz is not a chunk of these tables" damaged.err || fail "no note of the damaged chunk: $(cat damaged.err)"

# 3. Killed midway (kill -9 once a few chunks are on disk), then run again: it reuses them.
"$ird" tables -w "$world" -m 40000 --chunk-proxies 500 --threads 1 -o full.json 2>/dev/null
killed=0
for attempt in 1 2 3; do
  rm -rf resumed.json resumed.json.chunks
  mpirun -np 2 "$ird" tables -w "$world" -m 40000 --chunk-proxies 500 --threads 1 -o resumed.json 2>/dev/null &
  pid=$!
  for _ in $(seq 1 400); do
    [ "$(ls resumed.json.chunks 2>/dev/null | grep -c '^chunk-')" -ge 4 ] && break
    sleep 0.05
  done
  kill -9 $pid 2>/dev/null || true
  pkill -9 -P $pid 2>/dev/null || true
  wait $pid 2>/dev/null || true
  sleep 0.5
  if [ ! -e resumed.json ] && [ "$(ls resumed.json.chunks 2>/dev/null | grep -c '^chunk-')" -ge 1 ]; then killed=1; break; fi
done
[ "$killed" -eq 1 ] || fail "could not kill a run midway in 3 attempts"
before=$(ls resumed.json.chunks | grep -c '^chunk-')
mpirun -np 2 "$ird" tables -w "$world" -m 40000 --chunk-proxies 500 --threads 1 -o resumed.json 2>resumed.err
cmp full.json resumed.json || fail "the resumed run wrote other tables"
grep -q "reused" resumed.err || fail "the resumed run did not say it reused chunks: $(cat resumed.err)"
echo "tables: identical for 1, 2, 3 ranks and chunk sizes 400, 7; resumed with $before chunks on disk"

# 4. A small features study: the CSVs and the report are the same for 1 and 2 ranks.
python3 - "$src" <<'PY'
import json, sys
src = sys.argv[1]
c = json.load(open(src + "/examples/studies/features.json"))
c.update(training=src + "/examples/grid/train5.json", designers=2, proxies=500, test_count=4,
         features_per_environment=[2, 3])
json.dump(c, open("study.json", "w"))
PY
"$ird" study -c study.json --out-dir s1 --threads 1 --quiet >/dev/null 2>s1.err
mpirun -np 2 "$ird" study -c study.json --out-dir s2 --threads 1 --quiet >/dev/null 2>s2.err
mpirun -np 3 --oversubscribe "$ird" study -c study.json --out-dir s3 --threads 1 --quiet >/dev/null 2>s3.err
compared=0
for f in s1/study-*.csv s1/report.md; do
  cmp "$f" "s2/${f#s1/}" || fail "2 ranks: ${f#s1/} differs"
  cmp "$f" "s3/${f#s1/}" || fail "3 ranks: ${f#s1/} differs"
  compared=$((compared + 1))
done
[ "$compared" -ge 2 ] || fail "no study files compared"
grep -q "on 2 ranks" s2.err || fail "2 ranks: no rank count in the study's summary: $(cat s2.err)"
echo "study: $compared files identical for 1, 2 and 3 ranks"
# An --out-dir the ranks do not share (faked: rank 1 is given another folder): rank 0 does not
# find rank 1's cells and says what --out-dir must be, exit 2.
set +e
timeout 300 mpirun -np 1 "$ird" study -c study.json --out-dir ns0 --threads 1 --quiet : \
  -np 1 "$ird" study -c study.json --out-dir ns1 --threads 1 --quiet >/dev/null 2>ns.err
code=$?
set -e
[ "$code" -eq 2 ] && grep -q "out-dir must be on a file system every rank sees" ns.err ||
  fail "study with an unshared --out-dir: exit $code: $(cat ns.err)"
[ ! -e ns0/report.md ] || fail "study with an unshared --out-dir wrote a report"
echo "study: an --out-dir the ranks do not share is refused"

# 5. The demo: the same results (but for its timings) and figures for 1, 2 and 3 ranks.
"$ird" demo --out-dir d1 -n 12 --designers 3 --threads 1 >d1.out 2>/dev/null
mpirun -np 2 "$ird" demo --out-dir d2 -n 12 --designers 3 --threads 1 >d2.out 2>/dev/null
mpirun -np 3 --oversubscribe "$ird" demo --out-dir d3 -n 12 --designers 3 --threads 1 >d3.out 2>/dev/null
untimed() { python3 -c '
import json, sys
def strip(x):
    if isinstance(x, dict): return {k: strip(v) for k, v in x.items() if k != "wall_seconds"}
    if isinstance(x, list): return [strip(v) for v in x]
    return x
print(json.dumps(strip(json.load(open(sys.argv[1]))), sort_keys=True))' "$1"; }
for d in d2 d3; do
  [ "$(untimed d1/results.json)" = "$(untimed $d/results.json)" ] || fail "$d: demo results differ"
  cmp d1/regret.svg $d/regret.svg || fail "$d: regret.svg differs"
  cmp d1/posterior.svg $d/posterior.svg || fail "$d: posterior.svg differs"
done
grep -q "2 ranks" d2.out || fail "demo: no rank count on stdout: $(head -2 d2.out)"
[ "$(grep -c '^ird demo' d3.out)" -eq 1 ] || fail "demo: rank 0 alone should print"
echo "demo: results and figures identical for 1, 2 and 3 ranks"

# 6. One rank fails (rank 1 is given a damaged world: mpirun's colon form runs two commands as
# one job): every rank stops (MPI_Abort, no rank left waiting in a gather), exit 2, the error
# names the file, and the output already there is kept.
printf '{"format":' > bad-world.json
echo keep > aborted.json
set +e
timeout 120 mpirun -np 1 "$ird" tables -w "$world" -m 3000 --threads 1 -o aborted.json : \
  -np 1 "$ird" tables -w bad-world.json -m 3000 --threads 1 -o aborted.json >/dev/null 2>aborted.err
code=$?
set -e
[ "$code" -eq 2 ] || fail "one failing rank: exit $code (124: a rank was left waiting): $(cat aborted.err)"
grep -q "bad-world.json: malformed JSON" aborted.err || fail "one failing rank: the error does not name the file: $(cat aborted.err)"
[ "$(cat aborted.json)" = keep ] || fail "one failing rank: the output was changed"
echo "a failing rank stops the run: exit 2, file named, output kept"
