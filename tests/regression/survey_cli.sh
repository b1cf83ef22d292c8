# The survey outputs end to end on a small simulated roadway cut with exact truth (equipment,
# conveyor and loose rocks off; roof bolts and the cable tray on), the issue's two segments: 0.25 m
# over-break on the left wall from chainage 6 to 9 and 0.15 m under-break in the roof from 13 to
# 15, driven at 0.8 m/s, the camera at 6 Hz. (The camera first sees the walls 5.5 m ahead of the start.) `run` profiles at
# the poses it estimates; `octree --poses groundtruth.txt` and `profile` at the true ones. Then
# the LAS/PLY export read back (header fields by their offsets) and bad input.
source "$(dirname "$0")/common.sh"
cat >"$WORK/cut.yaml" <<'YAML'
roadway:
  drive_length: 16
  curve_start: 3
  equipment: 0
  conveyor: false
  rocks: 0
  overbreak: [{from: 6.0, to: 9.0, side: left, depth: 0.25}, {from: 13.0, to: 15.0, side: roof, depth: -0.15}]
motion:
  speed: 0.8
camera:
  rate: 6
YAML
"$HEADWAY" simulate --preset small --config "$WORK/cut.yaml" --out "$WORK/seq" -q
grep -q "overbreak" "$WORK/seq/sim.yaml" || fail "sim.yaml does not record the cuts"

# check_profiles CSV TOL AREA: each segment's sections (0.25 m in from its ends) within TOL of
# the cut depth; with AREA=1 their mean area within 10 % of the cut's (the issue asks it at the
# true poses; a single section just past an over-break's start sees less of it: the step hides
# the recess behind it, -23 % measured at 6.5 m); no section 1 m or more outside them beyond
# 0.05 m either way. (At the estimated poses of this 0.8 m/s drive the roof's area measured +13 %:
# a pose error tilts the section.)
check_profiles() {
  awk -F, -v tol="$2" -v area="$3" 'NR == 1 { next }
    { c = $1; over = $6; under = $7; cov = $8 }
    c >= 6.25 && c <= 8.75 {
      n1++; a1 += $4
      if (over < 0.25 - tol || over > 0.25 + tol) { print "left over-break " over " at " c; bad++ } }
    c >= 13.25 && c <= 14.75 {
      n2++; a2 += $5
      if (under < 0.15 - tol || under > 0.15 + tol) { print "roof under-break " under " at " c; bad++ } }
    cov >= 0.5 && (c <= 5.0 || (c >= 10.0 && c <= 12.0) || c >= 16.0) {
      if (over > 0.05 || under > 0.05) { print "break " over "/" under " outside the cuts at " c; bad++ } }
    END {
      if (n1 < 5 || n2 < 3) { print "too few sections in the cuts: " n1 ", " n2; bad++; exit 1 }
      if (area && (a1 / n1 < 0.9 * 0.875 || a1 / n1 > 1.1 * 0.875)) { print "left area " a1 / n1; bad++ }
      if (area && (a2 / n2 < 0.9 * 0.675 || a2 / n2 > 1.1 * 0.675)) { print "roof area " a2 / n2; bad++ }
      printf "segments: left %d sections, mean area %.3f m2 (0.875); roof %d, %.3f m2 (0.675)\n", n1, a1 / n1, n2, a2 / n2
      exit bad > 0 }' "$1" ||
    fail "profiles in $1 off the cut (tolerance $2 m)"
}

# At the poses `run` estimates (profile runs after octree when the sequence has roadway.yaml).
"$HEADWAY" run "$WORK/seq" --out "$WORK/ws" -q
[ "$(stage_status "$WORK/ws/report.json" profile)" = ran ] || fail "run did not profile"
for f in profiles.csv profiles_summary.txt profiles.svg deviation.ply; do
  [ -s "$WORK/ws/$f" ] || fail "run left no $f"
done
head -1 "$WORK/ws/profiles.csv" | grep -q "^chainage_m,design_area_m2,measured_area_m2,overbreak_area_m2,underbreak_area_m2,max_overbreak_m,max_underbreak_m,coverage" ||
  fail "profiles.csv columns"
grep -q "overbreak_runs:" "$WORK/ws/profiles_summary.txt" || fail "no over-break runs in the summary"
check_profiles "$WORK/ws/profiles.csv" 0.05 0
cp "$WORK/ws/profiles.csv" "$WORK/estimated.csv"

