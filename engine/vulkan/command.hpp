// CommandStream: one command pool, one primary command buffer and one fence, reused for every
// record -> submit -> wait cycle of the store that owns it; plus the few recording helpers the
// kernels share (buffer copy, global memory barrier, dispatch split by the workgroup limit).
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>

#include "vulkan/buffer.hpp"
#include "vulkan/context.hpp"

namespace ratslam::engine::vulkan {

class ComputePipeline;

class CommandStream {
 public:
  explicit CommandStream(Context& context);
  ~CommandStream();
  CommandStream(const CommandStream&) = delete;
  CommandStream& operator=(const CommandStream&) = delete;

  //! Resets the command buffer and begins recording (one-time submit).
  VkCommandBuffer begin();
  //! Ends recording, submits, waits; throws VulkanError on failure or validation errors.
  void submit_and_wait();
  Context& context() const { return *context_; }

 private:
  Context* context_;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkCommandBuffer commands_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
};

//! Records a copy; counts it in the Context's host_to_device_bytes when `source` is an upload
//! buffer, in device_to_host_bytes when `target` is a read-back buffer.
void copy_buffer(VkCommandBuffer cmd, const Buffer& source, VkDeviceSize source_offset,
                 const Buffer& target, VkDeviceSize target_offset, VkDeviceSize bytes);

//! Records a fill of `bytes` bytes at `offset` with the 32-bit `value` (vkCmdFillBuffer): a
//! device-side write, so nothing crosses the host-device boundary.
void fill_buffer(VkCommandBuffer cmd, const Buffer& target, VkDeviceSize offset, VkDeviceSize bytes,
                 std::uint32_t value);

//! A global memory barrier: writes by (src_stage, src_access) become visible to
//! (dst_stage, dst_access).
void memory_barrier(VkCommandBuffer cmd, VkPipelineStageFlags src_stage, VkAccessFlags src_access,
                    VkPipelineStageFlags dst_stage, VkAccessFlags dst_access);

//! Dispatches `groups` x `groups_y` workgroups of the bound pipeline, in slices of at most
//! limits().max_groups along x. The kernel's push constants begin with `uint group_base`; this
//! pushes each slice's base there (bytes 0..3) after the caller pushed the rest.
void dispatch_sliced(VkCommandBuffer cmd, const ComputePipeline& pipeline, std::uint64_t groups,
                     std::uint32_t groups_y = 1);

}  // namespace ratslam::engine::vulkan
