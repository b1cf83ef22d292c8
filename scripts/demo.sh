#!/usr/bin/env bash
# The main job on data at hand, after scripts/setup.sh has built headway: today the deepest stage
# that exists, `headway evaluate`, on the real TUM fr1/desk and 7-Scenes reference pairs of the
# shared data folder (HEADWAY_DATA, default ../shared/data). Outputs go to demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
HEADWAY=${HEADWAY:-build/apps/headway}
DATA=${HEADWAY_DATA:-../shared/data}
OUT=${1:-demo}
mkdir -p "$OUT"

if [ ! -d "$DATA/tum/reference_eval" ]; then
  echo "demo: $DATA/tum/reference_eval not found; set HEADWAY_DATA to the shared data folder" >&2
  exit 1
fi
REF=$DATA/tum/reference_eval
echo "== 7-Scenes redkitchen 0-599: Open3D RGB-D odometry against KinectFusion ground truth"
"$HEADWAY" evaluate --gt "$DATA/rgbd/7scenes_0000_0599/groundtruth.txt" \
  --est "$REF/est_7scenes_0000_0599_open3d.txt" --delta 1 --delta-unit frames \
  --plot "$OUT/ate_7scenes.png" --json "$OUT/eval_7scenes.json"
echo "== TUM fr1/desk: a noisy, rigidly moved copy of the ground truth"
"$HEADWAY" evaluate --gt "$DATA/tum/rgbd_dataset_freiburg1_desk_excerpt9/groundtruth.txt" \
  --est "$REF/est_fr1desk_noisy.txt" --plot "$OUT/ate_fr1desk.png" --json "$OUT/eval_fr1desk.json"
echo "demo: plots and JSON in $OUT/"
