# headway run end to end on the real 7-Scenes frames: every stage, report.json/report.html,
# a second run that skips every stage, a bad config, and batch over a list.
source "$(dirname "$0")/common.sh"
require_data rgbd/7scenes_0000_0599
SEQ=$DATA/rgbd/7scenes_0000_0599
printf 'octree:\n  band_min: -1.5\n  band_max: 0.3\n' >"$WORK/run.yaml"
"$HEADWAY" run "$SEQ" --out "$WORK/ws" --config "$WORK/run.yaml" >"$WORK/run1.out"
cat "$WORK/run1.out"
for f in report.json report.html evaluation.json ate.png trajectory.txt cloud.pcd map.bt costmap.yaml; do
  [ -s "$WORK/ws/$f" ] || fail "run left no $f"
done
[ "$(stage_status "$WORK/ws/report.json" grid)" = "not applicable" ] ||
  fail "grid should not apply without laser data"
[ "$(stage_status "$WORK/ws/report.json" evaluate)" = ran ] || fail "evaluate did not run"
grep -q 'data:image/png;base64,' "$WORK/ws/report.html" || fail "report.html has no inline pictures"
ate=$(awk '$1 == "absolute_translational_error.rmse" { print $2 }' "$WORK/ws/evaluation.txt")
echo "7-Scenes through run: ATE $ate m"
awk -v a="$ate" 'BEGIN { exit !(a > 0 && a < 0.10) }' || fail "ATE $ate m out of bounds"
metric 7scenes_run.ate_rmse_m "$ate"
metric 7scenes_run.rpe_trans_rmse_m \
  "$(awk '$1 == "translational_error.rmse" { print $2 }' "$WORK/ws/evaluation.txt")"
# Memory: the whole run peaked at 0.60 GB (the depth cache 0.35 GB of it); 1.10 GB while the
# octree concatenated every frame's cloud before its last voxel grid (13.5 GB on the simulated
# roadway). Bounded at 0.9 GB so that a cloud held whole again fails here.
peak=$(jq -r '[.stages[].peak_rss_mb] | max' "$WORK/ws/report.json")
echo "7-Scenes through run: peak memory $peak MB"
awk -v m="$peak" 'BEGIN { exit !(m > 0 && m < 900) }' || fail "run peaked at $peak MB (bound 900)"
metric 7scenes_run.octree_occupied_leaves \
  "$(awk '$1 == "occupied_leaves:" { print $2 }' "$WORK/ws/octree_summary.txt")"

# Nothing changed: every recorded stage is skipped (pose and evaluate are cheap and rerun).
"$HEADWAY" run "$SEQ" --out "$WORK/ws" --config "$WORK/run.yaml" >"$WORK/run2.out"
! grep -v -E 'evaluate|pose' "$WORK/run2.out" | grep -q ': ran ' || { cat "$WORK/run2.out"; fail "an unchanged stage ran again"; }
grep -q 'octree: skipped' "$WORK/run2.out" || fail "octree was not skipped"
# A changed option reruns that stage and the ones after it that read its outputs.
printf 'octree:\n  band_min: -1.4\n  band_max: 0.3\n' >"$WORK/run.yaml"
"$HEADWAY" run "$SEQ" --out "$WORK/ws" --config "$WORK/run.yaml" >"$WORK/run3.out"
grep -q 'octree: ran' "$WORK/run3.out" || fail "a changed octree option did not rerun octree"
grep -q 'extract: skipped' "$WORK/run3.out" || fail "extract reran without a change"

printf 'octre:\n  band_min: 0\n' >"$WORK/bad.yaml"
expect_exit 1 "bad.yaml:line 1: unknown section 'octre'" "$HEADWAY" run "$SEQ" --out "$WORK/ws2" \
  --config "$WORK/bad.yaml"
expect_exit 2 "from" "$HEADWAY" run "$SEQ" --out "$WORK/ws2" --from plan --to extract
# A bad section of the last stage fails before the first stage runs, naming the user's file.
printf 'octree:\n  band_min: -1.5\nplan:\n  local:\n    max_velocityy: 1\n' >"$WORK/bad_plan.yaml"
expect_exit 1 "bad_plan.yaml: section 'plan': .*max_velocityy" "$HEADWAY" run "$SEQ" \
  --out "$WORK/ws4" --config "$WORK/bad_plan.yaml"
[ ! -e "$WORK/ws4/features.hwf" ] || fail "stages ran before the config was checked"

# batch: the same workspace (up to date) from a list, one process.
printf '# sequences\n%s %s\n' "$SEQ" "$WORK/ws" >"$WORK/list.txt"
"$HEADWAY" batch "$WORK/list.txt" --config "$WORK/run.yaml" --jobs 2 >"$WORK/batch.out"
grep -q "1 runs, 0 failed" "$WORK/batch.out" || { cat "$WORK/batch.out"; fail "batch failed"; }
# The small simulated roadway through run: laser (grid applies), ground truth, roadway design;
# octree on keyframes only to keep the test short.
"$HEADWAY" simulate --preset small --out "$WORK/small" -q
printf 'octree:\n  keyframes_only: true\n' >"$WORK/small.yaml"
"$HEADWAY" run "$WORK/small" --out "$WORK/small_ws" --config "$WORK/small.yaml" >"$WORK/small.out" ||
  { cat "$WORK/small.out"; fail "run on the small simulated roadway failed"; }
