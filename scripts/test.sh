#!/usr/bin/env bash
# Builds Headway (installing what is missing), checks the formatting, and runs every test.
#   scripts/test.sh [BUILD_DIR]      (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${1:-build}

bash scripts/setup.sh "$BUILD_DIR"

echo "test: clang-format check"
mapfile -t sources < <(git ls-files -- '*.cpp' '*.hpp' 2>/dev/null || find apps lib tests -name '*.[ch]pp')
clang-format --dry-run -Werror "${sources[@]}"

echo "test: ctest"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$(nproc)"
