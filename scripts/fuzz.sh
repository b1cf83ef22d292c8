#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang-14, libclang-rt-14-dev) in build-fuzz/ and runs each for
# a bounded time on a corpus seeded from real files (../shared/data and the tests' own inputs).
#   scripts/fuzz.sh [SECONDS_PER_READER]   (default 60)
# Prints executions per reader; exits non-zero when any harness found a crash (saved as
# build-fuzz/crash-<reader>-*).
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-60}
DATA=${HEADWAY_DATA:-../shared/data}
for p in clang-14 libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || {
    SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
    $SUDO apt-get install -y -qq --no-install-recommends "$p"; }
done
CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHEADWAY_FUZZ=ON -DHEADWAY_BUILD_TESTS=OFF >/dev/null
readers="tum imagelist g2o carmen lasertxt features matches mapyaml pgm image pcd camera obstacles config"
targets=""
for r in $readers; do targets="$targets fuzz_$r"; done
cmake --build build-fuzz -j "$(nproc)" --target $targets
seed() {  # seed READER FILES...
  local dir=build-fuzz/corpus/$1
  shift
  mkdir -p "$dir"
  for f in "$@"; do [ -f "$f" ] && head -c 20000 "$f" >"$dir/$(basename "$f")" || true; done
}
seed tum "$DATA"/rgbd/*/groundtruth.txt
seed imagelist "$DATA"/rgbd/*/rgb.txt
seed g2o "$DATA"/g2o/intel.g2o "$DATA"/g2o/sphere2500.g2o
seed carmen
{ zcat "$DATA"/laser/aces-corrected.log.gz 2>/dev/null || true; } | head -c 20000 \
  >build-fuzz/corpus/carmen/aces.log || true
seed lasertxt
printf '0.0 -1.5708 0.0174533 0.1 30 3 1.0 2.0 30\n' >build-fuzz/corpus/lasertxt/one.txt
seed features
seed matches
seed mapyaml
printf 'image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n' >build-fuzz/corpus/mapyaml/map.yaml
seed pgm
printf 'P5\n2 2\n255\n\x00\x7f\xcd\xfe' >build-fuzz/corpus/pgm/map.pgm
seed image "$(ls "$DATA"/tum/*/rgb/*.png 2>/dev/null | head -1)" \
  "$(ls "$DATA"/rgbd/7scenes*/rgb/* 2>/dev/null | head -1)" \
  "$(ls "$DATA"/rgbd/7scenes*/depth/* 2>/dev/null | head -1)"
printf 'P6\n2 1\n255\n\x00\x7f\xcd\xfe\x10\x20' >build-fuzz/corpus/image/two.ppm
seed pcd tests/unit/io/data/pcl_written.pcd
seed camera datasets/*.yaml
printf 'fx: 517.3\nfy: 516.5\ncx: 318.6\ncy: 255.3\ndepth_scale: 5000\nwidth: 640\nheight: 480\ndistortion: [0.26, -0.95, 0, 0, 1.16]\n' >build-fuzz/corpus/camera/camera.yaml
seed obstacles
printf -- '- id: a\n  radius: 0.3\n  position: [1, 2]\n  appear: 5\n  vanish: 9\n  velocity: [0, 0]\n' >build-fuzz/corpus/obstacles/o.yaml
seed config
printf 'stage:\n  a: 1.5\n  b: 2\n  c: true\n  d: text\n  e: [1, 2]\n' >build-fuzz/corpus/config/c.yaml
found=0
for r in $readers; do
  log=build-fuzz/fuzz_$r.log
  build-fuzz/tests/fuzz/fuzz_$r build-fuzz/corpus/$r -max_total_time="$SECONDS_EACH" -timeout=10 \
    -rss_limit_mb=4096 -artifact_prefix="build-fuzz/crash-$r-" >"$log" 2>&1 || found=1
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)
  [ -n "$execs" ] || execs=$(grep -oE '#[0-9]+' "$log" | tail -1 | tr -d '#')
  crashed=""
  if grep -qE '^==[0-9]+==ERROR|SUMMARY: (Address|Undefined)|deadly signal|Test unit written' "$log"; then
    crashed=", CRASH (see $log)"
    found=1
  fi
  echo "fuzz: $r: ${execs:-?} executions in ${SECONDS_EACH} s$crashed"
done
exit $found
