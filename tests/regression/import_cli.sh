# headway import end to end: the shared TUM and 7-Scenes frames, and a simulated roadway with
# laser and odometry, written into ROS 1 bags in the TUM bags' layout (headway_bag_fixture, the
# same library), imported back; `run` on the imported sequence gives the same trajectory, byte
# for byte, as on the original folder. Then `run BAG`, and the bad bags.
source "$(dirname "$0")/common.sh"
require_data tum/rgbd_dataset_freiburg1_desk_excerpt9
require_data rgbd/7scenes_0000_0599
FIXTURE=$(dirname "$HEADWAY")/../tests/headway_bag_fixture
[ -x "$FIXTURE" ] || { echo "FAIL: no $FIXTURE"; exit 1; }

# same_files A B FILE...: the files of two workspaces are identical.
same_files() {
  local a=$1 b=$2
  shift 2
  for f in "$@"; do
    cmp -s "$a/$f" "$b/$f" || fail "$f differs between $a and $b"
  done
}

# TUM: 32FC1 depth in metres (scale 5000 recovered losslessly), ground truth from /tf.
TUM=$DATA/tum/rgbd_dataset_freiburg1_desk_excerpt9
"$FIXTURE" "$TUM" "$WORK/tum.bag" >/dev/null
"$HEADWAY" import "$WORK/tum.bag" --out "$WORK/tum" --groundtruth /world:/kinect | tee "$WORK/import.out"
grep -q "scale 5000, lossless" "$WORK/import.out" || fail "TUM depth not imported losslessly at 5000"
"$HEADWAY" run "$TUM" --out "$WORK/tum_orig" -q
"$HEADWAY" run "$WORK/tum" --out "$WORK/tum_imp" -q
same_files "$WORK/tum_orig" "$WORK/tum_imp" odometry.txt keyframes.txt trajectory.txt
[ -s "$WORK/tum/groundtruth.txt" ] || fail "no groundtruth.txt from /tf"

# `run BAG`: imported into WS/sequence, then run.
"$HEADWAY" run "$WORK/tum.bag" --out "$WORK/tum_bag" -q
[ -s "$WORK/tum_bag/sequence/rgb.txt" ] || fail "run BAG did not import into WS/sequence"
same_files "$WORK/tum_orig" "$WORK/tum_bag" odometry.txt trajectory.txt

# 7-Scenes, its first 100 frames: JPEG colour as CompressedImage (written as it is), 16-bit
# millimetre depth (scale 1000), colour not registered to depth.
S7=$DATA/rgbd/7scenes_0000_0599
mkdir -p "$WORK/7s"
cp "$S7/camera.yaml" "$WORK/7s/"
ln -s "$S7/rgb" "$WORK/7s/rgb"
ln -s "$S7/depth" "$WORK/7s/depth"
awk '!/^#/ && ++n <= 100' "$S7/rgb.txt" >"$WORK/7s/rgb.txt"
awk '!/^#/ && ++n <= 100' "$S7/depth.txt" >"$WORK/7s/depth.txt"
cp "$S7/groundtruth.txt" "$WORK/7s/"
"$FIXTURE" "$WORK/7s" "$WORK/7s.bag" --depth-encoding 16UC1 --compressed >/dev/null
"$HEADWAY" import "$WORK/7s.bag" --out "$WORK/7s_imp" | tee "$WORK/import7.out"
grep -q "scale 1000, lossless" "$WORK/import7.out" || fail "7-Scenes depth not imported at 1000"
"$HEADWAY" run "$WORK/7s" --out "$WORK/7s_ws_orig" --to optimize -q
"$HEADWAY" run "$WORK/7s_imp" --out "$WORK/7s_ws_imp" --to optimize -q
same_files "$WORK/7s_ws_orig" "$WORK/7s_ws_imp" odometry.txt trajectory.txt

