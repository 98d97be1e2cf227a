// ComputePipeline: a compute pipeline built from one embedded shader (kernels.hpp) with its
// specialisation constants (ids 0, 1, ... in order; id 0 is always the workgroup size x), a
// push-constant block and `binding_count` storage-buffer bindings in set 0; and the descriptor
// sets that bind buffers to it, allocated afresh for each recording.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "vulkan/buffer.hpp"
#include "vulkan/context.hpp"
#include "vulkan/kernels.hpp"

namespace ratslam::engine::vulkan {

class ComputePipeline {
 public:
  ComputePipeline(Context& context, Kernel kernel, const std::vector<std::uint32_t>& spec,
                  std::uint32_t binding_count, std::uint32_t push_bytes);
  ~ComputePipeline();
  ComputePipeline(const ComputePipeline&) = delete;
  ComputePipeline& operator=(const ComputePipeline&) = delete;

  Context& context() const { return *context_; }
  VkPipelineLayout layout() const { return layout_; }

  //! Frees every descriptor set handed out since the last call; call before recording, once
  //! the previous submission has completed.
  void reset_sets();
  //! A descriptor set binding `buffers` (whole buffers) to bindings 0, 1, ... in order.
  VkDescriptorSet make_set(std::initializer_list<const Buffer*> buffers);
  //! Binds the pipeline and `set`, and pushes `bytes` of push constants at offset 0.
  void bind(VkCommandBuffer cmd, VkDescriptorSet set, const void* push, std::uint32_t bytes) const;

 private:
  void add_pool();
  void release();

  Context* context_;
  std::string name_;
  std::uint32_t binding_count_;
  VkShaderModule module_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  std::vector<VkDescriptorPool> pools_;
  std::size_t current_pool_ = 0;
  std::uint32_t sets_in_pool_ = 0;
};

}  // namespace ratslam::engine::vulkan
