#!/usr/bin/env bash
# Benchmark of `headway simulate`: frames per second on this machine's cores for a preset
# (default roadway, ~6 600 frames), peak memory, output size, and ORB keypoints per frame.
#   scripts/bench_simulate.sh [PRESET] [OUT]
set -euo pipefail
cd "$(dirname "$0")/.."
PRESET=${1:-roadway}
OUT=${2:-bench/sim_$PRESET}
BUILD=${BUILD:-build}
mkdir -p "$(dirname "$OUT")"
/usr/bin/time -v "$BUILD/apps/headway" simulate --preset "$PRESET" --out "$OUT" 2>"$OUT.time"
grep -E "Maximum resident|Elapsed" "$OUT.time"
du -sh "$OUT"
"$BUILD/tests/bench/headway_bench_orb" "$OUT" 5
