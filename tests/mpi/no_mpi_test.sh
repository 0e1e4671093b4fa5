#!/usr/bin/env bash
# An ird built without MPI that mpirun starts as 2 processes refuses to run (exit 2, naming why)
# instead of letting both write the same outputs; run as one process it works as always.
#   no_mpi_test.sh <ird> <source dir>
set -euo pipefail
ird=$(realpath "$1")
src=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader
set +e
mpirun -np 2 "$ird" tables -w "$src/examples/grid/train5.json" -m 100 -o t.json 2>err.txt
code=$?
set -e
[ "$code" -eq 2 ] || { echo "FAIL: expected exit 2 under mpirun without MPI, got $code: $(cat err.txt)"; exit 1; }
grep -q "built without MPI" err.txt || { echo "FAIL: no reason given: $(cat err.txt)"; exit 1; }
[ ! -e t.json ] || { echo "FAIL: an output was written"; exit 1; }
"$ird" tables -w "$src/examples/grid/train5.json" -m 100 -o t.json 2>/dev/null
[ -s t.json ] || { echo "FAIL: one process wrote no tables"; exit 1; }
echo "refused under mpirun without MPI (exit 2); one process works"
