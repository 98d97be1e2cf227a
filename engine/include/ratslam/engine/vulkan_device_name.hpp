// The Vulkan device a user named, and what naming one means for create_backend().
//
// A device is named by BackendOptions::vulkan_device (`--device`) or, when that is empty, by
// $RATSLAM_VULKAN_DEVICE (an index, or part of the device's name). Under BackendKind::kAuto a
// named device must be usable: create_backend() then creates the Vulkan backend on it (lavapipe
// included) or throws BackendUnavailable naming it and the devices there are, instead of
// falling back to the cpu backend, which would hide a typo or a stale environment variable.
// Without a named device kAuto falls back to cpu when there is no Vulkan GPU, in one log line.
#pragma once

#include <string>

#include "ratslam/engine/backend.hpp"

namespace ratslam::engine {

//! options.vulkan_device, else $RATSLAM_VULKAN_DEVICE, else empty (none named).
std::string named_vulkan_device(const BackendOptions& options);

}  // namespace ratslam::engine
