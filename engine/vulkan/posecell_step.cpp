// Vulkan pose-cell step (shaders/posecell_step.comp): the excite and inhibit convolutions as
// two dense passes over the wrapped grid in float; the sum and the normalisation in double on
// the host after readback (the 30x30x36 grid is only 32,400 cells).
#include <algorithm>
#include <cstring>

#include "vulkan/vulkan_kernels.hpp"

namespace ratslam::engine::vulkan {
namespace {

struct PosecellPush {  // shaders/posecell_step.comp `Push`
  std::uint32_t group_base;
  float global_inhibition;
};

}  // namespace

VulkanPosecellStep::VulkanPosecellStep(std::shared_ptr<Context> context)
    : context_(std::move(context)), commands_(*context_) {}

void VulkanPosecellStep::prepare(const PoseCellStepParams& params) {
  const std::vector<int> geometry{params.dim_xy, params.dim_th, params.excite_dim,
                                  params.inhibit_dim};
  if (geometry == geometry_) return;
  const std::uint32_t local = context_->limits().local_size;
  const auto pipeline = [&](int kernel_dim, std::uint32_t pass) {
    // shaders/posecell_step.comp constant_id 0..4
    const std::vector<std::uint32_t> spec{local, static_cast<std::uint32_t>(params.dim_xy),
                                          static_cast<std::uint32_t>(params.dim_th),
                                          static_cast<std::uint32_t>(kernel_dim), pass};
    return std::make_unique<ComputePipeline>(*context_, Kernel::kPosecellStep, spec, 3,
                                             sizeof(PosecellPush));
  };
  excite_ = pipeline(params.excite_dim, 0);
  inhibit_ = pipeline(params.inhibit_dim, 1);

  const std::size_t cells = static_cast<std::size_t>(params.dim_xy) * params.dim_xy * params.dim_th;
  const std::size_t excite = params.excite_weights.size();
  const std::size_t inhibit = params.inhibit_weights.size();
  const VkDeviceSize f = sizeof(float);
  if (cells * f > context_->limits().max_buffer_bytes)
    throw std::invalid_argument("PoseCellStepParams: grid exceeds the storage-buffer limit");
  staging_ = Buffer(*context_, (cells + excite + inhibit) * f, MemoryUse::kUpload,
                    "posecell_step.staging");
  activity_ = Buffer(*context_, cells * f, MemoryUse::kDevice, "posecell_step.activity");
  excite_weights_ =
      Buffer(*context_, excite * f, MemoryUse::kDevice, "posecell_step.excite_weights");
  inhibit_weights_ =
      Buffer(*context_, inhibit * f, MemoryUse::kDevice, "posecell_step.inhibit_weights");
  excited_ = Buffer(*context_, cells * f, MemoryUse::kDevice, "posecell_step.excited");
  result_ = Buffer(*context_, cells * f, MemoryUse::kReadback, "posecell_step.result");
  geometry_ = geometry;
}

void VulkanPosecellStep::run(double* grid, const PoseCellStepParams& params) {
  params.validate();
  prepare(params);
  const std::size_t cells = static_cast<std::size_t>(params.dim_xy) * params.dim_xy * params.dim_th;
  const std::size_t excite = params.excite_weights.size();
  const VkDeviceSize f = sizeof(float);
  auto* staged = static_cast<float*>(staging_.mapped());
  std::transform(grid, grid + cells, staged, [](double v) { return static_cast<float>(v); });
  std::transform(params.excite_weights.begin(), params.excite_weights.end(), staged + cells,
                 [](double v) { return static_cast<float>(v); });
  std::transform(params.inhibit_weights.begin(), params.inhibit_weights.end(),
                 staged + cells + excite, [](double v) { return static_cast<float>(v); });

  const std::uint32_t local = context_->limits().local_size;
  const std::uint64_t groups = (cells + local - 1) / local;
  const PosecellPush push{0, static_cast<float>(params.global_inhibition)};
  excite_->reset_sets();
  inhibit_->reset_sets();
  VkCommandBuffer cmd = commands_.begin();
  copy_buffer(cmd, staging_, 0, activity_, 0, cells * f);
  copy_buffer(cmd, staging_, cells * f, excite_weights_, 0, excite_weights_.size());
  copy_buffer(cmd, staging_, (cells + excite) * f, inhibit_weights_, 0, inhibit_weights_.size());
  // The grid and weight copies above -> the excite pass's reads.
  memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  excite_->bind(cmd, excite_->make_set({&activity_, &excite_weights_, &excited_}), &push,
                sizeof(push));
  dispatch_sliced(cmd, *excite_, groups);
  // The excite pass's writes of `excited` -> the inhibit pass's reads of it.
  memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  inhibit_->bind(cmd, inhibit_->make_set({&excited_, &inhibit_weights_, &result_}), &push,
                 sizeof(push));
  dispatch_sliced(cmd, *inhibit_, groups);
  context_->count_shader_readback(cells * f);
  // The inhibit pass's writes of `result` -> the host's reads after the fence.
  memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                 VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
  commands_.submit_and_wait();

  // Normalise to sum 1; an all-zero grid stays zero (as in the reference).
  const auto* result = static_cast<const float*>(result_.mapped());
  double total = 0.0;
  for (std::size_t i = 0; i < cells; ++i) total += result[i];
  const double scale = total > 0.0 ? 1.0 / total : 1.0;
  for (std::size_t i = 0; i < cells; ++i) grid[i] = static_cast<double>(result[i]) * scale;
}

}  // namespace ratslam::engine::vulkan
