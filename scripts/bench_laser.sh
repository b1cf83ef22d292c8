#!/usr/bin/env bash
# Benchmark of laser SLAM (`headway grid`) on the corrected CARMEN logs, from seeded noisy
# odometry (`--noisy-odometry 1`), scored with the relation metric (consecutive scans and as many
# random pairs up to 10 m):
# - real: the log's scans against relations made from its own reference poses;
# - truth: scans ray-cast in the log's own map (its grid at the reference poses, 0.025 m) along
#   the reference path (`simulate --laser-map`), against relations made from that exact truth.
# Each also split by the pairs' distance. Prints a markdown table; measures only.
#   scripts/bench_laser.sh [LOG ...]   (default: intel aces csail freiburg-079; DATA from
#                                       HEADWAY_DATA or ../shared/data)
set -euo pipefail
cd "$(dirname "$0")/.."
DATA=${HEADWAY_DATA:-../shared/data}
H=${HEADWAY:-build/apps/headway}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
logs=("$@")
[ ${#logs[@]} -gt 0 ] || logs=(intel aces csail freiburg-079)

# error REL EST: "translation_m rotation_deg" of EST against the relations in REL
error() {
  "$H" evaluate --relations "$1" --est "$2" |
    awk '$1 == "relations.translational_error" { t = $2 } $1 == "relations.rotational_error" { r = $2 }
         END { printf "%.3f %.2f", t, r }'
}

# split DIR: the relations error of DIR/laser_trajectory.txt, all and by distance
split() {
  local d=$1 n
  n=$(grep -vc '^#' "$d/log_poses.txt")
  # make-relations writes the n - 1 consecutive pairs first, then the random ones.
  grep -v '^#' "$d/rel.txt" | awk -v d="$d" -v c=$((n - 1)) '{
      if (NR <= c) { print > (d "/rel_consecutive.txt"); next }
      m = sqrt($3 * $3 + $4 * $4)
      f = m < 2 ? "rel_0_2.txt" : (m < 5 ? "rel_2_5.txt" : "rel_5_10.txt")
      print > (d "/" f) }'
  local row
  row="$(error "$d/rel.txt" "$d/laser_trajectory.txt" | awk '{ printf "%s m / %s°", $1, $2 }')"
  row="$row | $(error "$d/rel_consecutive.txt" "$d/laser_trajectory.txt" |
    awk '{ printf "%.1f cm / %s°", 100 * $1, $2 }')"
  for f in rel_0_2 rel_2_5 rel_5_10; do
    if [ -s "$d/$f.txt" ]; then
      row="$row | $(error "$d/$f.txt" "$d/laser_trajectory.txt" | awk '{ printf "%.1f cm", 100 * $1 }')"
    else
      row="$row | -"
    fi
  done
  echo "$row"
}

echo "| log | data | relations error | consecutive | random 0-2 m | 2-5 m | 5-10 m | scans/s | peak MB |"
echo "|---|---|---|---|---|---|---|---|---|"
for log in "${logs[@]}"; do
  file="$DATA/laser/$log-corrected.log.gz"
  [ -f "$file" ] || { echo "bench_laser: no $file" >&2; continue; }
  d="$OUT/$log"
  /usr/bin/time -f "%M" -o "$OUT/mem" "$H" grid "$file" --out "$d/real" --noisy-odometry 1 -q
  "$H" evaluate --gt "$d/real/log_poses.txt" --make-relations "$d/real/rel.txt" >/dev/null
  rate=$(awk '$1 == "scans_per_second:" { print $2 }' "$d/real/grid_summary.txt")
  echo "| $log | real | $(split "$d/real") | $rate | $(($(cat "$OUT/mem") / 1024)) |"

  "$H" grid "$file" --out "$d/map" --log-poses --resolution 0.025 -q
  "$H" simulate --laser-map "$d/map/grid.yaml" --poses "$d/map/log_poses.txt" --out "$d/sim.log" -q
  /usr/bin/time -f "%M" -o "$OUT/mem" "$H" grid "$d/sim.log" --out "$d/truth" --noisy-odometry 1 -q
  "$H" evaluate --gt "$d/truth/log_poses.txt" --make-relations "$d/truth/rel.txt" >/dev/null
  rate=$(awk '$1 == "scans_per_second:" { print $2 }' "$d/truth/grid_summary.txt")
  echo "| $log | truth | $(split "$d/truth") | $rate | $(($(cat "$OUT/mem") / 1024)) |"
done
