// Vulkan pose-cell step (shaders/posecell_scatter.comp, shaders/posecell_step.comp): the excite
// and inhibit convolutions as two dense passes over the wrapped grid in float; the sum and the
// normalisation in double on the host. The grid (30x30x36 = 32,400 cells) holds a packet of a few
// hundred nonzero cells, so only those cross the bus, as (cell, value) pairs each way: a few KB a
// frame instead of two dense grids of 130 KB.
#include <algorithm>
#include <cstring>

#include "vulkan/vulkan_kernels.hpp"

namespace ratslam::engine::vulkan {
namespace {

struct PosecellPush {  // shaders/posecell_step.comp `Push`
  std::uint32_t group_base;
  float global_inhibition;
};

struct ScatterPush {  // shaders/posecell_scatter.comp `Push`
  std::uint32_t group_base;
  std::uint32_t count;
};

constexpr VkDeviceSize kPairBytes = 8;  // (cell, float bits)

std::uint32_t float_bits(float v) {
  std::uint32_t bits;
  std::memcpy(&bits, &v, sizeof(bits));
  return bits;
}

float bits_float(std::uint32_t bits) {
  float v;
  std::memcpy(&v, &bits, sizeof(v));
  return v;
}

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
    return std::make_unique<ComputePipeline>(*context_, Kernel::kPosecellStep, spec, 4,
                                             sizeof(PosecellPush));
  };
  excite_ = pipeline(params.excite_dim, 0);
  inhibit_ = pipeline(params.inhibit_dim, 1);
  scatter_ =
      std::make_unique<ComputePipeline>(*context_, Kernel::kPosecellScatter,
                                        std::vector<std::uint32_t>{local}, 2, sizeof(ScatterPush));

  const std::size_t cells = static_cast<std::size_t>(params.dim_xy) * params.dim_xy * params.dim_th;
  const std::size_t excite = params.excite_weights.size();
  const std::size_t inhibit = params.inhibit_weights.size();
  const VkDeviceSize f = sizeof(float);
  if (cells * kPairBytes > context_->limits().max_buffer_bytes)
    throw std::invalid_argument("PoseCellStepParams: grid exceeds the storage-buffer limit");
  staging_ = Buffer(*context_, cells * kPairBytes, MemoryUse::kUpload, "posecell_step.staging");
  entries_ = Buffer(*context_, cells * kPairBytes, MemoryUse::kDevice, "posecell_step.entries");
  weight_staging_ =
      Buffer(*context_, (excite + inhibit) * f, MemoryUse::kUpload, "posecell_step.weight_staging");
  activity_ = Buffer(*context_, cells * f, MemoryUse::kDevice, "posecell_step.activity");
  excite_weights_ =
      Buffer(*context_, excite * f, MemoryUse::kDevice, "posecell_step.excite_weights");
  inhibit_weights_ =
      Buffer(*context_, inhibit * f, MemoryUse::kDevice, "posecell_step.inhibit_weights");
  excited_ = Buffer(*context_, cells * f, MemoryUse::kDevice, "posecell_step.excited");
  nonzero_ = Buffer(*context_, 4, MemoryUse::kDevice, "posecell_step.nonzero");
  nonzero_read_ = Buffer(*context_, 4, MemoryUse::kReadback, "posecell_step.nonzero_read");
  result_ = Buffer(*context_, cells * kPairBytes, MemoryUse::kReadback, "posecell_step.result");
  uploaded_excite_.clear();
  uploaded_inhibit_.clear();
  dense_.assign(cells, 0.0f);
  geometry_ = geometry;
}

