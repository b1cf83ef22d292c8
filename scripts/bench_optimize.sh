#!/usr/bin/env bash
# Benchmark of `headway optimize` on the pose-graph benchmarks with a published SE-Sync optimum:
# final objective over f* and wall time per file, with isotropic weights (the objective SE-Sync
# solves) and with the files' full information matrices. Measures only.
#   scripts/bench_optimize.sh [DATA]      (default: HEADWAY_DATA or ../shared/data)
set -euo pipefail
cd "$(dirname "$0")/.."
DATA=${1:-${HEADWAY_DATA:-../shared/data}}
H=${HEADWAY:-build/apps/headway}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
printf "%-16s %10s %9s %8s %9s %8s\n" file "f*" iso/f* iso_s full/f* full_s
grep -v '^#' "$DATA/g2o/sesync_fstar.tsv" | tail -n +2 | while IFS=$'\t' read -r _ file _ _ _ _ _ fstar _; do
  [ -f "$DATA/g2o/$file" ] || continue
  row="$file $fstar"
  for weights in isotropic full; do
    # A file whose information matrices are not positive semi-definite (cubicle) is refused
    # with full weights.
    if ! /usr/bin/time -f "%e" -o "$OUT/t" "$H" optimize "$DATA/g2o/$file" --out "$OUT/$weights" \
      --weights "$weights" -q 2>"$OUT/err"; then
      row="$row refused -"
      continue
    fi
    f=$(awk '$1 == "final_sesync_objective:" { print $2 }' "$OUT/$weights/optimize_summary.txt")
    row="$row $(awk -v f="$f" -v s="$fstar" 'BEGIN { printf "%.5f", f / s }') $(cat "$OUT/t")"
  done
  printf "%-16s %10s %9s %8s %9s %8s\n" $row
done
