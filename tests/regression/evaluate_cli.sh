# headway evaluate end to end: its printed numbers equal those of TUM's evaluate_ate.py and
# evaluate_rpe.py (stored outputs, 6 decimals), and bad input gives one-line errors, exit codes
# and no output files.
source "$(dirname "$0")/common.sh"
require_data tum/reference_eval
REF=$DATA/tum/reference_eval
GT1=$DATA/tum/rgbd_dataset_freiburg1_desk_excerpt9/groundtruth.txt
GT2=$DATA/rgbd/7scenes_0000_0599/groundtruth.txt

# compare OUT REF: every key of REF (but the pair count of another section) within 1.5e-6.
compare() {
  awk -v name="$2" '
    NR == FNR { if (!($1 in got)) got[$1] = $2; next }
    {
      if (!($1 in got)) { print "missing " $1 " for " name; bad = 1; next }
      d = got[$1] - $2; if (d < 0) d = -d
      if (d > 1.5e-6) { print name ": " $1 " " got[$1] " vs TUM " $2; bad = 1 }
    }
    END { exit bad }' "$1" "$2" || fail "numbers differ from $2"
}

run_case() {
  local gt=$1 est=$2 unit=$3 ate=$4 rpe=$5
  "$HEADWAY" evaluate --gt "$gt" --est "$REF/$est" --delta 1 --delta-unit "$unit" \
    --json "$WORK/out.json" --plot "$WORK/ate.png" >"$WORK/all.txt"
  # The ATE block comes first; RPE lines follow the delta line.
  sed -n '1,/^relative_pose_error.delta/p' "$WORK/all.txt" >"$WORK/ate.txt"
  sed -n '/^relative_pose_error.delta/,$p' "$WORK/all.txt" | tail -n +2 >"$WORK/rpe.txt"
  [ -n "$ate" ] && compare "$WORK/ate.txt" "$REF/$ate"
  compare "$WORK/rpe.txt" "$REF/$rpe"
  grep -q '"ate": {"rmse"' "$WORK/out.json" || fail "JSON lacks the ate section"
  grep -q '"rpe": {"trans_rmse"' "$WORK/out.json" || fail "JSON lacks the rpe section"
  [ -s "$WORK/ate.png" ] || fail "no plot written"
}

run_case "$GT1" est_fr1desk_noisy.txt frames ate_fr1desk_noisy.out rpe_f1_fr1desk_noisy.out
run_case "$GT1" est_fr1desk_noisy.txt seconds "" rpe_s1_fr1desk_noisy.out
run_case "$GT2" est_7scenes_0000_0599_open3d.txt frames ate_7scenes_open3d.out \
  rpe_f1_7scenes_open3d.out
echo "evaluate matches evaluate_ate.py / evaluate_rpe.py on 3 reference outputs"

# Relations: made from the reference, evaluated on the reference itself: zero error.
"$HEADWAY" evaluate --gt "$GT2" --make-relations "$WORK/rel.txt" --seed 3 -q
"$HEADWAY" evaluate --est "$GT2" --relations "$WORK/rel.txt" >"$WORK/rel.out"
awk '$1 ~ /^relations\..*_error$/ && ($2 > 1e-6 || $4 > 1e-6) { bad = 1 } END { exit bad }' \
  "$WORK/rel.out" || fail "relation error of the reference against itself is not zero"

# Bad input: one line naming the file (and line), exit 1 (data) or 2 (usage), no outputs.
printf '1 0 0 0 0 0 0 1\n2 0 0 zero 0 0 0 1\n' >"$WORK/bad.txt"
expect_exit 1 "^headway evaluate: .*bad.txt:2: field 4 is not a number" \
  "$HEADWAY" evaluate --gt "$GT1" --est "$WORK/bad.txt" --json "$WORK/bad.json"
[ ! -e "$WORK/bad.json" ] || fail "a JSON file was left after an error"
expect_exit 1 "^headway evaluate: .*/missing.txt: cannot open" \
  "$HEADWAY" evaluate --gt "$WORK/missing.txt" --est "$GT1"
