// Internal: one factory per backend, each defined in its own folder. create_backend() in
// backend.cpp is the only caller.
#pragma once

#include <memory>

#include "ratslam/engine/backend.hpp"

namespace ratslam::engine {

std::unique_ptr<ComputeBackend> create_reference_backend();                   // reference/
std::unique_ptr<ComputeBackend> create_cpu_backend(const BackendOptions& o);  // cpu/
//! Throws BackendUnavailable if no usable Vulkan device (or no loader/driver) is present.
//! If prefer_gpu_only, a CPU-type device (lavapipe) is rejected too.
std::unique_ptr<ComputeBackend> create_vulkan_backend(const BackendOptions& o,
                                                      bool prefer_gpu_only);  // vulkan/

}  // namespace ratslam::engine
