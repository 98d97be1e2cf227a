// Vulkan backend diagnostics: which device it runs on, the limits it works within and what the
// validation layer reported. For tests, benchmarks and `--backend` reporting; no Vulkan types.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "ratslam/engine/backend.hpp"

namespace ratslam::engine {

struct VulkanDiagnostics {
  std::string device_name;            //!< VkPhysicalDeviceProperties::deviceName
  bool validation_enabled = false;    //!< VK_LAYER_KHRONOS_validation + messenger active
  std::size_t validation_errors = 0;  //!< error messages so far (each also threw VulkanError)
  std::size_t validation_warnings = 0;
  std::uint64_t max_buffer_bytes = 0;          //!< effective: device limit or lower override
  std::uint32_t max_groups = 0;                //!< effective workgroups per dispatch along x
  std::uint32_t local_size = 0;                //!< workgroup size x of every kernel
  std::uint64_t device_storage_range = 0;      //!< maxStorageBufferRange, bytes
  std::uint64_t device_max_allocation = 0;     //!< maxMemoryAllocationSize, bytes
  std::uint32_t device_max_group_count_x = 0;  //!< maxComputeWorkGroupCount[0]
  std::uint64_t dispatches = 0;                //!< vkCmdDispatch calls recorded so far
  std::uint64_t growth_copies = 0;             //!< buffers grown with a device-side copy so far
};

//! The diagnostics of a Vulkan backend; std::nullopt for any other backend. Limits can be
//! lowered for tests with RATSLAM_VULKAN_MAX_BUFFER_BYTES, RATSLAM_VULKAN_MAX_GROUPS and
//! RATSLAM_VULKAN_LOCAL_SIZE (power of two), read when the backend is created.
std::optional<VulkanDiagnostics> vulkan_diagnostics(const ComputeBackend& backend);

}  // namespace ratslam::engine