# A simulated roadway with laser and odometry; the mounting from /tf_static.
printf 'roadway:\n  drive_length: 3\n' >"$WORK/sim.yaml"
"$HEADWAY" simulate --preset small --config "$WORK/sim.yaml" --seed 3 --out "$WORK/sim" -q
"$FIXTURE" "$WORK/sim" "$WORK/sim.bag" >/dev/null
"$HEADWAY" import "$WORK/sim.bag" --out "$WORK/sim_imp" --groundtruth world:kinect | tee "$WORK/import_sim.out"
cmp -s "$WORK/sim/camera.yaml" "$WORK/sim_imp/camera.yaml" || fail "camera.yaml (mounting) differs"
cmp -s "$WORK/sim/odom.txt" "$WORK/sim_imp/odom.txt" || fail "odom.txt differs"
# A bag holds no roadway design; the user adds it (the octree's cloud reaches the walls with it).
cp "$WORK/sim/roadway.yaml" "$WORK/sim_imp/"
"$HEADWAY" run "$WORK/sim" --out "$WORK/sim_ws_orig" --to grid -q
"$HEADWAY" run "$WORK/sim_imp" --out "$WORK/sim_ws_imp" --to grid -q
same_files "$WORK/sim_ws_orig" "$WORK/sim_ws_imp" odometry.txt trajectory.txt grid.pgm cloud.pcd
# Laser SLAM on the imported laser.txt and odom.txt. LaserScan holds its angles as float32 (ROS's
# type): the beams' angles move by up to 1e-9 rad, and the scan matcher, whose correlative search
# picks cells, answers with a laser trajectory up to 2.8 mm and 0.07 degrees away (measured on
# this sequence; 0.9 mm on the small preset's 345 scans) and an ATE 0.05 mm away. The visual
# trajectory, the grid and the cloud above are identical.
"$HEADWAY" grid "$WORK/sim/laser.txt" --odom "$WORK/sim/odom.txt" --out "$WORK/slam_orig" -q
"$HEADWAY" grid "$WORK/sim_imp/laser.txt" --odom "$WORK/sim_imp/odom.txt" --out "$WORK/slam_imp" -q
paste "$WORK/slam_orig/laser_trajectory.txt" "$WORK/slam_imp/laser_trajectory.txt" |
  awk '/^#/ { next } { if ($1 != $9) bad++
         for (i = 2; i <= 4; ++i) { d = $i - $(i + 8); if (d < 0) d = -d; if (d > 0.005) bad++ }
         for (i = 5; i <= 8; ++i) { d = $i - $(i + 8); if (d < 0) d = -d; if (d > 0.002) bad++ } }
       END { exit bad > 0 }' || fail "laser trajectories differ by more than 5 mm or 0.2 degrees"
[ "$(wc -l <"$WORK/slam_orig/laser_trajectory.txt")" = "$(wc -l <"$WORK/slam_imp/laser_trajectory.txt")" ] ||
  fail "laser trajectories differ in length"
for w in slam_orig slam_imp; do
  "$HEADWAY" evaluate --gt "$WORK/sim/groundtruth.txt" --est "$WORK/$w/laser_trajectory.txt" |
    grep "absolute_translational_error.rmse" >"$WORK/$w.ate"
done
paste "$WORK/slam_orig.ate" "$WORK/slam_imp.ate" | awk '{ d = $2 - $5; if (d < 0) d = -d; exit d > 0.0005 }' ||
  fail "laser SLAM ATE differs by more than 0.5 mm: $(cat "$WORK"/slam_*.ate)"

# Bad bags: one line naming the bag, exit 1, no sequence folder and no temporary left.
expect_exit 1 "tum.bag: no colour topic /nope; the bag has: /camera/depth/image \(sensor_msgs/Image, 9\)" \
  "$HEADWAY" import "$WORK/tum.bag" --rgb /nope --out "$WORK/bad1"
[ ! -e "$WORK/bad1" ] || fail "import left a folder after a missing topic"
"$FIXTURE" "$TUM" "$WORK/yuv.bag" --rgb-encoding yuv422 >/dev/null
expect_exit 1 "yuv.bag:/camera/rgb/image_color: image encoding 'yuv422' is not supported" \
  "$HEADWAY" import "$WORK/yuv.bag" --out "$WORK/bad2"
[ ! -e "$WORK/bad2" ] || fail "import left a folder after an unknown encoding"
head -c 9000000 "$WORK/tum.bag" >"$WORK/truncated.bag"
expect_exit 1 "truncated.bag: " "$HEADWAY" import "$WORK/truncated.bag" --out "$WORK/bad3"
[ ! -e "$WORK/bad3" ] || fail "import left a folder from a truncated bag"
ls -a "$WORK" | grep -q '\.import\.' && fail "import left a temporary folder"
expect_exit 1 "exists" "$HEADWAY" import "$WORK/tum.bag" --out "$WORK/tum"
expect_exit 1 "nothing.bag: missing" "$HEADWAY" import "$WORK/nothing.bag" --out "$WORK/bad4"
grep -o "[0-9.]* MB/s" "$WORK/import_sim.out" | sed 's/^/import speed, simulated bag: /'
[ "$failures" -eq 0 ] || exit 1
echo "import_cli: ok"
