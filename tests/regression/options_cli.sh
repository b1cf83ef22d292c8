# Option precedence for every command that takes --config: defaults < config file < flags,
# wherever --config stands on the command line (issue 12, case 7). Read back with --dump-config.
source "$(dirname "$0")/common.sh"
# check NAME EXPECTED_LINE ARGS...: --dump-config's output has the line.
check() {
  local name=$1 want=$2
  shift 2
  "$HEADWAY" "$@" --dump-config >"$WORK/dump.txt" 2>&1 || { fail "$name: exit $?"; return; }
  grep -qx -- "$want" "$WORK/dump.txt" || fail "$name: no '$want' in $(tr '\n' ' ' <"$WORK/dump.txt" | cut -c1-200)"
}
printf 'extract:\n  features: 2000\n  levels: 4\n' >"$WORK/extract.yaml"
check "extract flag after config" "  features: 500" extract --config "$WORK/extract.yaml" --features 500
check "extract flag before config" "  features: 500" extract --features 500 --config "$WORK/extract.yaml"
check "extract config over default" "  levels: 4" extract --features 500 --config "$WORK/extract.yaml"
check "extract default" "  features: 1000" extract
printf 'match:\n  window: 5\n' >"$WORK/match.yaml"
check "match --window" "  window: 2" match --window 2 --config "$WORK/match.yaml"
check "match config" "  window: 5" match --config "$WORK/match.yaml"
printf 'optimize:\n  max_iterations: 7\n' >"$WORK/optimize.yaml"
check "optimize --max-iterations" "  max_iterations: 40" optimize --max-iterations 40 --config "$WORK/optimize.yaml"
check "optimize config" "  max_iterations: 7" optimize --config "$WORK/optimize.yaml"
printf 'costmap:\n  inflation_radius: 1.5\n' >"$WORK/costmap.yaml"
check "costmap --inflation-radius" "  inflation_radius: 2.5" costmap --inflation-radius 2.5 --config "$WORK/costmap.yaml"
printf 'grid:\n  resolution: 0.1\n' >"$WORK/grid.yaml"
check "grid --resolution" "  resolution: 0.02" grid --resolution 0.02 --config "$WORK/grid.yaml"
printf 'octree:\n  max_range: 3\n' >"$WORK/octree.yaml"
check "octree --max-range" "  max_range: 6" octree --max-range 6 --config "$WORK/octree.yaml"
printf 'odometry:\n  seed: 9\n' >"$WORK/odometry.yaml"
check "odometry --seed" "  seed: 3" odometry --seed 3 --config "$WORK/odometry.yaml"
printf 'loopclose:\n  alpha: 0.7\n' >"$WORK/loopclose.yaml"
check "loopclose --alpha" "  alpha: 0.2" loopclose --alpha 0.2 --config "$WORK/loopclose.yaml"
printf 'plan:\n  global:\n    astar: false\n' >"$WORK/plan.yaml"
check "plan --astar" "    astar: true" plan --astar --config "$WORK/plan.yaml"
# A bad config still fails with its file and line, whatever the flags.
printf 'extract:\n  featurez: 3\n' >"$WORK/bad.yaml"
expect_exit 1 "bad.yaml:2" "$HEADWAY" extract --features 500 --config "$WORK/bad.yaml" --dump-config
# A negative cache size is a usage error before anything runs (it once wrapped to 2^64 - 5).
expect_exit 2 "depth-cache" "$HEADWAY" run "$WORK" --out "$WORK/no_ws" --depth-cache -5
[ ! -e "$WORK/no_ws" ] || fail "run --depth-cache -5 created its workspace"
# So is a negative seed or count, which unsigned options once took as 2^64 - 1.
expect_exit 2 "must be a number >= 0" "$HEADWAY" simulate --preset small --out "$WORK/no_seq" --seed -1
expect_exit 2 "must be a number >= 0" "$HEADWAY" batch /dev/null --jobs -2
[ ! -e "$WORK/no_seq" ] || fail "simulate --seed -1 created its folder"
finish
