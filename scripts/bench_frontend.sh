#!/usr/bin/env bash
# Benchmark of the visual front end on a sequence: wall time, frames per second and peak memory
# of extract, match and odometry, each and together (GNU time), and the accuracy of the result
# when the sequence has ground truth. Measures only; never fails on a figure.
#   scripts/bench_frontend.sh SEQ [WS]
set -euo pipefail
cd "$(dirname "$0")/.."
SEQ=${1:?usage: scripts/bench_frontend.sh SEQ [WS]}
WS=${2:-bench/frontend}
H=${HEADWAY:-build/apps/headway}
mkdir -p "$WS"
frames=$(grep -vc '^#' "$SEQ/rgb.txt")
total=0
for stage in extract match odometry; do
  if [ "$stage" = extract ]; then args=("$SEQ" --out "$WS"); else args=("$WS"); fi
  /usr/bin/time -f "%e %M" -o "$WS/$stage.time" "$H" "$stage" "${args[@]}" -q
  read -r secs kb <"$WS/$stage.time"
  total=$(awk -v a="$total" -v b="$secs" 'BEGIN { print a + b }')
  awk -v s="$stage" -v t="$secs" -v m="$kb" -v n="$frames" \
    'BEGIN { printf "%-9s %7.2f s %8.1f frames/s %7.1f MB peak\n", s, t, n / t, m / 1024 }'
done
awk -v t="$total" -v n="$frames" 'BEGIN { printf "together  %7.2f s %8.1f frames/s\n", t, n / t }'
if [ -f "$SEQ/groundtruth.txt" ]; then
  "$H" evaluate --gt "$SEQ/groundtruth.txt" --est "$WS/odometry.txt" --delta 1 --delta-unit frames |
    grep -E "^absolute_translational_error.rmse|^translational_error.rmse|^rotational_error.rmse"
fi
