// Vulkan SAD against stretches of consecutive templates (shaders/sad_stretches.comp):
// SadTemplateStore::min_sads, the indexed sequence search's windows. The templates stay on the
// device; per call the query and 8 bytes a stretch go up and 4 bytes an entry (its best SAD) come
// back, so the bytes moved follow the stretches, never the store. One submission per batch of
// kEntryBatch entries; each chunk's stretches are one dispatch.
#include <algorithm>

#include "read_range_check.hpp"
#include "vulkan/chunk_naming.hpp"
#include "vulkan/vulkan_kernels.hpp"

namespace ratslam::engine::vulkan {
namespace {

struct SadStretchesPush {  // shaders/sad_stretches.comp `Push`
  std::uint32_t group_base;
  std::uint32_t first_stretch;
  std::uint32_t stretch_count;
  std::uint32_t first_out;
  std::uint32_t count;
};

constexpr std::size_t kEntryBatch = 1u << 20;  // entries per submission: 4 MB back

// Part of a caller's range inside one chunk, and where its SADs go in the caller's output.
struct Piece {
  std::size_t chunk = 0, first_in_chunk = 0, count = 0, out_at = 0;
};

}  // namespace

void VulkanSadStore::min_sads(const std::uint8_t* query, const StoreRange* ranges,
                              std::size_t count, std::uint32_t* out) {
  for (std::size_t r = 0; r < count; ++r)
    check_read_range("SadTemplateStore", ranges[r].first, ranges[r].count, size_, "min_sads");
  if (!stretches_pipeline_)
    stretches_pipeline_ = std::make_unique<ComputePipeline>(
        *context_, Kernel::kSadStretches, spec_constants(), 4, sizeof(SadStretchesPush));
  const std::size_t batch_limit =
      std::min<std::size_t>(kEntryBatch, context_->limits().max_buffer_bytes / 8);

  // The ranges cut at chunk ends and into batches of at most batch_limit entries.
  std::vector<std::vector<Piece>> batches(1);
  std::size_t in_batch = 0, out_at = 0;
  for (std::size_t r = 0; r < count; ++r)
    for (std::size_t t = ranges[r].first, left = ranges[r].count; left > 0;) {
      if (in_batch == batch_limit) batches.emplace_back(), in_batch = 0;
      const std::size_t c = t / chunk_capacity_;
      const std::size_t n =
          std::min({left, chunks_[c].first + chunks_[c].count - t, batch_limit - in_batch});
      batches.back().push_back({c, t - chunks_[c].first, n, out_at});
      t += n, left -= n, out_at += n, in_batch += n;
    }

  const VkDeviceSize stride_bytes = VkDeviceSize{stride_words_} * 4u;
  const std::uint32_t local = context_->limits().local_size;
  std::vector<std::size_t> order, bucket;
  for (const std::vector<Piece>& pieces : batches) {
    if (pieces.empty()) continue;
    // The batch's pieces grouped by chunk (a counting sort, stable): one dispatch a chunk.
    bucket.assign(chunks_.size() + 1, 0);
    for (const Piece& p : pieces) ++bucket[p.chunk + 1];
    for (std::size_t c = 0; c < chunks_.size(); ++c) bucket[c + 1] += bucket[c];
    order.resize(pieces.size());
    std::vector<std::size_t> fill(bucket.begin(), bucket.end() - 1);
    for (std::size_t i = 0; i < pieces.size(); ++i) order[fill[pieces[i].chunk]++] = i;

    ensure_staging(stride_bytes + pieces.size() * 8);
    auto* words = static_cast<std::uint32_t*>(staging_.mapped());
    pack(query, 1, words);
    std::uint32_t* stretch = words + stride_words_;
    std::vector<std::size_t> batch_at(pieces.size());  // each piece's first entry in the batch
    std::size_t entries = 0;
    for (std::size_t s = 0; s < order.size(); ++s) {
      const Piece& p = pieces[order[s]];
      stretch[2 * s] = static_cast<std::uint32_t>(p.first_in_chunk);
      stretch[2 * s + 1] = static_cast<std::uint32_t>(entries);
      batch_at[order[s]] = entries;
      entries += p.count;
    }
    stretches_.reserve(pieces.size() * 8, batch_limit * 8, commands_);
    stretches_out_.reserve(entries * 4, batch_limit * 4, commands_);

    stretches_pipeline_->reset_sets();
    VkCommandBuffer cmd = commands_.begin();
    copy_buffer(cmd, staging_, 0, query_, 0, stride_bytes);
    copy_buffer(cmd, staging_, stride_bytes, stretches_.buffer(), 0, pieces.size() * 8);
    // The query and stretch copies (and earlier template uploads) -> the shader's reads.
    memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
    for (std::size_t c = 0; c < chunks_.size(); ++c) {
      if (bucket[c + 1] == bucket[c]) continue;
      SadStretchesPush push{};
      push.first_stretch = static_cast<std::uint32_t>(bucket[c]);
      push.stretch_count = static_cast<std::uint32_t>(bucket[c + 1] - bucket[c]);
      push.first_out = static_cast<std::uint32_t>(batch_at[order[bucket[c]]]);
      const std::size_t end =
          bucket[c + 1] < order.size() ? batch_at[order[bucket[c + 1]]] : entries;
      push.count = static_cast<std::uint32_t>(end - push.first_out);
      VkDescriptorSet set =
          stretches_pipeline_->make_set({&chunks_[c].templates.buffer(), &query_,
                                         &stretches_.buffer(), &stretches_out_.buffer()});
      stretches_pipeline_->bind(cmd, set, &push, sizeof(push));
      dispatch_sliced(cmd, *stretches_pipeline_, ceil_div(push.count, local));
      context_->count_shader_readback(VkDeviceSize{push.count} * 4);
    }
    // The shader's result writes -> the host's reads after the fence.
    memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
    commands_.submit_and_wait();
    const auto* results = static_cast<const std::uint32_t*>(stretches_out_.buffer().mapped());
    for (std::size_t i = 0; i < pieces.size(); ++i)
      std::copy_n(results + batch_at[i], pieces[i].count, out + pieces[i].out_at);
  }
}

}  // namespace ratslam::engine::vulkan