: >"$WORK/empty.txt"
expect_exit 1 "^headway evaluate: .*empty.txt: the estimate has no poses" \
  "$HEADWAY" evaluate --gt "$GT1" --est "$WORK/empty.txt"
printf '1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n3 0 0 0 0 0 0 1\n' >"$WORK/far.txt"
expect_exit 1 "too few to align" "$HEADWAY" evaluate --gt "$GT1" --est "$WORK/far.txt"
expect_exit 2 "delta-unit" "$HEADWAY" evaluate --gt "$GT1" --est "$GT1" --delta-unit parsecs
expect_exit 2 "est" "$HEADWAY" evaluate --gt "$GT1"
expect_exit 2 "" "$HEADWAY" frobnicate
# Endless devices as inputs fail at once (they used to read until the memory ran out).
expect_exit 1 "/dev/zero:1: binary data" timeout 30 "$HEADWAY" evaluate --gt /dev/zero --est "$GT1"
expect_exit 1 "/dev/urandom:[0-9]+: binary data" timeout 30 "$HEADWAY" evaluate --gt /dev/urandom \
  --est "$GT1"
expect_exit 1 "/dev/zero:1: binary data" timeout 30 "$HEADWAY" optimize /dev/zero --out "$WORK/o0"
expect_exit 1 "/dev/zero:1: binary data" timeout 30 "$HEADWAY" grid /dev/zero --out "$WORK/g0"
expect_exit 1 "/dev/zero: binary data" timeout 30 "$HEADWAY" costmap /dev/zero --out "$WORK/c0"
# Issue 12, cases 8 and 9: a UTF-8 byte order mark is accepted; a finite but absurd number, a
# negative delta are refused.
printf '\xEF\xBB\xBF' >"$WORK/bom.txt"
cat "$GT1" >>"$WORK/bom.txt"
"$HEADWAY" evaluate --gt "$GT1" --est "$WORK/bom.txt" >"$WORK/bom.out" ||
  fail "a byte order mark at the start of a trajectory was refused"
grep -v '^#' "$GT1" | awk 'NR == 1 { $2 = "1e300" } { print }' >"$WORK/huge.txt"
expect_exit 1 "huge.txt:1: a position beyond 1e7 m" "$HEADWAY" evaluate --gt "$GT1" --est "$WORK/huge.txt"
expect_exit 2 "delta" "$HEADWAY" evaluate --gt "$GT1" --est "$GT1" --delta -1
# Case 6: an output that exists and is not a regular file is never replaced.
mkfifo "$WORK/fifo"
ln -s "$WORK/target.json" "$WORK/link.json"
echo keep >"$WORK/target.json"
expect_exit 1 "refusing to replace .*fifo" "$HEADWAY" evaluate --gt "$GT1" --est "$GT1" --json "$WORK/fifo"
expect_exit 1 "refusing to replace .*link.json" "$HEADWAY" evaluate --gt "$GT1" --est "$GT1" \
  --json "$WORK/link.json"
[ -p "$WORK/fifo" ] || fail "the FIFO was replaced"
[ -L "$WORK/link.json" ] && [ "$(cat "$WORK/target.json")" = keep ] || fail "the symlink was replaced"
# Case 2: an optimisation that runs out of iterations writes its outputs and exits 3.
if [ -e "$DATA/g2o/intel.g2o" ]; then
  expect_exit 3 "did not converge" "$HEADWAY" optimize "$DATA/g2o/intel.g2o" --out "$WORK/o1" \
    --max-iterations 1 -q
  [ -s "$WORK/o1/optimized.g2o" ] || fail "a non-converged optimisation wrote no optimized.g2o"
  "$HEADWAY" optimize "$DATA/g2o/intel.g2o" --out "$WORK/o2" -q || fail "intel did not converge"
fi
ls -A "$WORK" "$WORK"/o1 | grep -q '\.tmp' && fail "temporary files left behind"
finish
