# costmap and plan end to end on a simulated roadway 8 m wide: the grid at the true camera poses,
# the cost map, a global path from one end to the other, and a local plan past an obstacle that
# appears on the path mid-run (clearance, limits, goal); bad input.
source "$(dirname "$0")/common.sh"
# Camera at 2 Hz: the laser (20 Hz) makes the map; the camera poses are interpolated for it.
printf 'roadway:\n  width: 8\n  drive_length: 30\ncamera:\n  rate: 2\n' >"$WORK/wide.yaml"
printf 'grid:\n  max_pose_gap: 0.6\n' >"$WORK/grid.yaml"
"$HEADWAY" simulate --preset small --config "$WORK/wide.yaml" --out "$WORK/seq" -q
"$HEADWAY" extract "$WORK/seq" --out "$WORK/ws" -q
"$HEADWAY" grid "$WORK/ws" --poses "$WORK/seq/groundtruth.txt" --config "$WORK/grid.yaml" -q
"$HEADWAY" costmap "$WORK/ws/grid.yaml" --out "$WORK/ws" -q
for f in costmap.pgm costmap.yaml costmap.png; do
  [ -s "$WORK/ws/$f" ] || fail "costmap left no $f"
done
grep -q "mode: raw" "$WORK/ws/costmap.yaml" || fail "costmap.yaml is not a raw map"

# From 6 m into the roadway to 4 m before the machine's farthest position; a disc appears 10 m
# ahead, 0.3 m right of the midline, while the machine drives.
goal=$(awk 'NR > 1 && $3 > y { y = $3; x = $2 } END { printf "%.3f,%.3f,0", x, y - 4 }' \
  "$WORK/seq/body_groundtruth.txt")
cat >"$WORK/obstacles.yaml" <<'YAML'
- id: box
  radius: 0.4
  position: [0.3, 16.0]
  appear: 4
YAML
"$HEADWAY" plan "$WORK/ws/costmap.yaml" --start 0,6,0 --goal "$goal" \
  --obstacles "$WORK/obstacles.yaml" --out "$WORK/ws" >"$WORK/plan.out"
cat "$WORK/plan.out"
S=$WORK/ws/plan_summary.txt
for f in path.txt local_path.txt plan.png plan_summary.txt; do
  [ -s "$WORK/ws/$f" ] || fail "plan left no $f"
done
grep -q "local_reached_goal: yes" "$S" || fail "the local plan did not reach the goal"
awk '$1 == "local_min_clearance_m:" { exit !($2 >= 0.3) }' "$S" || fail "clearance below 0.3 m"
awk '$1 == "local_max_velocity:" { exit !($2 <= 0.5 + 1e-6) }' "$S" || fail "velocity above limit"
awk '$1 == "local_max_acceleration:" { exit !($2 <= 0.2 + 1e-6) }' "$S" || fail "acceleration above limit"
# The machine left the midline to pass the disc.
awk '{ if ($2 < -0.5) moved = 1 } END { exit !moved }' "$WORK/ws/local_path.txt" ||
  fail "the local path did not go round the obstacle"
# A* finds the same optimal cost.
"$HEADWAY" plan "$WORK/ws/costmap.yaml" --start 0,6,0 --goal "$goal" --astar --out "$WORK/astar" \
  --config <(printf 'plan:\n  run_local: false\n') -q
a=$(awk '$1 == "global_cost:" { print $2 }' "$S")
b=$(awk '$1 == "global_cost:" { print $2 }' "$WORK/astar/plan_summary.txt")
[ "$a" = "$b" ] || fail "A* cost $b differs from Dijkstra's $a"

expect_exit 1 "outside the map" "$HEADWAY" plan "$WORK/ws/costmap.yaml" --start 0,6,0 \
  --goal 900,900,0 --out "$WORK/bad"
expect_exit 2 "--start" "$HEADWAY" plan "$WORK/ws/costmap.yaml" --start 0,six,0 --goal "$goal" \
  --out "$WORK/bad"
expect_exit 2 "footprint" "$HEADWAY" costmap "$WORK/ws/grid.yaml" --footprint "1,1;2" \
  --out "$WORK/bad"
[ ! -e "$WORK/bad/path.txt" ] || fail "plan left a path after an error"
metric wide_roadway_plan.local_min_clearance_m "$(awk '$1 == "local_min_clearance_m:" { print $2 }' "$S")"
metric wide_roadway_plan.global_cost "$a"
compare_baseline
finish
