# Shared by the regression scripts: the binary, the data root, a scratch folder, checks.
set -euo pipefail
HEADWAY=$1
SOURCE_DIR=$2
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

finish() {
  if [ "$failures" -ne 0 ]; then
    echo "$failures check(s) failed"
    exit 1
  fi
  echo "all checks passed"
}
