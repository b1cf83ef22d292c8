#!/usr/bin/env bash
# The local planner in closed loop on seeded simulated roadways (COUNT scenarios, default 60;
# SEED, default 1): parked and driving shuttle cars, a person crossing, a pallet. Prints one line
# a scenario and the totals: reached / blocked / no path / collided (must be 0), time to goal
# against the global path's length at the speed limit, band ms per cycle. PICTURES=DIR writes one
# plan picture a scenario. A measurement: it fails only when a collision is found.
# Usage: scripts/bench_navigation.sh [BUILD_DIR]   (after scripts/setup.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
args=(--count "${COUNT:-60}" --seed "${SEED:-1}")
[ -n "${PICTURES:-}" ] && args+=(--pictures "$PICTURES")
"$BUILD/tests/bench/headway_bench_scenarios" "${args[@]}"
