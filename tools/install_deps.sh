#!/usr/bin/env bash
# Installs the Debian packages ratslam needs to build and test, skipping those already present
# (so a machine that has them all needs no network). Run as root. docs/dependencies.md says
# why each package is there.
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config
  libopencv-dev libtbb-dev libeigen3-dev
  libcli11-dev nlohmann-json3-dev libspdlog-dev libfftw3-dev libsqlite3-dev libceres-dev libhnswlib-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libvulkan-dev glslc mesa-vulkan-drivers vulkan-validationlayers
  librosbag-storage-dev libsensor-msgs-dev libnav-msgs-dev libroscpp-core-dev libfastcdr-dev
  libfastrtps-dev cyclonedds-dev cyclonedds-tools
  pybind11-dev python3-dev python3-numpy python3-pytest python3-distributed
  chromium
  opencv-data
  libx11-dev xvfb xauth
  clang libclang-rt-14-dev lld
  clang-format clang-tidy
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
