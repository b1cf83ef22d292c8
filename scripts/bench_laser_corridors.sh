#!/usr/bin/env bash
# Laser SLAM in the simulated floor plans where it is hardest (`simulate --floor-plan`): a 160 m
# corridor with sparse niches driven there and back three times, a ring of four 60 m corridors
# driven twice, and a corridor splitting into two identical branches. Scans ray-cast along the
# path with exact truth; `grid --noisy-odometry SEED`; ATE and the relation metric (mean and
# maximum over consecutive pairs and as many random pairs up to 10 m) against that truth, with
# and without loop closure. Measures only.
#   scripts/bench_laser_corridors.sh [LAYOUT ...]   (default: corridor ring branches; SEEDS="1 2 3";
#                                                    extra grid flags in GRID_FLAGS)
set -euo pipefail
cd "$(dirname "$0")/.."
H=${HEADWAY:-build/apps/headway}
SEEDS=${SEEDS:-"1 2 3"}
GRID_FLAGS=${GRID_FLAGS:-}
OUT=${BENCH_OUT:-$(mktemp -d)}
mkdir -p "$OUT"
[ -n "${BENCH_OUT:-}" ] || trap 'rm -rf "$OUT"' EXIT
layouts=("$@")
[ ${#layouts[@]} -gt 0 ] || layouts=(corridor ring branches)
printf 'grid:\n  slam:\n    loop_closure: false\n' >"$OUT/front_end_only.yaml"

echo "| layout | seed | loops | ATE m | relations mean m | mean deg | max m | scans/s | loops kept / gated / on edge |"
echo "|---|---|---|---|---|---|---|---|---|"
for layout in "${layouts[@]}"; do
  sim="$OUT/$layout"
  "$H" simulate --floor-plan "$layout" --out "$sim" -q
  "$H" evaluate --gt "$sim/truth.txt" --make-relations "$sim/rel.txt" >/dev/null
  for seed in $SEEDS; do
    for mode in on off; do
      d="$OUT/$layout-$seed-$mode"
      extra=""
      [ "$mode" = off ] && extra="--config $OUT/front_end_only.yaml"
      # shellcheck disable=SC2086
      "$H" grid "$sim/laser.log" --out "$d" --noisy-odometry "$seed" -q $extra $GRID_FLAGS
      "$H" evaluate --gt "$sim/truth.txt" --est "$d/laser_trajectory.txt" --relations "$sim/rel.txt" \
        >"$d/eval.txt"
      awk -v lay="$layout" -v seed="$seed" -v mode="$mode" -v summary="$d/grid_summary.txt" '
        $1 == "absolute_translational_error.rmse" { ate = $2 }
        $1 == "relations.translational_error" { t = $2 }
        $1 == "relations.rotational_error" { r = $2 }
        $1 == "relations.max_translational_error" { mt = $2 }
        END {
          while ((getline line < summary) > 0) { split(line, f, ": "); s[f[1]] = f[2] }
          printf "| %s | %s | %s | %.3f | %.3f | %.2f | %.3f | %s | %s / %s / %s |\n", lay, seed, mode,
            ate, t, r, mt, s["scans_per_second"], s["loops"], s["loops_gated"], s["loops_on_edge"]
        }' "$d/eval.txt"
    done
  done
done
