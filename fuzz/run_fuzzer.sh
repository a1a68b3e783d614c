#!/usr/bin/env bash
# Runs one libFuzzer harness for a bounded time from its seeds (the ctest of each harness; docs/style.md,
# "Fuzzing"). Usage: run_fuzzer.sh FUZZER SEED_DIR WORK_DIR SECONDS MAX_LEN [libFuzzer flags...]
# WORK_DIR/corpus starts empty every run (the inputs found are kept there until the next run); a crash,
# leak, timeout or out-of-memory input is written to WORK_DIR/crashes/ and fails the test.
set -euo pipefail
fuzzer=$1 seeds=$2 work=$3 seconds=$4 max_len=$5
shift 5
rm -rf "$work/corpus"
mkdir -p "$work/corpus" "$work/crashes"
exec "$fuzzer" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$work/crashes/" "$@" "$work/corpus" "$seeds"
