// Vulkan SAD against listed templates (shaders/sad_listed.comp): SadTemplateStore::match_among
// (the front end's index candidates; min_sads, the stretches, is sad_stretches.cpp). The
// templates stay on the device; per call the query and the list go up (4 bytes an entry), each
// entry's (SAD, position, offset, read) stays on the device, where sad_reduce.comp reduces them,
// and 16 bytes come back: the bytes moved follow the list, never the store. One submission per
// call (per batch of kListBatch entries); chunks are one dispatch each.
#include <algorithm>
#include <limits>

#include "index_list_check.hpp"
#include "vulkan/chunk_naming.hpp"
#include "vulkan/vulkan_kernels.hpp"

namespace ratslam::engine::vulkan {
namespace {

struct SadListedPush {  // shaders/sad_listed.comp `Push`
  std::uint32_t group_base;
  std::uint32_t first;
  std::uint32_t count;
  std::uint32_t query_sum;
  std::uint32_t max_sum_difference;
};

constexpr std::size_t kListBatch = 1u << 20;  // entries per submission: 4 MB up, 16 B back

}  // namespace

SadMatch VulkanSadStore::match_among(const std::uint8_t* query, const SadQuery& options,
                                     const std::uint32_t* indices, std::size_t count) {
  check_index_list("SadTemplateStore", indices, count, size_);
  SadMatch best;
  if (count == 0) return best;
  if (!listed_pipeline_)
    listed_pipeline_ = std::make_unique<ComputePipeline>(
        *context_, Kernel::kSadListed, spec_constants(), 5, sizeof(SadListedPush));
  const VkDeviceSize stride_bytes = VkDeviceSize{stride_words_} * 4u;
  const std::uint32_t local = context_->limits().local_size;
  SadListedPush push{};
  for (std::size_t i = 0; i < pixels_; ++i) push.query_sum += query[i];
  push.max_sum_difference = static_cast<std::uint32_t>(std::min<std::uint64_t>(
      options.max_sum_difference, std::numeric_limits<std::uint32_t>::max()));
  const std::size_t batch_limit =
      std::min<std::size_t>(kListBatch, context_->limits().max_buffer_bytes / 16);

  for (std::size_t start = 0; start < count; start += batch_limit) {
    const std::size_t n = std::min(batch_limit, count - start);
    const std::uint32_t* batch = indices + start;
    // The indices ascend, so the batch is already grouped by chunk (each chunk one dispatch over
    // a contiguous part of the list), and the reduction's tie rule (lowest position in the
    // list) is the lowest index.
    ensure_staging(stride_bytes + n * 4);
    auto* words = static_cast<std::uint32_t*>(staging_.mapped());
    pack(query, 1, words);
    std::uint32_t* list = words + stride_words_;
    for (std::size_t p = 0; p < n; ++p)
      list[p] = static_cast<std::uint32_t>(batch[p] - chunks_[batch[p] / chunk_capacity_].first);
    listed_.reserve(n * 4, batch_limit * 4, commands_);
    listed_out_.reserve(n * 16, batch_limit * 16, commands_);

    listed_pipeline_->reset_sets();
    reduce_pipeline_.reset_sets();
    VkCommandBuffer cmd = commands_.begin();
    copy_buffer(cmd, staging_, 0, query_, 0, stride_bytes);
    copy_buffer(cmd, staging_, stride_bytes, listed_.buffer(), 0, n * 4);
    // The query and list copies (and earlier template uploads) -> the shader's reads.
    memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
    for (std::size_t first = 0; first < n;) {
      const std::size_t c = batch[first] / chunk_capacity_;
      std::size_t end = first + 1;
      while (end < n && batch[end] / chunk_capacity_ == c) ++end;
      VkDescriptorSet set =
          listed_pipeline_->make_set({&chunks_[c].templates.buffer(), &chunks_[c].sums.buffer(),
                                      &query_, &listed_.buffer(), &listed_out_.buffer()});
      push.first = static_cast<std::uint32_t>(first);
      push.count = static_cast<std::uint32_t>(end - first);
      listed_pipeline_->bind(cmd, set, &push, sizeof(push));
      dispatch_sliced(cmd, *listed_pipeline_, ceil_div(end - first, local));
      first = end;
    }
    // The entries' results -> the reduction's reads.
    memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
    const SadReducePush reduce{0, static_cast<std::uint32_t>(n)};
    reduce_pipeline_.bind(cmd, reduce_pipeline_.make_set({&listed_out_.buffer(), &listed_best_}),
                          &reduce, sizeof(reduce));
    dispatch_sliced(cmd, reduce_pipeline_, 1);
    context_->count_shader_readback(16);
    // The reduction's write -> the host's read after the fence.
    memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
    commands_.submit_and_wait();
    // Batches in index order with a strict <: ties keep the lowest index.
    const auto* entry = static_cast<const std::uint32_t*>(listed_best_.mapped());
    best.templates_read += entry[3];
    if (entry[0] < best.sad) {
      best.sad = entry[0];
      best.template_index = static_cast<std::int64_t>(batch[entry[1]]);
      best.offset = static_cast<int>(entry[2]);
    }
  }
  return best;
}

}  // namespace ratslam::engine::vulkan
