# grid end to end: two real laser logs mapped with their own poses and by laser SLAM from seeded
# noisy odometry, scored against relations from the reference (regression bounds), bad input.
source "$(dirname "$0")/common.sh"
require_data laser/intel-corrected.log.gz
require_data laser/aces-corrected.log.gz
L=$DATA/laser

# slam LOG NAME MAX_TRANS_M MAX_ROT_DEG (LOG in the shared data, or a path)
slam() {
  local log="$L/$1"
  [ -e "$log" ] || log=$1
  "$HEADWAY" grid "$log" --out "$WORK/$2" --noisy-odometry 1 -q
  for f in grid.pgm grid.yaml laser_trajectory.txt laser_graph.g2o log_poses.txt grid_summary.txt; do
    [ -s "$WORK/$2/$f" ] || fail "$2: grid left no $f"
  done
  "$HEADWAY" evaluate --gt "$WORK/$2/log_poses.txt" --make-relations "$WORK/$2/rel.txt" >/dev/null
  "$HEADWAY" evaluate --relations "$WORK/$2/rel.txt" --est "$WORK/$2/laser_trajectory.txt" \
    >"$WORK/$2/eval.txt"
  local t r
  t=$(awk '$1 == "relations.translational_error" { print $2 }' "$WORK/$2/eval.txt")
  r=$(awk '$1 == "relations.rotational_error" { print $2 }' "$WORK/$2/eval.txt")
  echo "$2: laser SLAM relations error $t m, $r deg ($(grep '^loops:' "$WORK/$2/grid_summary.txt"))"
  metric "$2_slam.relations_trans_m" "$t"
  metric "$2_slam.relations_rot_deg" "$r"
  awk -v t="$t" -v r="$r" -v mt="$3" -v mr="$4" 'BEGIN { exit !(t < mt && r < mr) }' ||
    fail "$2: relations error $t m / $r deg above $3 m / $4 deg"
}
# Measured 0.054 m / 0.57 deg and 0.052 m / 0.36 deg; odometry alone is metres off.
slam intel-corrected.log.gz intel 0.075 0.8
slam aces-corrected.log.gz aces 0.075 0.5
# Rooms and corridors with clutter, not a featureless corridor: front_end.fuse: auto keeps the
# plain front end (24 % and 31 % of their scans degenerate by their own geometry).
for log in intel aces; do
  grep -q '^front_end_fused: no' "$WORK/$log/grid_summary.txt" ||
    fail "$log: front_end.fuse: auto fused the matches of a building log"
done

# Scans ray-cast in aces's own map along its reference poses, where the truth is exact: the
# issue's aim of 0.03 m / 0.5 deg holds (measured 0.017 m / 0.11 deg).
"$HEADWAY" grid "$L/aces-corrected.log.gz" --out "$WORK/aces_map" --log-poses --resolution 0.025 -q
"$HEADWAY" simulate --laser-map "$WORK/aces_map/grid.yaml" --poses "$WORK/aces_map/log_poses.txt" \
  --out "$WORK/aces_sim.log" -q
