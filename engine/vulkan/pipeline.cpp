#include "vulkan/pipeline.hpp"

namespace ratslam::engine::vulkan {
namespace {
constexpr std::uint32_t kSetsPerPool = 16;
}

ComputePipeline::ComputePipeline(Context& context, Kernel kernel,
                                 const std::vector<std::uint32_t>& spec,
                                 std::uint32_t binding_count, std::uint32_t push_bytes)
    : context_(&context), name_(kernel_code(kernel).name), binding_count_(binding_count) {
  VkDevice device = context.device();
  try {
    const KernelCode& code = kernel_code(kernel);
    VkShaderModuleCreateInfo module{};
    module.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
    module.codeSize = code.word_count * sizeof(std::uint32_t);
    module.pCode = code.words;
    RATSLAM_VK_CHECK(vkCreateShaderModule(device, &module, nullptr, &module_));
    context.set_debug_name(VK_OBJECT_TYPE_SHADER_MODULE, reinterpret_cast<std::uint64_t>(module_),
                           name_);

    std::vector<VkDescriptorSetLayoutBinding> bindings(binding_count);
    for (std::uint32_t i = 0; i < binding_count; ++i)
      bindings[i] = {i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
    VkDescriptorSetLayoutCreateInfo set_layout{};
    set_layout.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
    set_layout.bindingCount = binding_count;
    set_layout.pBindings = bindings.data();
    RATSLAM_VK_CHECK(vkCreateDescriptorSetLayout(device, &set_layout, nullptr, &set_layout_));

    const VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes};
    VkPipelineLayoutCreateInfo layout{};
    layout.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
    layout.setLayoutCount = 1;
    layout.pSetLayouts = &set_layout_;
    layout.pushConstantRangeCount = 1;
    layout.pPushConstantRanges = &push;
    RATSLAM_VK_CHECK(vkCreatePipelineLayout(device, &layout, nullptr, &layout_));

    std::vector<VkSpecializationMapEntry> entries(spec.size());
    for (std::uint32_t i = 0; i < spec.size(); ++i)
      entries[i] = {i, static_cast<std::uint32_t>(i * sizeof(std::uint32_t)),
                    sizeof(std::uint32_t)};
    VkSpecializationInfo specialization{};
    specialization.mapEntryCount = static_cast<std::uint32_t>(entries.size());
    specialization.pMapEntries = entries.data();
    specialization.dataSize = spec.size() * sizeof(std::uint32_t);
    specialization.pData = spec.data();

    VkComputePipelineCreateInfo info{};

    info.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
    info.stage = {};
    info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    info.stage.module = module_;
    info.stage.pName = "main";
    info.stage.pSpecializationInfo = &specialization;
    info.layout = layout_;
    RATSLAM_VK_CHECK(
        vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline_));
    context.set_debug_name(VK_OBJECT_TYPE_PIPELINE, reinterpret_cast<std::uint64_t>(pipeline_),
                           name_);
    add_pool();
  } catch (...) {
    release();
    throw;
  }
}

ComputePipeline::~ComputePipeline() { release(); }

void ComputePipeline::release() {
  VkDevice device = context_->device();
  for (VkDescriptorPool pool : pools_) vkDestroyDescriptorPool(device, pool, nullptr);
  pools_.clear();
  if (pipeline_) vkDestroyPipeline(device, pipeline_, nullptr);
  if (layout_) vkDestroyPipelineLayout(device, layout_, nullptr);
  if (set_layout_) vkDestroyDescriptorSetLayout(device, set_layout_, nullptr);
  if (module_) vkDestroyShaderModule(device, module_, nullptr);
  pipeline_ = VK_NULL_HANDLE;
  layout_ = VK_NULL_HANDLE;
  set_layout_ = VK_NULL_HANDLE;
  module_ = VK_NULL_HANDLE;
}

void ComputePipeline::add_pool() {
  const VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kSetsPerPool * binding_count_};
  VkDescriptorPoolCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  info.maxSets = kSetsPerPool;
  info.poolSizeCount = 1;
  info.pPoolSizes = &size;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  RATSLAM_VK_CHECK(vkCreateDescriptorPool(context_->device(), &info, nullptr, &pool));
  pools_.push_back(pool);
}

void ComputePipeline::reset_sets() {
  for (VkDescriptorPool pool : pools_)
    RATSLAM_VK_CHECK(vkResetDescriptorPool(context_->device(), pool, 0));
  current_pool_ = 0;
  sets_in_pool_ = 0;
}

VkDescriptorSet ComputePipeline::make_set(std::initializer_list<const Buffer*> buffers) {
  if (sets_in_pool_ == kSetsPerPool) {
    if (++current_pool_ == pools_.size()) add_pool();
    sets_in_pool_ = 0;
  }
  VkDescriptorSetAllocateInfo allocate{};
  allocate.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
  allocate.descriptorPool = pools_[current_pool_];
  allocate.descriptorSetCount = 1;
  allocate.pSetLayouts = &set_layout_;
  VkDescriptorSet set = VK_NULL_HANDLE;
  RATSLAM_VK_CHECK(vkAllocateDescriptorSets(context_->device(), &allocate, &set));
  ++sets_in_pool_;

  std::vector<VkDescriptorBufferInfo> infos;
  infos.reserve(buffers.size());
  for (const Buffer* buffer : buffers) infos.push_back({buffer->handle(), 0, VK_WHOLE_SIZE});
  std::vector<VkWriteDescriptorSet> writes(infos.size());
  for (std::uint32_t i = 0; i < writes.size(); ++i) {
    writes[i] = {};
    writes[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    writes[i].dstSet = set;
    writes[i].dstBinding = i;
    writes[i].descriptorCount = 1;
    writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    writes[i].pBufferInfo = &infos[i];
  }
  vkUpdateDescriptorSets(context_->device(), static_cast<std::uint32_t>(writes.size()),
                         writes.data(), 0, nullptr);
  return set;
}

void ComputePipeline::bind(VkCommandBuffer cmd, VkDescriptorSet set, const void* push,
                           std::uint32_t bytes) const {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set, 0, nullptr);
  vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, bytes, push);
}

}  // namespace ratslam::engine::vulkan
