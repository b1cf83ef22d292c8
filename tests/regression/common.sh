# Shared by the regression scripts: the binary, the data root, a scratch folder, checks.
set -euo pipefail
HEADWAY=$1
SOURCE_DIR=$2
BASELINE_TOOL=${3:-}
DATA=${HEADWAY_DATA:-$SOURCE_DIR/../shared/data}
WORK=$(mktemp -d)
trap '[ -n "${KEEP_WORK:-}" ] || rm -rf "$WORK"' EXIT
failures=0

require_data() {
  if [ ! -e "$DATA/$1" ]; then
    echo "SKIP: real data not found: $DATA/$1 (set HEADWAY_DATA to the shared data folder)"
    exit 77
  fi
}

fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

# expect_exit CODE PATTERN CMD...: CMD exits with CODE and its stderr matches PATTERN.
expect_exit() {
  local code=$1 pattern=$2
  shift 2
  local rc=0
  "$@" >"$WORK/out" 2>"$WORK/err" || rc=$?
  if [ "$rc" -ne "$code" ]; then
    fail "exit $rc (expected $code): $*"
    cat "$WORK/err"
  elif ! grep -qE -- "$pattern" "$WORK/err"; then
    fail "stderr does not match '$pattern': $*"
    cat "$WORK/err"
  fi
}

# stage_status REPORT STAGE: the stage's status in a run's report.json.
stage_status() {
  jq -r --arg s "$2" '.stages[] | select(.name == $s) | .status' "$1"
}

# metric NAME VALUE: records a metric for compare_baseline.
metric() {
  echo "$1 $2" >>"$WORK/metrics.txt"
}

# Compares the recorded metrics with tests/regression/baseline.json (a table; fails on regression).
compare_baseline() {
  [ -n "$BASELINE_TOOL" ] || { echo "(no baseline tool given: metrics not compared)"; return 0; }
  "$BASELINE_TOOL" "$WORK/metrics.txt" "$SOURCE_DIR/tests/regression/baseline.json" ||
    fail "a metric regressed against tests/regression/baseline.json"
}

finish() {
  if [ "$failures" -ne 0 ]; then
    echo "$failures check(s) failed"
    exit 1
  fi
  echo "all checks passed"
}
