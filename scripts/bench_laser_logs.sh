#!/usr/bin/env bash
# Laser SLAM on every corrected CARMEN log from seeded noisy odometry (`grid --noisy-odometry S`,
# several seeds), scored with the relation metric against relations made from the log's own
# reference poses (consecutive scans and as many random pairs up to 10 m): the mean translational
# and rotational error and the maximum translational error (a gross failure shows there first).
# Also scans per second and, where the log's stamps are real, the multiple of real time, and how
# the front end carried the scans (matched / degenerate / odometry). Measures only.
# With JUDGE=1 it also asks scripts/laser_worst_relations.py (python3-numpy, python3-scipy) which
# of the relations over 0.3 m the scans themselves put down to the reference, and adds the
# maximum error over the rest.
#   scripts/bench_laser_logs.sh [LOG ...]   (default: every *-corrected.log.gz; SEEDS="1 2 3";
#                                            DATA from HEADWAY_DATA or ../shared/data; extra grid
#                                            flags in GRID_FLAGS; JUDGE=1)
set -euo pipefail
cd "$(dirname "$0")/.."
DATA=${HEADWAY_DATA:-../shared/data}
H=${HEADWAY:-build/apps/headway}
SEEDS=${SEEDS:-"1 2 3"}
GRID_FLAGS=${GRID_FLAGS:-}
JUDGE=${JUDGE:-0}
OUT=${BENCH_OUT:-$(mktemp -d)}
mkdir -p "$OUT"
[ -n "${BENCH_OUT:-}" ] || trap 'rm -rf "$OUT"' EXIT
logs=("$@")
if [ ${#logs[@]} -eq 0 ]; then
  for f in "$DATA"/laser/*-corrected.log.gz; do
    b=$(basename "$f")
    logs+=("${b%-corrected.log.gz}")
  done
fi

echo "| log | seed | mean m | mean deg | max m | max deg | scans/s | x real time | matched / degenerate / odometry | loops | max m not the reference's |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for log in "${logs[@]}"; do
  file="$DATA/laser/$log-corrected.log.gz"
  [ -f "$file" ] || { echo "bench_laser_logs: no $file" >&2; continue; }
  for seed in $SEEDS; do
    d="$OUT/$log-$seed"
    # shellcheck disable=SC2086
    "$H" grid "$file" --out "$d" --noisy-odometry "$seed" -q $GRID_FLAGS
    [ -f "$OUT/$log-rel.txt" ] ||
      "$H" evaluate --gt "$d/log_poses.txt" --make-relations "$OUT/$log-rel.txt" >/dev/null
    "$H" evaluate --relations "$OUT/$log-rel.txt" --est "$d/laser_trajectory.txt" >"$d/eval.txt"
    judged="-"
    if [ "$JUDGE" = 1 ]; then
      /usr/bin/python3 scripts/laser_worst_relations.py "$file" "$OUT/$log-rel.txt" \
        "$d/log_poses.txt" "$d/laser_trajectory.txt" >"$d/judge.txt"
      judged=$(awk '/^summary:/ { print $NF == "m" ? $(NF - 1) : $NF }' "$d/judge.txt")
    fi
    awk -v lg="$log" -v seed="$seed" -v summary="$d/grid_summary.txt" -v poses="$d/log_poses.txt" -v judged="$judged" '
      $1 == "relations.translational_error" { t = $2 }
      $1 == "relations.rotational_error" { r = $2 }
      $1 == "relations.max_translational_error" { mt = $2 }
      $1 == "relations.max_rotational_error" { mr = $2 }
      END {
        while ((getline line < summary) > 0) {
          split(line, f, ": ")
          s[f[1]] = f[2]
        }
        first = ""; real = 1
        while ((getline line < poses) > 0) {
          if (line ~ /^#/) continue
          split(line, f, " ")
          if (first == "") first = f[1]
          else if (f[1] <= last) real = 0
          last = f[1]
        }
        if (s["stamps_renumbered"] == "yes") real = 0
        span = last - first
        rt = (real && span > 0 && s["seconds_total"] > 0) ? sprintf("%.0f", span / s["seconds_total"]) : "-"
        printf "| %s | %s | %.3f | %.2f | %.3f | %.2f | %s | %s | %s / %s / %s | %s | %s |\n", lg, seed, t, r, mt, mr,
          s["scans_per_second"], rt, s["scans_matched"], s["scans_degenerate"], s["scans_odometry"], s["loops"], judged
      }' "$d/eval.txt"
  done
done