slam "$WORK/aces_sim.log" aces_sim 0.03 0.5
# A simulated 80 m corridor with smooth walls and sparse niches, driven there and back twice, from
# seeded noisy odometry, scored against exact truth. Along the corridor only the niches and the
# dead ends fix the position; the plain front end slides back at every scan (ATE 16.5 m, worst
# relation 26 m). Its scans pin the corridor's length by less than one return's worth (89 % of
# them), so front_end.fuse: auto (the default) fuses the matches with the odometry.
# The benchmark's odometry is 5 % long; the refinement's odometry calibration, with the odometry's
# noise estimated from the log, takes it out (docs/maps.md), and the refinement's pairs match only
# the returns the other scan could have seen (refine.visible_only): measured 0.024 m ATE and
# 0.12 m worst relation (seeds 2 and 3: 0.040 / 0.054 m and 0.24 / 0.11 m), under the issue's
# 0.1 m and 0.3 m; with every return matched 0.048 m and 0.17 m (seeds 2 and 3: 0.067 / 0.083 m,
# 0.26 / 0.16 m). Before 2026-12-24 evening it measured 0.12 m and 0.47 m: the refinement's pairs
# then shrank the corridor by some 3 %, cancelling the odometry's error, and mapped it
# 0.59-0.71 m off from odometry of the right scale. A gross failure is above 2 m.
corridor_slam() { # NAME CONFIG
  "$HEADWAY" grid "$WORK/corridor/laser.log" --out "$WORK/$1" --noisy-odometry 1 -q --config "$2"
  grep -q '^front_end_fused: yes' "$WORK/$1/grid_summary.txt" ||
    fail "$1: front_end.fuse: auto did not fuse in a featureless corridor"
  "$HEADWAY" evaluate --gt "$WORK/corridor/truth.txt" --est "$WORK/$1/laser_trajectory.txt" \
    --relations "$WORK/corridor/rel.txt" >"$WORK/$1_eval.txt"
  ate=$(awk '$1 == "absolute_translational_error.rmse" { print $2 }' "$WORK/$1_eval.txt")
  worst=$(awk '$1 == "relations.max_translational_error" { print $2 }' "$WORK/$1_eval.txt")
  echo "$1: ATE $ate m, worst relation $worst m ($(grep '^scans_degenerate:' "$WORK/$1/grid_summary.txt"))"
  metric "$1.ate_m" "$ate"
  metric "$1.max_relation_m" "$worst"
  awk -v w="$worst" 'BEGIN { exit !(w < 2.0) }' || fail "$1: worst relation $worst m (gross failure)"
  grep -q '^scans_degenerate: [1-9]' "$WORK/$1/grid_summary.txt" ||
    fail "$1: no scan was found degenerate"
}
printf 'floor_plan:\n  length: 80\n  passes: 2\n' >"$WORK/corridor.yaml"
"$HEADWAY" simulate --floor-plan corridor --config "$WORK/corridor.yaml" --out "$WORK/corridor" -q
for f in map.yaml map.pgm truth.txt laser.log; do
  [ -s "$WORK/corridor/$f" ] || fail "simulate --floor-plan left no $f"
done
"$HEADWAY" evaluate --gt "$WORK/corridor/truth.txt" --make-relations "$WORK/corridor/rel.txt" >/dev/null
printf 'grid:\n  odometry_noise:\n    scale_error: 0.05\n' >"$WORK/corridor_defaults.yaml"  # the default
corridor_slam corridor_slam "$WORK/corridor_defaults.yaml"
# The same from odometry of the right scale (its white noise and 1.5 deg/m heading drift kept):
# the refinement must not shrink the corridor. Measured 0.036 m ATE, 0.23 m worst relation (seeds
# 2 and 3: 0.032 / 0.052 m, 0.12 / 0.15 m); 0.71 m and 1.10 m before 2026-12-24 evening.
printf 'grid:\n  odometry_noise:\n    scale_error: 0\n' >"$WORK/corridor_unbiased.yaml"
corridor_slam corridor_unbiased_slam "$WORK/corridor_unbiased.yaml"
expect_exit 2 "floor-plan" "$HEADWAY" simulate --floor-plan maze --out "$WORK/maze"

# freiburg-campus, a large outdoor loop: the defaults fail grossly on it (15 m mean relation,
# 145 m worst, seed 1: the loop windows stop at 4 m after 630 m of drift). The shipped outdoor
# preset closes it without a gross failure: measured 0.083 m mean, 1.40 m worst (seeds 2 and 3:
# 0.099 / 0.110 m, 1.95 / 1.87 m; the baseline's tolerances cover them). The issue's aim, 0.3 m
# worst, is not met; a gross failure is above 3 m.
if [ -e "$L/freiburg-campus-corrected.log.gz" ]; then
  "$HEADWAY" grid "$L/freiburg-campus-corrected.log.gz" --out "$WORK/campus" --noisy-odometry 1 \
    --config "$SOURCE_DIR/configs/laser-outdoor-loops.yaml" -q
  "$HEADWAY" evaluate --gt "$WORK/campus/log_poses.txt" --make-relations "$WORK/campus/rel.txt" \
    >/dev/null
  "$HEADWAY" evaluate --relations "$WORK/campus/rel.txt" --est "$WORK/campus/laser_trajectory.txt" \
    >"$WORK/campus/eval.txt"
  mean=$(awk '$1 == "relations.translational_error" { print $2 }' "$WORK/campus/eval.txt")
  worst=$(awk '$1 == "relations.max_translational_error" { print $2 }' "$WORK/campus/eval.txt")
  echo "campus, outdoor preset: relations $mean m mean, $worst m worst"
  metric campus_outdoor.relations_trans_m "$mean"
  metric campus_outdoor.max_relation_m "$worst"
  awk -v w="$worst" 'BEGIN { exit !(w < 3.0) }' || fail "campus: worst relation $worst m (gross failure)"
else
  echo "SKIP (campus): real data not found: $L/freiburg-campus-corrected.log.gz"
fi

