#!/bin/sh
# Runs the benchmark table of docs/performance.md and prints the JSON lines (one per configuration).
#   bench/run_table.sh [path/to/wsr-or-wsr-bench] [reps] > table.jsonl
#   python3 bench/format_table.py table.jsonl
# Timing is only meaningful on an otherwise idle machine; p10 is the figure to compare.
set -e
BIN=${1:-build/tools/wsr/wsr}
REPS=${2:-200}
run() { "$BIN" bench "$@"; }
# Growth with packets (3D 360×180), one and two threads.
run --mode 3d --grid 360x180 --packets 220,440,880,1760,3520 --threads 1,2 --reps "$REPS" --baseline-reps 1
# Growth with the grid (880 packets).
run --mode 3d --grid 180x90,360x180,540x270,720x360 --packets 880 --threads 1,2 --reps "$REPS" --baseline-reps 1
# Planar (2D).
run --mode 2d --grid 360x180 --packets 880,3520 --threads 1,2 --reps "$REPS" --baseline-reps 3
# Multi-subcarrier: 30 channels, sum and product.
run --mode 3d --grid 360x180 --packets 880 --subcarriers 30 --combine sum --threads 1,2 --reps 20 --baseline-reps 1
run --mode 3d --grid 360x180 --packets 880 --subcarriers 30 --combine product --threads 2 --reps 20 --no-baseline
run --mode 3d --grid 360x180 --packets 880 --subcarriers 10 --combine sum --threads 1 --reps 50 --no-baseline
# Incremental: last packet → finished profile (block of 64 packets; 880 = 13·64 + 48 pending).
run --mode 3d --grid 360x180 --packets 880 --threads 1,2 --reps 50 --incremental --no-baseline
run --mode 3d --grid 360x180 --packets 880 --threads 1 --reps 50 --incremental --block-packets 16 --no-baseline
# Kernels: portable and AVX2 against AVX-512 (when this CPU has them).
for isa in portable avx2; do
  run --mode 3d --grid 360x180 --packets 880 --threads 1 --reps 50 --isa "$isa" --no-baseline || true
done
# The main configuration last, with 3 baseline repetitions.
run --mode 3d --grid 360x180 --packets 880 --threads 1,2 --reps "$REPS" --baseline-reps 3