void VulkanPosecellStep::run(double* grid, const PoseCellStepParams& params) {
  params.validate();
  prepare(params);
  const std::size_t cells = static_cast<std::size_t>(params.dim_xy) * params.dim_xy * params.dim_th;
  const std::size_t excite = params.excite_weights.size();
  const VkDeviceSize f = sizeof(float);
  const std::uint32_t local = context_->limits().local_size;

  // The nonzero cells as float: a cell whose float is 0 is what the zeroed grid holds anyway.
  auto* pairs = static_cast<std::uint32_t*>(staging_.mapped());
  std::size_t count = 0;
  for (std::size_t i = 0; i < cells; ++i) {
    const float v = static_cast<float>(grid[i]);
    if (v == 0.0f) continue;
    pairs[2 * count] = static_cast<std::uint32_t>(i);
    pairs[2 * count + 1] = float_bits(v);
    ++count;
  }
  const bool new_weights =
      params.excite_weights != uploaded_excite_ || params.inhibit_weights != uploaded_inhibit_;
  if (new_weights) {
    auto* staged = static_cast<float*>(weight_staging_.mapped());
    std::transform(params.excite_weights.begin(), params.excite_weights.end(), staged,
                   [](double v) { return static_cast<float>(v); });
    std::transform(params.inhibit_weights.begin(), params.inhibit_weights.end(), staged + excite,
                   [](double v) { return static_cast<float>(v); });
  }

  const std::uint64_t groups = (cells + local - 1) / local;
  const PosecellPush push{0, static_cast<float>(params.global_inhibition)};
  const ScatterPush scatter{0, static_cast<std::uint32_t>(count)};  // count <= cells < 2^32
  scatter_->reset_sets();
  excite_->reset_sets();
  inhibit_->reset_sets();
  VkCommandBuffer cmd = commands_.begin();
  if (new_weights) {
    copy_buffer(cmd, weight_staging_, 0, excite_weights_, 0, excite_weights_.size());
    copy_buffer(cmd, weight_staging_, excite * f, inhibit_weights_, 0, inhibit_weights_.size());
  }
  fill_buffer(cmd, activity_, 0, cells * f, 0u);  // 0u is +0.0f
  fill_buffer(cmd, nonzero_, 0, 4, 0u);
  copy_buffer(cmd, staging_, 0, entries_, 0, count * kPairBytes);
  // The fills and copies above -> the scatter's and the passes' reads and writes.
  memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                 VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
  if (count > 0) {
    scatter_->bind(cmd, scatter_->make_set({&entries_, &activity_}), &scatter, sizeof(scatter));
    dispatch_sliced(cmd, *scatter_, (count + local - 1) / local);
    // The scatter's writes of `activity` -> the excite pass's reads of it.
    memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  }
  excite_->bind(cmd, excite_->make_set({&activity_, &excite_weights_, &excited_, &nonzero_}), &push,
                sizeof(push));
  dispatch_sliced(cmd, *excite_, groups);
  // The excite pass's writes of `excited` -> the inhibit pass's reads of it.
  memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  inhibit_->bind(cmd, inhibit_->make_set({&excited_, &inhibit_weights_, &result_, &nonzero_}),
                 &push, sizeof(push));
  dispatch_sliced(cmd, *inhibit_, groups);
  // The inhibit pass's count -> the copy that reads it back.
  memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                 VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
  copy_buffer(cmd, nonzero_, 0, nonzero_read_, 0, 4);
  // The pairs and the count -> the host's reads after the fence.
  memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                 VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT,
                 VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
  commands_.submit_and_wait();
  if (new_weights) {
    uploaded_excite_ = params.excite_weights;
    uploaded_inhibit_ = params.inhibit_weights;
  }

  std::uint32_t nonzero = 0;
  std::memcpy(&nonzero, nonzero_read_.mapped(), sizeof(nonzero));
  nonzero = std::min<std::uint32_t>(nonzero, static_cast<std::uint32_t>(cells));
  context_->count_shader_readback(VkDeviceSize{nonzero} * kPairBytes);

  // Scatter the pairs (in the order the invocations took their slots), then sum in cell order,
  // so the total, and the grid, are what a dense read-back gives. An all-zero grid stays zero
  // (as in the reference).
  std::fill(dense_.begin(), dense_.end(), 0.0f);
  const auto* result = static_cast<const std::uint32_t*>(result_.mapped());
  for (std::size_t k = 0; k < nonzero; ++k) dense_[result[2 * k]] = bits_float(result[2 * k + 1]);
  double total = 0.0;
  for (std::size_t i = 0; i < cells; ++i) total += dense_[i];
  const double scale = total > 0.0 ? 1.0 / total : 1.0;
  for (std::size_t i = 0; i < cells; ++i) grid[i] = static_cast<double>(dense_[i]) * scale;
}

}  // namespace ratslam::engine::vulkan
