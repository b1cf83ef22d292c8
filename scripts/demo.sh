#!/usr/bin/env bash
# The main job on data Headway makes itself, after scripts/setup.sh has built it: simulate the
# `small` roadway (RGB-D, laser, track odometry, ground truth), run the stages that exist so far
# on it (extract, match, odometry, loopclose, optimize, pose) and evaluate the trajectories
# and the track odometry against the truth. With the shared real data (HEADWAY_DATA, default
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