# Bad input to the map simulation: named file and line, no log left behind.
printf '0 1 2 0 0 0 0 1\n1 x 2 0 0 0 0 1\n' >"$WORK/bad_poses.txt"
expect_exit 1 "bad_poses.txt:2" "$HEADWAY" simulate --laser-map "$WORK/aces_map/grid.yaml" \
  --poses "$WORK/bad_poses.txt" --out "$WORK/bad_sim.log"
[ ! -e "$WORK/bad_sim.log" ] || fail "simulate left a log after an error"
expect_exit 2 "--laser-map" "$HEADWAY" simulate --poses "$WORK/bad_poses.txt" --out "$WORK/bad_sim.log"

# The log's own poses: a map, no SLAM outputs.
"$HEADWAY" grid "$L/intel-corrected.log.gz" --out "$WORK/own" --log-poses -q
[ -s "$WORK/own/grid.pgm" ] || fail "--log-poses wrote no grid"
[ ! -e "$WORK/own/laser_trajectory.txt" ] || fail "--log-poses wrote a SLAM trajectory"
# Deterministic: the same run twice gives the same trajectory.
"$HEADWAY" grid "$L/aces-corrected.log.gz" --out "$WORK/aces2" --noisy-odometry 1 -q
cmp -s "$WORK/aces/laser_trajectory.txt" "$WORK/aces2/laser_trajectory.txt" ||
  fail "laser SLAM is not deterministic"

# Bad input: named file and line, no partial output.
expect_exit 1 "none.log: does not exist" "$HEADWAY" grid "$WORK/none.log" --out "$WORK/bad"
printf 'FLASER 3 1.0 2.0\n' >"$WORK/short.log"
expect_exit 1 "short.log:1" "$HEADWAY" grid "$WORK/short.log" --out "$WORK/bad"
[ ! -e "$WORK/bad/grid.pgm" ] || fail "grid left a map after an error"
expect_exit 2 "--out" "$HEADWAY" grid "$L/aces-corrected.log.gz"
# Submaps beyond the memory budget (a front end that lost track): an error, and no output folder.
printf 'grid:\n  slam:\n    max_memory_gb: 0.001\n' >"$WORK/tiny.yaml"
expect_exit 1 "submaps need more than" "$HEADWAY" grid "$L/aces-corrected.log.gz" --out "$WORK/lost" \
  --no-odometry --config "$WORK/tiny.yaml"
[ ! -e "$WORK/lost" ] || fail "grid left an output folder after running out of its memory budget"
# An option out of its range: named, before any work, no output folder.
printf 'grid:\n  slam:\n    refine:\n      min_evidence_returns: -1\n' >"$WORK/bad_option.yaml"
expect_exit 1 "refine.min_evidence_returns" "$HEADWAY" grid "$L/aces-corrected.log.gz" \
  --out "$WORK/bad_option" --config "$WORK/bad_option.yaml"
[ ! -e "$WORK/bad_option" ] || fail "grid left an output folder after a bad option"
for bad in "normal_neighbours: 2" "max_normal_rms: -0.01" "step_evidence_returns: -0.5"; do
  printf 'grid:\n  slam:\n    refine:\n      %s\n' "$bad" >"$WORK/bad_option.yaml"
  expect_exit 1 "refine.${bad%%:*}" "$HEADWAY" grid "$L/aces-corrected.log.gz" \
    --out "$WORK/bad_option" --config "$WORK/bad_option.yaml"
  [ ! -e "$WORK/bad_option" ] || fail "grid left an output folder after a bad ${bad%%:*}"
done
printf 'grid:\n  slam:\n    match_nodes_only: maybe\n' >"$WORK/bad_option.yaml"
expect_exit 1 "match_nodes_only" "$HEADWAY" grid "$L/aces-corrected.log.gz" \
  --out "$WORK/bad_option" --config "$WORK/bad_option.yaml"
[ ! -e "$WORK/bad_option" ] || fail "grid left an output folder after a bad match_nodes_only"
for bad in "normal_fit_ratio: -1" "fuse: maybe" "fuse_auto_share: 0"; do
  printf 'grid:\n  slam:\n    front_end:\n      %s\n' "$bad" >"$WORK/bad_option.yaml"
  expect_exit 1 "front_end.${bad%%:*}" "$HEADWAY" grid "$L/aces-corrected.log.gz" \
    --out "$WORK/bad_option" --config "$WORK/bad_option.yaml"
  [ ! -e "$WORK/bad_option" ] || fail "grid left an output folder after a bad ${bad%%:*}"
done
compare_baseline
finish
