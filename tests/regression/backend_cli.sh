# optimize and pose end to end: a benchmark graph to its SE-Sync optimum, a workspace graph,
# the body pose of the simulator's ground truth against its own truth file, bad input.
source "$(dirname "$0")/common.sh"
SEQ=$WORK/small
"$HEADWAY" simulate --preset small --out "$SEQ" -q
"$HEADWAY" extract "$SEQ" --out "$WORK/ws" -q
"$HEADWAY" match "$WORK/ws" -q
# The chain of keyframes alone (no window refinement): the loops must mend its drift by
# themselves (the window's gain is measured in run_cli and odometry_test).
printf 'odometry:\n  window:\n    keyframes: 0\n' >"$WORK/chain.yaml"
"$HEADWAY" odometry "$WORK/ws" -q --config "$WORK/chain.yaml"
"$HEADWAY" loopclose "$WORK/ws" >"$WORK/loops.out"
cat "$WORK/loops.out"
[ "$(grep -vc '^#' "$WORK/ws/loops.txt")" -ge 5 ] || fail "fewer than 5 loops on the way back"
"$HEADWAY" optimize "$WORK/ws" -q
"$HEADWAY" evaluate --gt "$SEQ/groundtruth.txt" --est "$WORK/ws/odometry.txt" >"$WORK/odo.txt"
"$HEADWAY" evaluate --gt "$SEQ/groundtruth.txt" --est "$WORK/ws/trajectory.txt" >"$WORK/opt.txt"
before=$(awk '$1 == "absolute_translational_error.rmse" { print $2 }' "$WORK/odo.txt")
after=$(awk '$1 == "absolute_translational_error.rmse" { print $2 }' "$WORK/opt.txt")
echo "ATE odometry $before m, after loopclose + optimize $after m"
# The keyframe chain already holds `small` to ~3 cm; the loops must still halve it
# and end under 2 cm (on the 120 m `roadway` they cut it 13.6-fold: docs/backend.md).
awk -v a="$after" -v b="$before" 'BEGIN { exit !(2 * a < b && a < 0.02) }' ||
  fail "optimize with loops did not halve the ATE to under 2 cm ($before -> $after)"
# Every accepted loop true, and (nearly) every revisiting keyframe closes one.
"$HEADWAY" evaluate --gt "$SEQ/groundtruth.txt" --loops "$WORK/ws" >"$WORK/loopeval.txt"
cat "$WORK/loopeval.txt"
awk '$1 == "loops.false" { f = $2 } $1 == "loops.recall" { r = $2 }
     END { exit !(f == 0 && r >= 0.9) }' "$WORK/loopeval.txt" ||
  fail "false loops accepted or recall below 0.9"
metric small_loops.recall "$(awk '$1 == "loops.recall" { print $2 }' "$WORK/loopeval.txt")"
metric small_optimized.ate_rmse_m "$after"
for f in optimized.g2o trajectory.txt optimize_summary.txt; do
  [ -s "$WORK/ws/$f" ] || fail "optimize left no $f"
done
[ "$(grep -vc '^#' "$WORK/ws/trajectory.txt")" -eq "$(grep -vc '^#' "$SEQ/rgb.txt")" ] ||
  fail "trajectory.txt does not hold every frame"

# pose on the ground truth reproduces the simulator's truth: angles to 0.01 deg, offsets to 1 mm.
"$HEADWAY" pose "$WORK/ws" --poses "$SEQ/groundtruth.txt" --frames all --out "$WORK/pose" -q
paste -d, "$WORK/pose/body_pose.csv" "$SEQ/body_pose_truth.csv" | tail -n +2 | awk -F, '
  function d(a, b) { return a > b ? a - b : b - a }
  { for (i = 2; i <= 4; i++) if (d($i, $(i + 11)) > 0.01) bad = 1
    for (i = 5; i <= 10; i++) if (d($i, $(i + 11)) > 0.001) bad = 1
    if (d($11, $22) > 0.01) bad = 1; n++ }
  END { exit (bad || n < 300) }' || fail "pose on the ground truth differs from body_pose_truth.csv"

# Control points: the map frame moved rigidly by a known transform is found again.
awk 'BEGIN { srand(4); for (i = 0; i < 5; i++) { x = rand() * 10; y = rand() * 10; z = rand();
  printf "%f %f %f %f %f %f\n", x, y, z, 1000 - y, 2000 + x, 300 + z } }' >"$WORK/control.txt"
"$HEADWAY" pose "$WORK/ws" --control "$WORK/control.txt" --out "$WORK/pose2" -q
awk '$1 == "control_points_rms_m:" { exit !($2 < 1e-5) }' "$WORK/pose2/control_fit.txt" ||
  fail "control fit residual not ~0"
[ -s "$WORK/pose2/body_pose_mine.csv" ] || fail "no body_pose_mine.csv"

DATA_G2O=$DATA/g2o
if [ -f "$DATA_G2O/intel.g2o" ]; then
  "$HEADWAY" optimize "$DATA_G2O/intel.g2o" --out "$WORK/intel" --weights isotropic -q
  awk '$1 == "final_sesync_objective:" { exit !($2 > 52.29 && $2 < 52.41) }' \
    "$WORK/intel/optimize_summary.txt" || fail "intel does not reach f* = 52.35"
fi
printf 'VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0\n' >"$WORK/bad.g2o"
expect_exit 1 "bad.g2o:2: expected 12 fields" "$HEADWAY" optimize "$WORK/bad.g2o" --out "$WORK/o"
[ ! -e "$WORK/o/optimized.g2o" ] || fail "output written for a bad graph"
expect_exit 2 "out" "$HEADWAY" optimize "$WORK/bad.g2o"
printf '1 2 3 4 5 6\n' >"$WORK/few.txt"
expect_exit 1 "at least 3 control points" "$HEADWAY" pose "$WORK/ws" --control "$WORK/few.txt"
# Issue 12, case 8: control points on one line fail naming their file.
printf '0 0 0 10 10 0\n1 1 0 11 11 0\n2 2 0 12 12 0\n' >"$WORK/line.txt"
expect_exit 1 "line.txt: control points lie on one line" "$HEADWAY" pose "$WORK/ws" \
  --control "$WORK/line.txt" --out "$WORK/pose3"
compare_baseline
finish
