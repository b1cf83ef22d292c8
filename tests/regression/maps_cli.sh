# octree end to end on the real 7-Scenes frames: cloud, octree and grid at the ground-truth and
# at the estimated poses, the .bt read back by OctoMap's own bt2vrml, bad input.
source "$(dirname "$0")/common.sh"
require_data rgbd/7scenes_0000_0599
SEQ=$DATA/rgbd/7scenes_0000_0599
WS=$WORK/ws
"$HEADWAY" extract "$SEQ" --out "$WS" -q
expect_exit 1 "odometry.txt.*missing" "$HEADWAY" octree "$WS"
[ ! -e "$WS/cloud.pcd" ] || fail "octree left a cloud after an error"

"$HEADWAY" octree "$WS" --poses "$SEQ/groundtruth.txt" --frames all >"$WORK/gt.out"
cat "$WORK/gt.out"
for f in cloud.pcd map.bt octree_grid.pgm octree_grid.yaml octree_summary.txt; do
  [ -s "$WS/$f" ] || fail "octree left no $f"
done
head -c 200 "$WS/cloud.pcd" | grep -q "DATA binary_compressed" || fail "cloud.pcd not binary compressed"
grep -q "FIELDS x y z rgb" "$WS/cloud.pcd" || fail "cloud.pcd has no colour"
# Every frame is considered: inserted, or left out as repeating the last one (cloud_min_shift);
# of the inserted, fewer have their rays in the octree (min_shift).
awk '$1 == "frames:" { n += $2; f = $2 } $1 == "frames_octree:" { o = $2 }
     $1 == "frames_repeating:" { n += $2; r = $2 }
     END { exit !(n == 600 && r < 300 && o > 0 && o < f) }' "$WS/octree_summary.txt" ||
  fail "not 600 frames inserted or repeating, half of them repeating, or no fewer in the octree"
awk '$1 == "occupied_leaves:" { exit !($2 > 5000) }' "$WS/octree_summary.txt" ||
  fail "too few occupied leaves"
if command -v bt2vrml >/dev/null; then
  cp "$WS/map.bt" "$WORK/copy.bt"
  bt2vrml "$WORK/copy.bt" >"$WORK/bt2vrml.out" 2>&1 || fail "bt2vrml cannot read map.bt"
  [ -s "$WORK/copy.bt.wrl" ] || fail "bt2vrml wrote no VRML"
fi
grep -q "mode: trinary" "$WS/octree_grid.yaml" || fail "octree_grid.yaml not a map_server map"

# Same inputs and options, same bytes (threads do not matter).
cp "$WS/map.bt" "$WORK/first.bt"
"$HEADWAY" octree "$WS" --poses "$SEQ/groundtruth.txt" --threads 1 -q
cmp -s "$WS/map.bt" "$WORK/first.bt" || fail "map.bt differs between runs"

# Estimated poses, keyframes only, a band of its own, PLY beside the PCD.
"$HEADWAY" match "$WS" -q
"$HEADWAY" odometry "$WS" -q
"$HEADWAY" octree "$WS" --frames keyframes --band -1.0 0.5 --ply -q
[ -s "$WS/cloud.ply" ] || fail "--ply wrote no cloud.ply"
keyframes=$(grep -vc '^#' "$WS/keyframes.txt")
awk -v k="$keyframes" '$1 == "frames:" || $1 == "frames_repeating:" { n += $2 }
     END { exit !(n == k) }' "$WS/octree_summary.txt" ||
  fail "--frames keyframes did not use the $keyframes keyframes"
expect_exit 1 "band_max must exceed band_min" "$HEADWAY" octree "$WS" --band 1 0
expect_exit 2 "frames" "$HEADWAY" octree "$WS" --frames some
finish
