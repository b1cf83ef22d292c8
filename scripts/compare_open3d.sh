#!/usr/bin/env bash
# Side by side on one RGB-D sequence: Headway's extract + match + odometry against Open3D's
# frame-to-frame RGB-D odometry (hybrid term), both timed here, both scored by `headway evaluate`
# (ATE RMSE, RPE per frame), and against each other. Open3D runs on one core (OMP_NUM_THREADS=1) as the issue quotes it;
# Headway on all cores and, for the same footing, pinned to one (taskset). Measures only; never fails on a figure.
#   scripts/compare_open3d.sh [SEQ] [WORKDIR]
# SEQ defaults to $HEADWAY_DATA/rgbd/7scenes_0000_0599. Needs python3-open3d (apt-get install).
set -euo pipefail
cd "$(dirname "$0")/.."
DATA=${HEADWAY_DATA:-../shared/data}
SEQ=${1:-$DATA/rgbd/7scenes_0000_0599}
WORK=${2:-bench/open3d}
H=${HEADWAY:-build/apps/headway}
[ -f "$SEQ/groundtruth.txt" ] || { echo "compare_open3d: $SEQ/groundtruth.txt: not found" >&2; exit 1; }
/usr/bin/python3 -c 'import open3d' 2>/dev/null ||
  { echo "compare_open3d: python3-open3d is not installed (apt-get install python3-open3d)" >&2; exit 1; }
mkdir -p "$WORK"
frames=$(grep -vc '^#' "$SEQ/rgb.txt")

score() {  # name trajectory seconds
  local ate rpe_t rpe_r
  ate=$("$H" evaluate --gt "$SEQ/groundtruth.txt" --est "$2" | awk '/^absolute_translational_error.rmse/ { print $2 * 100 }')
  read -r rpe_t rpe_r < <("$H" evaluate --gt "$SEQ/groundtruth.txt" --est "$2" --delta 1 --delta-unit frames |
    awk '/^translational_error.rmse/ { t = $2 * 100 } /^rotational_error.rmse/ { r = $2 } END { print t, r }')
  awk -v n="$1" -v a="$ate" -v t="$rpe_t" -v r="$rpe_r" -v s="$3" -v f="$frames" \
    'BEGIN { printf "%-26s ATE %6.2f cm   RPE %5.2f cm %5.2f deg/frame   %7.1f s  %7.1f ms/frame\n", n, a, t, r, s, 1000 * s / f }'
}

headway() {  # cpu_list out_dir
  local start end
  start=$(date +%s.%N)
  taskset -c "$1" "$H" extract "$SEQ" --out "$2" -q
  taskset -c "$1" "$H" match "$2" -q
  taskset -c "$1" "$H" odometry "$2" -q
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { print b - a }'
}

t2=$(headway "0-$(($(nproc) - 1))" "$WORK/headway")
t1=$(headway 0 "$WORK/headway_1core")
start=$(date +%s.%N)
OMP_NUM_THREADS=1 taskset -c 0 /usr/bin/python3 scripts/open3d_odometry.py "$SEQ" "$WORK/open3d.txt"
o3d=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
echo "$SEQ: $frames frames"
score "headway (all cores)" "$WORK/headway/odometry.txt" "$t2"
score "headway (one core)" "$WORK/headway_1core/odometry.txt" "$t1"
score "open3d hybrid (one core)" "$WORK/open3d.txt" "$o3d"
# The two estimates against each other (Open3D's trajectory as the reference): how far apart two
# independent frame-to-frame methods are, beside how far each is from the ground truth.
between=$("$H" evaluate --gt "$WORK/open3d.txt" --est "$WORK/headway/odometry.txt" |
  awk '/^absolute_translational_error.rmse/ { print $2 * 100 }')
echo "headway against open3d      ATE $(printf "%6.2f" "$between") cm"
