#!/usr/bin/env bash
# The main job on data Headway makes itself, after scripts/setup.sh has built it: simulate the
# `small` roadway (RGB-D, laser, track odometry, ground truth), run every stage on it (extract,
# match, odometry, loopclose, optimize, pose, octree, profile, export, grid, costmap, plan) and
# evaluate the
# trajectories and the track odometry against the truth. With the shared real data (HEADWAY_DATA, default
# ../shared/data) it also runs the front end on the real 7-Scenes frames.
# Outputs go to demo/ (or $1).
set -euo pipefail
cd "$(dirname "$0")/.."
HEADWAY=${HEADWAY:-build/apps/headway}
DATA=${HEADWAY_DATA:-../shared/data}
OUT=${1:-demo}
mkdir -p "$OUT"

echo "== simulate: the small roadway preset"
"$HEADWAY" simulate --preset small --out "$OUT/small"
echo "== extract, match, odometry"
"$HEADWAY" extract "$OUT/small" --out "$OUT/ws"
"$HEADWAY" match "$OUT/ws"
"$HEADWAY" odometry "$OUT/ws"
echo "== loopclose, optimize, pose"
"$HEADWAY" loopclose "$OUT/ws"
"$HEADWAY" optimize "$OUT/ws" -q
"$HEADWAY" pose "$OUT/ws"
echo "== octree: cloud.pcd, map.bt, octree_grid; grid: the laser map at the camera poses"
"$HEADWAY" octree "$OUT/ws"
echo "== profile: cross-sections against the design, over- and under-break; export: LAS and PLY"
"$HEADWAY" profile "$OUT/ws"
"$HEADWAY" export "$OUT/ws" --las "$OUT/ws/cloud.las" --ply "$OUT/ws/cloud.ply"
"$HEADWAY" grid "$OUT/ws"
echo "== grid: laser SLAM from the track odometry alone"
"$HEADWAY" grid "$OUT/small" --out "$OUT/laser_slam"
echo "== costmap and plan: along the small roadway's seen part, through its obstacles"
"$HEADWAY" costmap "$OUT/ws/grid.yaml" --out "$OUT/ws"
# The small preset's roadway (4.5 m) is seen by the laser from 1 m to 11 m ahead of the start.
# With the 2.5 m machine's inscribed radius the free band is about 2 m wide, and map noise at
# the estimated poses can close it: the planner then says there is no path (not a demo failure);
# obstacles (the sequence's obstacles.yaml) that appear on the way stop the local plan before them.
# The goal puts the 9 m machine's front beyond the mapped part: the local plan stops 0.3 m short of
# the map's end and reports `blocked` with the time and place (plan_summary.txt); it never drives
# the footprint into anything.
"$HEADWAY" plan "$OUT/ws/costmap.yaml" --start 0,4,0 --goal 0,9,0 --out "$OUT/ws" ||
  echo "demo: plan found no route for the machine's footprint in this map"
echo "== run: the whole pipeline in one command, with a report"
"$HEADWAY" run "$OUT/small" --out "$OUT/run" --start 0,4,0 --goal 0,9,0
echo "== evaluate: visual odometry, then the optimised trajectory, against the ground truth"
"$HEADWAY" evaluate --gt "$OUT/small/groundtruth.txt" --est "$OUT/ws/odometry.txt" \
  --plot "$OUT/odometry_ate.png" --json "$OUT/odometry_eval.json"
"$HEADWAY" evaluate --gt "$OUT/small/groundtruth.txt" --est "$OUT/ws/trajectory.txt" \
  --plot "$OUT/optimized_ate.png" --json "$OUT/optimized_eval.json"
echo "== evaluate: track odometry against the body ground truth"
"$HEADWAY" evaluate --gt "$OUT/small/body_groundtruth.txt" --est "$OUT/small/odom.txt" \
  --delta 1 --delta-unit metres --json "$OUT/track_odometry_eval.json"

SEVEN=$DATA/rgbd/7scenes_0000_0599
if [ -d "$SEVEN" ]; then
  echo "== the front end on real 7-Scenes frames"
  "$HEADWAY" extract "$SEVEN" --out "$OUT/ws_7scenes" -q
  "$HEADWAY" match "$OUT/ws_7scenes" -q
  "$HEADWAY" odometry "$OUT/ws_7scenes"
  "$HEADWAY" evaluate --gt "$SEVEN/groundtruth.txt" --est "$OUT/ws_7scenes/odometry.txt" \
    --delta 1 --delta-unit frames --plot "$OUT/ate_7scenes.png" --json "$OUT/eval_7scenes.json"
fi
echo "demo: sequence, workspaces, plots and JSON in $OUT/"
