// Internal: what the chunked device stores (sad_match.cpp, gist_distance.cpp) share: the upload
// batch size, the chunk arithmetic and the debug names of their per-chunk buffers.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace ratslam::engine::vulkan {

//! Bytes uploaded per staging copy when templates are appended or restored.
inline constexpr VkDeviceSize kStagingBytes = 16u << 20;

inline std::uint64_t ceil_div(std::uint64_t a, std::uint64_t b) { return (a + b - 1) / b; }

//! "<kernel>.<role>[<chunk>]", the name a chunk's buffer carries in validation messages.
inline std::string chunk_buffer_name(const char* kernel, const char* role, std::size_t chunk) {
  return std::string(kernel) + "." + role + "[" + std::to_string(chunk) + "]";
}

}  // namespace ratslam::engine::vulkan