# At the true poses.
"$HEADWAY" octree "$WORK/ws" --poses "$WORK/seq/groundtruth.txt" -q
"$HEADWAY" profile "$WORK/ws" >"$WORK/profile.out"
cat "$WORK/profile.out"
check_profiles "$WORK/ws/profiles.csv" 0.03 1
grep -q "side: left_wall" "$WORK/ws/profiles_summary.txt" || fail "the over-break is not on the left wall"
grep -q "side: roof" "$WORK/ws/profiles_summary.txt" || fail "the under-break is not in the roof"

# Export: LAS 1.4 format 7 and PLY, same point count as cloud.pcd.
"$HEADWAY" export "$WORK/ws" --las "$WORK/cloud.las" --ply "$WORK/cloud.ply" -q
points=$(awk '$1 == "cloud_points:" { print $2 }' "$WORK/ws/octree_summary.txt")
[ "$(head -c 4 "$WORK/cloud.las")" = LASF ] || fail "no LAS signature"
[ "$(od -An -t u1 -j 24 -N 2 "$WORK/cloud.las" | tr -s ' ')" = " 1 4" ] || fail "not LAS 1.4"
[ "$(od -An -t u1 -j 104 -N 1 "$WORK/cloud.las" | tr -d ' ')" = 7 ] || fail "not point format 7"
[ "$(od -An -t u8 -j 247 -N 8 "$WORK/cloud.las" | tr -d ' ')" = "$points" ] ||
  fail "LAS point count differs from cloud.pcd's $points"
grep -aq "^element vertex $points$" "$WORK/cloud.ply" || fail "PLY vertex count differs"

# In the mine survey frame: control points of a known shift (512000, 4123000, 800) m, so `pose
# --control` fits it and `export` (frame auto) writes the LAS there; `--frame map` keeps the map.
printf '0 0 0 512000 4123000 800\n10 0 0 512010 4123000 800\n0 10 0 512000 4123010 800\n0 0 5 512000 4123000 805\n' >"$WORK/control.txt"
"$HEADWAY" pose "$WORK/ws" --control "$WORK/control.txt" -q
grep -q "^T_mine_map: \[512000.000000, 4123000.000000, 800.000000," "$WORK/ws/control_fit.txt" ||
  fail "control_fit.txt has no T_mine_map of the shift: $(cat "$WORK/ws/control_fit.txt")"
"$HEADWAY" export "$WORK/ws" --las "$WORK/mine.las" >"$WORK/export.out"
grep -q "mine frame" "$WORK/export.out" || fail "export did not use the mine frame"
min_x=$(od -An -t f8 -j 187 -N 8 "$WORK/mine.las" | tr -d ' ')
awk -v x="$min_x" 'BEGIN { exit !(x > 511990 && x < 512010) }' || fail "mine LAS min x $min_x"
"$HEADWAY" export "$WORK/ws" --las "$WORK/map.las" --frame map -q
min_x=$(od -An -t f8 -j 187 -N 8 "$WORK/map.las" | tr -d ' ')
awk -v x="$min_x" 'BEGIN { exit !(x > -10 && x < 0) }' || fail "map LAS min x $min_x"

# Bad input: one line naming the file, exit 1, nothing half written.
expect_exit 1 "none.yaml: cannot open" "$HEADWAY" profile "$WORK/ws" --design "$WORK/none.yaml"
"$HEADWAY" extract "$WORK/seq" --out "$WORK/bare" -q 2>/dev/null || true
expect_exit 1 "cloud.pcd.*missing" "$HEADWAY" profile "$WORK/bare"
expect_exit 1 "--las|--ply" "$HEADWAY" export "$WORK/ws"
printf 'roadway:\n  overbreak: [{from: 3, to: 2, side: left, depth: 0.2}]\n' >"$WORK/bad.yaml"
expect_exit 1 "to must exceed from" "$HEADWAY" simulate --preset small --config "$WORK/bad.yaml" --out "$WORK/bad"
printf 'roadway:\n  overbreak: [{from: 1, to: 2, side: wall, depth: 0.2}]\n' >"$WORK/bad2.yaml"
expect_exit 1 "side is left, right, roof or floor" "$HEADWAY" simulate --preset small --config "$WORK/bad2.yaml" --out "$WORK/bad"
[ "$failures" -eq 0 ] || exit 1
echo "survey_cli: ok"
