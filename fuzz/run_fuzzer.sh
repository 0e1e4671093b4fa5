#!/usr/bin/env bash
# Runs one libFuzzer harness for a bounded time (docs/robustness.md).
# Usage: run_fuzzer.sh FUZZER CORPUS_ROOT ARTIFACTS SECONDS [extra libFuzzer flags...]
# The corpus is CORPUS_ROOT/<name> (seeded by seed_corpus.sh; new inputs are added there), a
# finding is written to ARTIFACTS/<name>-... and fails the run (non-zero exit).
set -euo pipefail
fuzzer="$1"; corpus_root="$2"; artifacts="$3"; seconds="$4"; shift 4
name="$(basename "$fuzzer")"; name="${name#fuzz_}"
mkdir -p "$corpus_root/$name" "$artifacts"
dict="$(dirname "$0")/json.dict"
# -rss_limit_mb: a finding past 2 GiB (with sanitizer overhead); -timeout: a finding past 10 s for
# one input; -max_len: 64 KiB, room for a world of a few environments.
exec "$fuzzer" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -max_len=65536 \
  -dict="$dict" -artifact_prefix="$artifacts/$name-" -print_final_stats=1 "$@" "$corpus_root/$name"
