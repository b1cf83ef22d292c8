#!/usr/bin/env bash
# Installs Headway's dependencies from Debian 12's packages (only what is missing, so a second
# run is fast), then configures and builds Release with all cores.
#   scripts/setup.sh [BUILD_DIR]      (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${1:-build}

PACKAGES=(
  build-essential cmake pkg-config git clang-format time
  libeigen3-dev libopencv-dev libpcl-dev libceres-dev libsuitesparse-dev
  mpi-default-dev libpng-dev libjpeg-dev liboctomap-dev octomap-tools libcli11-dev libyaml-cpp-dev libgtest-dev zlib1g-dev
  libdeflate-dev liblzf-dev libflann-dev liblz4-dev libboost-dev
  nlohmann-json3-dev libfmt-dev jq
  librosbag-dev librosbag-storage-dev libsensor-msgs-dev libnav-msgs-dev libtf2-msgs-dev
  libgeometry-msgs-dev libstd-msgs-dev pluginlib-dev libroscpp-core-dev libclass-loader-dev
  libconsole-bridge-dev libboost-filesystem-dev librcpputils-dev librcutils-dev
  libament-index-cpp-dev
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
    "${missing[@]}"
fi

cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD_DIR" -j "$(nproc)"
echo "setup: built $BUILD_DIR/apps/headway"
