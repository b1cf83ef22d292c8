# headway simulate end to end: the `small` preset's sequence, its odometry's drift as designed,
# the config round trip, and clear errors.
source "$(dirname "$0")/common.sh"
SEQ=$WORK/small

"$HEADWAY" simulate --preset small --out "$SEQ" >"$WORK/sim.txt"
cat "$WORK/sim.txt"
for f in rgb.txt depth.txt groundtruth.txt camera.yaml laser.txt odom.txt roadway.yaml \
  obstacles.yaml body_groundtruth.txt body_pose_truth.csv sim.yaml; do
  [ -s "$SEQ/$f" ] || fail "missing $f"
done
frames=$(grep -vc '^#' "$SEQ/rgb.txt")
pngs=$(ls "$SEQ/rgb" | wc -l)
[ "$frames" -ge 300 ] && [ "$frames" -le 380 ] || fail "small preset has $frames frames, expected ~330"
[ "$pngs" -eq "$frames" ] || fail "$pngs colour images for $frames listed frames"
ls -A "$WORK" | grep -q partial && fail "temporary folder left behind"

# The track odometry drifts about 3 % (its scale error) and 0.3 deg/m (its heading drift).
"$HEADWAY" evaluate --gt "$SEQ/body_groundtruth.txt" --est "$SEQ/odom.txt" --delta 1 \
  --delta-unit metres >"$WORK/odom.txt"
awk '$1 == "drift.1m" { if ($2 < 1.5 || $2 > 4.5 || $4 < 0.1 || $4 > 0.6) bad = 1; seen = 1 }
     END { exit (bad || !seen) }' "$WORK/odom.txt" || { fail "odometry drift not as designed"; cat "$WORK/odom.txt"; }

# --dump-config output loads back to the same options.
"$HEADWAY" simulate --preset dark --dump-config >"$WORK/dark.yaml"
"$HEADWAY" simulate --config "$WORK/dark.yaml" --dump-config >"$WORK/dark2.yaml"
cmp -s "$WORK/dark.yaml" "$WORK/dark2.yaml" || fail "--dump-config does not round-trip"

printf 'camera:\n  rate: 10\n  rte: 3\n' >"$WORK/bad.yaml"
expect_exit 1 "^headway simulate: .*bad.yaml:3: unknown key 'camera.rte'" \
  "$HEADWAY" simulate --config "$WORK/bad.yaml" --out "$WORK/never"
[ ! -e "$WORK/never" ] || fail "output written despite a bad config"
mkdir -p "$WORK/mine" && echo keep >"$WORK/mine/file.txt"
expect_exit 1 "not a simulate output" "$HEADWAY" simulate --preset small --out "$WORK/mine"
[ -f "$WORK/mine/file.txt" ] || fail "a foreign folder was touched"
expect_exit 2 "preset" "$HEADWAY" simulate --preset mars --out "$WORK/x"
finish
