#!/usr/bin/env bash
# bench/gpu.sh: build the Vulkan kernels' benchmark alone and print its throughput table, so the
# same figures can be taken on a machine with a real GPU. Finishes in well under 5 minutes.
#
# Needs on that machine: the Vulkan loader and a driver (ICD) for the GPU, plus, to build:
# cmake (>= 3.20), a C++17 compiler (g++ or clang++), the Vulkan headers (libvulkan-dev) and
# glslc (Debian/Ubuntu: glslc, or the LunarG Vulkan SDK). Nothing else: no OpenCV, TBB, spdlog,
# GoogleTest or Google Benchmark (RATSLAM_ENGINE_ONLY=ON builds only engine/vulkan/).
# Ninja is used when present, else make.
#
#   bench/gpu.sh [--device NAME|INDEX] [--validation] [--max-n N]   (arguments go to the bench)
#   RATSLAM_GPU_BUILD_DIR=...   build folder (default: build-gpu in the repository root)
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