for stage in extract match odometry loopclose optimize pose octree grid costmap plan evaluate; do
  [ "$(stage_status "$WORK/small_ws/report.json" "$stage")" = ran ] ||
    fail "small: stage $stage did not run"
done
small_ate=$(awk '$1 == "absolute_translational_error.rmse" { print $2 }' "$WORK/small_ws/evaluation.txt")
echo "small simulated roadway through run: ATE $small_ate m"
metric small_run.ate_rmse_m "$small_ate"
# The odometry alone, with the window refinement (measured 0.0185 m; 0.0315 m for the chain).
small_odometry_ate=$("$HEADWAY" evaluate --gt "$WORK/small/groundtruth.txt" \
  --est "$WORK/small_ws/odometry.txt" | awk '$1 == "absolute_translational_error.rmse" { print $2 }')
echo "small simulated roadway, odometry alone: ATE $small_odometry_ate m"
metric small_run_odometry.ate_rmse_m "$small_odometry_ate"
# Resume keys on the resolved paths: a trailing slash or a relative spelling skips every stage.
headway_abs=$(realpath "$HEADWAY")
(cd "$WORK" && "$headway_abs" run small/ --out ./small_ws/ --config small.yaml >"$WORK/small2.out") ||
  { cat "$WORK/small2.out"; fail "rerun with other spellings failed"; }
! grep -v -E 'evaluate|pose' "$WORK/small2.out" | grep -q ': ran ' ||
  { cat "$WORK/small2.out"; fail "a path spelt differently reran a stage"; }
# A failed evaluate (a ground truth line that is not a number) leaves evaluation.txt as it was.
cp "$WORK/small_ws/evaluation.txt" "$WORK/evaluation_before.txt"
cp "$WORK/small/groundtruth.txt" "$WORK/groundtruth_good.txt"
printf 'not a pose line\n' >>"$WORK/small/groundtruth.txt"
"$HEADWAY" run "$WORK/small" --out "$WORK/small_ws" --config "$WORK/small.yaml" --from evaluate \
  >"$WORK/small3.out" 2>&1 || true
[ "$(stage_status "$WORK/small_ws/report.json" evaluate)" = failed ] ||
  fail "evaluate on a bad ground truth did not fail"
cmp -s "$WORK/evaluation_before.txt" "$WORK/small_ws/evaluation.txt" ||
  fail "a failed evaluate changed evaluation.txt"
! ls -A "$WORK/small_ws" | grep -q 'evaluation.txt.*tmp' || fail "a failed evaluate left a temporary file"
cp "$WORK/groundtruth_good.txt" "$WORK/small/groundtruth.txt"
metric small_run.octree_occupied_leaves \
  "$(awk '$1 == "occupied_leaves:" { print $2 }' "$WORK/small_ws/octree_summary.txt")"

# The real TUM fr1/desk excerpt (9 frames) through run.
require_data tum/rgbd_dataset_freiburg1_desk_excerpt9
"$HEADWAY" run "$DATA/tum/rgbd_dataset_freiburg1_desk_excerpt9" --out "$WORK/tum_ws" \
  --config "$WORK/run.yaml" >"$WORK/tum.out" || { cat "$WORK/tum.out"; fail "run on TUM failed"; }
metric tum_run.ate_rmse_m \
  "$(awk '$1 == "absolute_translational_error.rmse" { print $2 }' "$WORK/tum_ws/evaluation.txt")"
# The depth cache serves the later stages (every frame after extract) and changes no output:
# the same run without it writes the same bytes.
hits=$(jq -r '.depth_cache.hits' "$WORK/tum_ws/report.json")
[ "$hits" -ge 18 ] || fail "the depth cache served $hits depth reads, expected >= 18 (odometry and octree)"
"$HEADWAY" run "$DATA/tum/rgbd_dataset_freiburg1_desk_excerpt9" --out "$WORK/tum_nocache" \
  --config "$WORK/run.yaml" --depth-cache 0 -q || fail "run --depth-cache 0 failed"
[ "$(jq -r '.depth_cache.hits' "$WORK/tum_nocache/report.json")" = 0 ] ||
  fail "--depth-cache 0 still cached"
for f in features.hwf odometry.txt keyframes.txt graph.g2o loops.txt trajectory.txt cloud.pcd map.bt; do
  cmp -s "$WORK/tum_ws/$f" "$WORK/tum_nocache/$f" || fail "$f differs with and without the depth cache"
done

compare_baseline
finish
