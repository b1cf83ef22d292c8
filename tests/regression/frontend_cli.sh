# extract -> match -> odometry end to end on real data, with regression bounds (measured values
# are in docs/odometry.md): TUM fr1/desk excerpt RPE per frame, 7-Scenes ATE; bad input.
source "$(dirname "$0")/common.sh"
require_data tum/rgbd_dataset_freiburg1_desk_excerpt9
TUM=$DATA/tum/rgbd_dataset_freiburg1_desk_excerpt9
SEVEN=$DATA/rgbd/7scenes_0000_0599

run_frontend() {  # SEQ WS [match options]
  local seq=$1 ws=$2
  shift 2
  "$HEADWAY" extract "$seq" --out "$ws" -q
  "$HEADWAY" match "$ws" -q "$@"
  "$HEADWAY" odometry "$ws"
}

# value KEY FILE: the number after KEY in evaluate's text output.
value() { awk -v k="$1" '$1 == k { print $2; exit }' "$2"; }
below() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a < b) }'; }

run_frontend "$TUM" "$WORK/tum"
"$HEADWAY" evaluate --gt "$TUM/groundtruth.txt" --est "$WORK/tum/odometry.txt" --delta 1 \
  --delta-unit frames >"$WORK/tum.txt"
t=$(value translational_error.rmse "$WORK/tum.txt")
r=$(value rotational_error.rmse "$WORK/tum.txt")
echo "TUM fr1/desk excerpt: RPE per frame $t m, $r deg"
below "$t" 0.01 || fail "TUM RPE translation $t m >= 1 cm"
below "$r" 1.0 || fail "TUM RPE rotation $r deg >= 1 deg"
for f in manifest.yaml features.hwf matches.hwm odometry.txt keyframes.txt graph.g2o \
  odometry_summary.txt; do
  [ -s "$WORK/tum/$f" ] || fail "missing $f"
done
grep -q "odometry:" "$WORK/tum/manifest.yaml" || fail "manifest lacks the odometry stage"

if [ -d "$SEVEN" ]; then
  run_frontend "$SEVEN" "$WORK/seven"
  "$HEADWAY" evaluate --gt "$SEVEN/groundtruth.txt" --est "$WORK/seven/odometry.txt" --delta 1 \
    --delta-unit frames >"$WORK/seven.txt"
  ate=$(value absolute_translational_error.rmse "$WORK/seven.txt")
  rpe=$(value translational_error.rmse "$WORK/seven.txt")
  echo "7-Scenes 0-599: ATE $ate m, RPE per frame $rpe m"
  # camera.yaml gives the depth pinhole only: extract estimates the unregistered colour
  # camera's focal length from the frames (measured 528.9 px; ATE 0.0264 m with the window
  # refinement, 0.0248 m without: the issue's aim is 0.03 m; 0.0431 m with the depth pinhole).
  # The literature's 525 px within 1 %.
  fx=$(awk '$1 == "color_fx:" { print $2; exit }' "$WORK/seven/manifest.yaml")
  [ -n "$fx" ] || fail "extract did not find 7-Scenes colour unregistered"
  below 519.75 "$fx" && below "$fx" 530.25 ||
    fail "estimated colour focal $fx px outside 525 px +- 1 % [519.75, 530.25]"
  below "$ate" 0.03 || fail "7-Scenes ATE $ate m above 0.03 m"
  below "$rpe" 0.006 || fail "7-Scenes RPE $rpe m above the regression bound 0.006"

  # The same frames with the colour camera's own pinhole given (Kinect v1 colour focal 525 px):
  # a copy of the sequence whose camera.yaml says so, and nothing is estimated.
  # Measured 0.0283 m ATE with the window refinement (0.0233 m without: docs/odometry.md).
  mkdir -p "$WORK/seven_color"
  for f in rgb depth rgb.txt depth.txt groundtruth.txt; do
    ln -s "$SEVEN/$f" "$WORK/seven_color/$f"
  done
  { cat "$SEVEN/camera.yaml"; printf 'color_fx: 525\ncolor_fy: 525\ncolor_cx: 320\ncolor_cy: 240\n'; } \
    >"$WORK/seven_color/camera.yaml"
  run_frontend "$WORK/seven_color" "$WORK/seven_color_ws" >/dev/null
  "$HEADWAY" evaluate --gt "$SEVEN/groundtruth.txt" --est "$WORK/seven_color_ws/odometry.txt" \
    >"$WORK/seven_color.txt"
  ate_color=$(value absolute_translational_error.rmse "$WORK/seven_color.txt")
  echo "7-Scenes 0-599 with the colour pinhole: ATE $ate_color m"
  below "$ate_color" 0.03 || fail "7-Scenes ATE with the colour pinhole $ate_color m above 0.03"
  grep -q "color_fx: 525$" "$WORK/seven_color_ws/manifest.yaml" ||
    fail "the workspace manifest lost the colour pinhole"
fi

# Bad input: a missing depth image, a features file of another version, no workspace.
mkdir -p "$WORK/broken" && cp -r "$TUM"/rgb "$TUM"/rgb.txt "$TUM"/depth.txt "$WORK/broken/"
mkdir -p "$WORK/broken/depth"
mv "$WORK/broken" "$WORK/fr1_broken"
expect_exit 1 "^headway extract: .*depth.txt:[0-9]+: image depth/.* does not exist" \
  "$HEADWAY" extract "$WORK/fr1_broken" --out "$WORK/ws_broken"
printf 'HWFEAT\0\1\7\0\0\0\0\0\0\0\0\0\0\0' >"$WORK/tum/features.hwf"
expect_exit 1 "features.hwf:byte 12: format version 7" "$HEADWAY" match "$WORK/tum"
expect_exit 1 "manifest.yaml: missing: run .headway extract" "$HEADWAY" odometry "$WORK/none"
# Issue 12, case 9: matches of an earlier extract are refused, not read as the new one's.
"$HEADWAY" extract "$TUM" --out "$WORK/stale" -q
"$HEADWAY" match "$WORK/stale" -q
"$HEADWAY" extract "$TUM" --out "$WORK/stale" --features 600 -q
expect_exit 1 "matches.hwm: was made from an earlier features.hwf" "$HEADWAY" odometry "$WORK/stale"
# Case 9: images whose size differs from camera.yaml's width and height.
mkdir -p "$WORK/resized"
cp -r "$TUM"/rgb "$TUM"/depth "$TUM"/rgb.txt "$TUM"/depth.txt "$WORK/resized/"
printf 'fx: 517.3\nfy: 516.5\ncx: 318.6\ncy: 255.3\nwidth: 320\nheight: 240\n' >"$WORK/resized/camera.yaml"
expect_exit 1 "is 640x480 pixels, camera.yaml says 320x240" "$HEADWAY" extract "$WORK/resized" \
  --out "$WORK/ws_resized"
# Case 8: a width no camera has is refused with its line, not an allocation error.
printf 'fx: 517.3\nfy: 516.5\ncx: 318.6\ncy: 255.3\nwidth: 99999999999\nheight: 480\n' >"$WORK/resized/camera.yaml"
expect_exit 1 "camera.yaml:5: 'width' must be 1..32768" "$HEADWAY" extract "$WORK/resized" \
  --out "$WORK/ws_resized"
finish
