#!/usr/bin/env bash
# bench/gpu.sh: build the Vulkan kernels' benchmark alone and print its throughput table, so the
# same figures can be taken on a machine with a real GPU; then, where the whole host builds, the
# lifelong run of the whole system (bench/lifelong_bench.cpp) on vulkan and on cpu to 10,000
# frames. Step 1 finishes in well under 5 minutes; step 2 adds a build of the host (a few minutes
# on 16 cores) and two runs of about a minute each.
#
# Needs on that machine: the Vulkan loader and a driver (ICD) for the GPU, plus, to build:
# cmake (>= 3.20), a C++17 compiler (g++ or clang++), the Vulkan headers (libvulkan-dev) and
# glslc (Debian/Ubuntu: glslc, or the LunarG Vulkan SDK). Nothing else for step 1: no OpenCV,
# TBB, spdlog, GoogleTest or Google Benchmark (RATSLAM_ENGINE_ONLY=ON builds only engine/vulkan/).
# Step 2 needs the host's dependencies (tools/install_deps.sh) and Google Benchmark; without
# them it says so and is skipped. Ninja is used when present, else make.
#
#   bench/gpu.sh [--device NAME|INDEX] [--validation] [--max-n N]   (arguments go to the kernels'
#                bench; the lifelong run takes its Vulkan device from RATSLAM_VULKAN_DEVICE)
#   RATSLAM_GPU_BUILD_DIR=...   build folder (default: build-gpu in the repository root)
#   RATSLAM_GPU_HOST_BUILD_DIR=...  step 2's build folder (default: that folder's name + "-host")
#   RATSLAM_GPU_LIFELONG=0      skip step 2
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${RATSLAM_GPU_BUILD_DIR:-$root/build-gpu}"

missing=()
command -v cmake >/dev/null || missing+=("cmake")
command -v c++ >/dev/null || command -v g++ >/dev/null || command -v clang++ >/dev/null ||
  missing+=("a C++17 compiler (g++)")
command -v glslc >/dev/null || [[ -n "${VULKAN_SDK:-}" && -x "$VULKAN_SDK/bin/glslc" ]] ||
  missing+=("glslc")
if ((${#missing[@]})); then
  echo "bench/gpu.sh: missing: ${missing[*]}" >&2
  echo "  Debian/Ubuntu: apt-get install cmake g++ libvulkan-dev glslc" >&2
  exit 1
fi

generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
jobs="$(nproc 2>/dev/null || echo 4)"

cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DRATSLAM_ENGINE_ONLY=ON >/dev/null
cmake --build "$build" --target vulkan_kernels_bench -j "$jobs" >/dev/null

echo "machine: $(hostname) ($(uname -srm)), $(date -u +%Y-%m-%dT%H:%MZ)"
"$build/vulkan_kernels_bench" "$@"

# Step 2: the whole system's lifelong run (docs/performance.md, "Lifelong run of the whole
# system"), short checkpoints; the same run on cpu beside it, since only ratios of one machine
# compare.
[[ "${RATSLAM_GPU_LIFELONG:-1}" == 0 ]] && exit 0
host_build="${RATSLAM_GPU_HOST_BUILD_DIR:-$build-host}"
mkdir -p "$host_build"
if ! cmake -S "$root" -B "$host_build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DRATSLAM_BUILD_BENCHMARKS=ON -DRATSLAM_BUILD_TESTS=OFF -DRATSLAM_BUILD_PYTHON=OFF \
  >"$host_build/configure.log" 2>&1; then
  echo "bench/gpu.sh: lifelong run skipped: the host does not configure here (its" \
    "dependencies: tools/install_deps.sh); see $host_build/configure.log" >&2
  exit 0
fi
cmake --build "$host_build" --target lifelong_bench -j "$jobs" >/dev/null
for backend in vulkan cpu; do
  "$host_build/bench/lifelong_bench" --backend "$backend" --checkpoints 2000,10000 \
    --window 1000 --store "$host_build/lifelong_$backend.db"
done
