#!/usr/bin/env bash
# The main job on data Headway makes itself, after scripts/setup.sh has built it: simulate the
# `small` roadway (RGB-D, laser, track odometry, ground truth), then evaluate the deepest stage
# that exists so far against the truth: today the track odometry. With the shared real data
# (HEADWAY_DATA, default ../shared/data) it also evaluates the stored 7-Scenes reference estimate.
# Outputs go to demo/ (or $1).
set -euo pipefail
cd "$(dirname "$0")/.."
HEADWAY=${HEADWAY:-build/apps/headway}
DATA=${HEADWAY_DATA:-../shared/data}
OUT=${1:-demo}
mkdir -p "$OUT"

echo "== simulate: the small roadway preset"
"$HEADWAY" simulate --preset small --out "$OUT/small"
echo "== evaluate: track odometry against the body ground truth"
"$HEADWAY" evaluate --gt "$OUT/small/body_groundtruth.txt" --est "$OUT/small/odom.txt" \
  --delta 1 --delta-unit metres --plot "$OUT/odometry_ate.png" --json "$OUT/odometry_eval.json"

if [ -d "$DATA/tum/reference_eval" ]; then
  echo "== evaluate: Open3D RGB-D odometry on real 7-Scenes frames against KinectFusion poses"
  "$HEADWAY" evaluate --gt "$DATA/rgbd/7scenes_0000_0599/groundtruth.txt" \
    --est "$DATA/tum/reference_eval/est_7scenes_0000_0599_open3d.txt" --delta 1 \
    --delta-unit frames --plot "$OUT/ate_7scenes.png" --json "$OUT/eval_7scenes.json"
fi
echo "demo: sequence, plots and JSON in $OUT/"
