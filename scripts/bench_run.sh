#!/usr/bin/env bash
# `headway run` on each sequence: its wall time against the recording's duration (first to last
# colour stamp), the frames per second of each stage (report.json), keyframes / frames, and, with
# ground truth, the ATE of the odometry alone and after loop closure and the RPE per frame.
# Measures only; never fails on a figure.
#   scripts/bench_run.sh SEQ...   (workspaces under BENCH_OUT, default a temporary folder;
#                                  extra run flags in RUN_FLAGS)
set -euo pipefail
cd "$(dirname "$0")/.."
H=${HEADWAY:-build/apps/headway}
RUN_FLAGS=${RUN_FLAGS:-}
OUT=${BENCH_OUT:-$(mktemp -d)}
mkdir -p "$OUT"
[ -n "${BENCH_OUT:-}" ] || trap 'rm -rf "$OUT"' EXIT
[ $# -gt 0 ] || { echo "usage: scripts/bench_run.sh SEQ..." >&2; exit 2; }

echo "| sequence | frames | keyframes | ATE odometry | ATE loops | RPE per frame | extract / match / odometry / loopclose / octree frames/s | run | recording | x real time |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for seq in "$@"; do
  ws="$OUT/$(basename "$seq")"
  rm -rf "$ws"
  start=$(date +%s.%N)
  # shellcheck disable=SC2086
  "$H" run "$seq" --out "$ws" -q $RUN_FLAGS
  wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
  frames=$(grep -vc '^#' "$ws/odometry.txt")
  keyframes=$(grep -vc '^#' "$ws/keyframes.txt")
  span=$(awk '!/^#/ { if (first == "") first = $1; last = $1 } END { printf "%.2f", last - first }' "$seq/rgb.txt")
  rates=$(jq -r --argjson n "$frames" '
    def r(x): ([.stages[] | select(.name == x and .seconds > 0) | $n / .seconds | round | tostring]
               | first) // "-";
    "\(r("extract")) / \(r("match")) / \(r("odometry")) / \(r("loopclose")) / \(r("octree"))"
  ' "$ws/report.json")
  ate_odo="-"; ate_loop="-"; rpe="-"
  if [ -f "$seq/groundtruth.txt" ]; then
    ate_odo=$("$H" evaluate --gt "$seq/groundtruth.txt" --est "$ws/odometry.txt" 2>/dev/null |
      awk '/^absolute_translational_error.rmse/ { printf "%.2f cm", 100 * $2 }')
    ate_loop=$("$H" evaluate --gt "$seq/groundtruth.txt" --est "$ws/trajectory.txt" 2>/dev/null |
      awk '/^absolute_translational_error.rmse/ { printf "%.2f cm", 100 * $2 }')
    rpe=$("$H" evaluate --gt "$seq/groundtruth.txt" --est "$ws/trajectory.txt" --delta 1 \
      --delta-unit frames 2>/dev/null | awk '/^translational_error.rmse/ { t = $2 } /^rotational_error.rmse/ { r = $2 }
      END { printf "%.2f cm, %.3f°", 100 * t, r }')
  fi
  x=$(awk -v w="$wall" -v s="$span" 'BEGIN { printf "%.2f", s / w }')
  echo "| $(basename "$seq") | $frames | $keyframes | $ate_odo | $ate_loop | $rpe | $rates | $wall s | $span s | $x |"
done
