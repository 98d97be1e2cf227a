// Vulkan similarity matrix (shaders/similarity_matrix.comp): M queries x N templates of the SAD
// store in a 2-D dispatch (x: templates of one chunk, y: queries of one batch), dense uint32.
#include <algorithm>
#include <cstring>

#include "vulkan/vulkan_kernels.hpp"

namespace ratslam::engine::vulkan {
namespace {

struct SimilarityPush {  // shaders/similarity_matrix.comp `Push`
  std::uint32_t group_base;
  std::uint32_t count;
};

}  // namespace

void VulkanSadStore::similarity(const std::uint8_t* queries, std::size_t count,
                                std::uint32_t* out) {
  if (size_ == 0 || count == 0) return;
  const Limits& limits = context_->limits();
  const VkDeviceSize stride_bytes = VkDeviceSize{stride_words_} * 4u;
  if (!similarity_pipeline_)
    similarity_pipeline_ = std::make_unique<ComputePipeline>(
        *context_, Kernel::kSimilarityMatrix, spec_constants(), 3, sizeof(SimilarityPush));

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
