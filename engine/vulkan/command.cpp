#include "vulkan/command.hpp"

#include <algorithm>

#include "vulkan/pipeline.hpp"

namespace ratslam::engine::vulkan {

CommandStream::CommandStream(Context& context) : context_(&context) {
  VkDevice device = context.device();
  VkCommandPoolCreateInfo pool{};
  pool.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
  pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pool.queueFamilyIndex = context.queue_family();
  RATSLAM_VK_CHECK(vkCreateCommandPool(device, &pool, nullptr, &pool_));
  try {
    VkCommandBufferAllocateInfo allocate{};
    allocate.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    allocate.commandPool = pool_;
    allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    allocate.commandBufferCount = 1;
    RATSLAM_VK_CHECK(vkAllocateCommandBuffers(device, &allocate, &commands_));
    VkFenceCreateInfo fence{};
    fence.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    RATSLAM_VK_CHECK(vkCreateFence(device, &fence, nullptr, &fence_));
  } catch (...) {
    vkDestroyCommandPool(device, pool_, nullptr);
    throw;
  }
}

CommandStream::~CommandStream() {
  vkDestroyFence(context_->device(), fence_, nullptr);
  vkDestroyCommandPool(context_->device(), pool_, nullptr);  // frees the command buffer
}

VkCommandBuffer CommandStream::begin() {
  RATSLAM_VK_CHECK(vkResetCommandBuffer(commands_, 0));
  VkCommandBufferBeginInfo info{};
  info.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  info.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  RATSLAM_VK_CHECK(vkBeginCommandBuffer(commands_, &info));
  return commands_;
}

void CommandStream::submit_and_wait() {
  RATSLAM_VK_CHECK(vkEndCommandBuffer(commands_));
  context_->submit_and_wait(commands_, fence_);
}

void copy_buffer(VkCommandBuffer cmd, const Buffer& source, VkDeviceSize source_offset,
                 const Buffer& target, VkDeviceSize target_offset, VkDeviceSize bytes) {
  if (bytes == 0) return;
  // What crosses the host-device boundary (host-visible staging in, read-back memory out).
  if (Context* context = source.context()) {
    if (source.use() == MemoryUse::kUpload && target.use() != MemoryUse::kUpload)
      context->host_to_device_bytes += bytes;
    if (target.use() == MemoryUse::kReadback && source.use() != MemoryUse::kReadback)
      context->device_to_host_bytes += bytes;
  }
  const VkBufferCopy region{source_offset, target_offset, bytes};
  vkCmdCopyBuffer(cmd, source.handle(), target.handle(), 1, &region);
}

void fill_buffer(VkCommandBuffer cmd, const Buffer& target, VkDeviceSize offset, VkDeviceSize bytes,
                 std::uint32_t value) {
  if (bytes == 0) return;
  vkCmdFillBuffer(cmd, target.handle(), offset, bytes, value);
}

void memory_barrier(VkCommandBuffer cmd, VkPipelineStageFlags src_stage, VkAccessFlags src_access,
                    VkPipelineStageFlags dst_stage, VkAccessFlags dst_access) {
  VkMemoryBarrier barrier{};
  barrier.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
  barrier.srcAccessMask = src_access;
  barrier.dstAccessMask = dst_access;
  vkCmdPipelineBarrier(cmd, src_stage, dst_stage, 0, 1, &barrier, 0, nullptr, 0, nullptr);
}

void dispatch_sliced(VkCommandBuffer cmd, const ComputePipeline& pipeline, std::uint64_t groups,
                     std::uint32_t groups_y) {
  Context& context = pipeline.context();
  const std::uint32_t max_groups = context.limits().max_groups;
  for (std::uint64_t base = 0; base < groups; base += max_groups) {
    const auto slice =
        static_cast<std::uint32_t>(std::min<std::uint64_t>(max_groups, groups - base));
    const auto group_base = static_cast<std::uint32_t>(base);
    vkCmdPushConstants(cmd, pipeline.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(group_base),
                       &group_base);
    vkCmdDispatch(cmd, slice, groups_y, 1);
    ++context.dispatch_count;
  }
}

}  // namespace ratslam::engine::vulkan
