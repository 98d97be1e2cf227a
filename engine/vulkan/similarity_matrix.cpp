// Vulkan similarity matrix (shaders/similarity_matrix.comp): M queries x N templates of the SAD
// store in a 2-D dispatch (x: templates of one chunk, y: queries of one batch), dense uint32;
// and one query's row recorded into device buffers for a device-resident distance column
// (record_column, VulkanSequenceSearch::push_sad_column).
#include <algorithm>
#include <cstring>

#include "vulkan/chunk_naming.hpp"
#include "vulkan/vulkan_kernels.hpp"

namespace ratslam::engine::vulkan {
namespace {

struct SimilarityPush {  // shaders/similarity_matrix.comp `Push`
  std::uint32_t group_base;
  std::uint32_t count;
};

}  // namespace

void VulkanSadStore::make_similarity_pipeline() {
  if (!similarity_pipeline_)
    similarity_pipeline_ = std::make_unique<ComputePipeline>(
        *context_, Kernel::kSimilarityMatrix, spec_constants(), 3, sizeof(SimilarityPush));
}

std::vector<DeviceColumnPart> VulkanSadStore::record_column(VkCommandBuffer cmd,
                                                            const std::uint8_t* query,
                                                            std::size_t n) {
  const VkDeviceSize stride_bytes = VkDeviceSize{stride_words_} * 4u;
  make_similarity_pipeline();
  ensure_staging(stride_bytes);
  pack(query, 1, static_cast<std::uint32_t*>(staging_.mapped()));
  std::vector<DeviceColumnPart> parts;
  for (SadChunk& chunk : chunks_) {
    if (chunk.first >= n) break;
    // Outputs only (no contents kept): no submission, so this may run while `cmd` records.
    chunk.column.reserve(chunk.count * 4, chunk_capacity_ * 4, commands_);
    parts.push_back({chunk.first, std::min(chunk.count, n - chunk.first), &chunk.column.buffer()});
  }
  similarity_pipeline_->reset_sets();
  copy_buffer(cmd, staging_, 0, query_, 0, stride_bytes);
  // The query copy above (and earlier template uploads) -> the shader's reads.
  memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  const std::uint32_t local = context_->limits().local_size;
  for (std::size_t c = 0; c < parts.size(); ++c) {
    VkDescriptorSet set = similarity_pipeline_->make_set(
        {&chunks_[c].templates.buffer(), &query_, &chunks_[c].column.buffer()});
    SimilarityPush push{0, static_cast<std::uint32_t>(parts[c].count)};
    similarity_pipeline_->bind(cmd, set, &push, sizeof(push));
    dispatch_sliced(cmd, *similarity_pipeline_, ceil_div(parts[c].count, local));
  }
  return parts;
}

void VulkanSadStore::similarity(const std::uint8_t* queries, std::size_t count,
                                std::uint32_t* out) {
  if (size_ == 0 || count == 0) return;
  const Limits& limits = context_->limits();
  const VkDeviceSize stride_bytes = VkDeviceSize{stride_words_} * 4u;
  make_similarity_pipeline();

  // A batch of queries: its packed images and each chunk's batch x count outputs must fit one
  // storage buffer, and the batch is the dispatch's y extent.
  const std::size_t batch_limit = std::max<std::size_t>(
      1, std::min<std::uint64_t>({limits.max_groups, limits.max_buffer_bytes / stride_bytes,
                                  limits.max_buffer_bytes / (4 * chunk_capacity_),
                                  (16u << 20) / stride_bytes}));
  for (std::size_t first = 0; first < count; first += batch_limit) {
    const std::size_t batch = std::min(batch_limit, count - first);
    ensure_staging(batch * stride_bytes);
    pack(queries + first * pixels_, batch, static_cast<std::uint32_t*>(staging_.mapped()));
    queries_.reserve(batch * stride_bytes, batch_limit * stride_bytes, commands_);
    for (SadChunk& chunk : chunks_)
      chunk.similarity.reserve(batch * chunk.count * 4, batch_limit * chunk_capacity_ * 4,
                               commands_);

    similarity_pipeline_->reset_sets();
    VkCommandBuffer cmd = commands_.begin();
    copy_buffer(cmd, staging_, 0, queries_.buffer(), 0, batch * stride_bytes);
    // The query copy above (and earlier template uploads) -> the shader's reads.
    memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
    for (SadChunk& chunk : chunks_) {
      VkDescriptorSet set = similarity_pipeline_->make_set(
          {&chunk.templates.buffer(), &queries_.buffer(), &chunk.similarity.buffer()});
      SimilarityPush push{0, static_cast<std::uint32_t>(chunk.count)};
      similarity_pipeline_->bind(cmd, set, &push, sizeof(push));
      const std::uint64_t groups = (chunk.count + limits.local_size - 1) / limits.local_size;
      dispatch_sliced(cmd, *similarity_pipeline_, groups, static_cast<std::uint32_t>(batch));
      context_->count_shader_readback(batch * chunk.count * 4);
    }
    // The shader's matrix writes -> the host's reads after the fence.
    memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
    commands_.submit_and_wait();

    for (const SadChunk& chunk : chunks_) {
      const auto* rows = static_cast<const std::uint32_t*>(chunk.similarity.buffer().mapped());
      for (std::size_t q = 0; q < batch; ++q)
        std::memcpy(out + (first + q) * size_ + chunk.first, rows + q * chunk.count,
                    chunk.count * sizeof(std::uint32_t));
    }
  }
}

}  // namespace ratslam::engine::vulkan
