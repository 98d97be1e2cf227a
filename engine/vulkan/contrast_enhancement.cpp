// VulkanSequenceSearch::push_column (shaders/contrast_enhancement.comp): the distances go up
// once, into one staging buffer; each chunk copies the range its enhancement reads (its entries,
// the halo before them and the ±R window around both) into its raw buffer (push_sad_column and
// push_gist_column, distance_column.cpp, write that range on the device instead) and enhances it
// into the newest ring slot on the device. Halo entries are enhanced by two chunks, from the same
// distances by the same code, so the copies agree. Float sums: e agrees with the reference within
// 1e-5 for windows of up to a few hundred entries. Cost: each entry sums its window twice,
// 2 (2R + 1) reads, so O(n * R) per column (R <= SequenceSearchParams::kMaxEnhancementRadius).
#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "column_check.hpp"
#include "vulkan/chunk_naming.hpp"
#include "vulkan/vulkan_kernels.hpp"

namespace ratslam::engine::vulkan {
namespace {

struct EnhancePush {  // shaders/contrast_enhancement.comp `Push`
  std::uint32_t group_base;
  std::uint32_t n;
  std::uint32_t radius;
  std::uint32_t raw_first;
  std::uint32_t out_first;
  std::uint32_t count;
  std::uint32_t out_base;
};

}  // namespace

void VulkanSequenceSearch::grow_ring(std::size_t c, std::size_t floats) {
  Chunk& chunk = chunks_[c];
  if (chunk.stride >= floats) return;
  // Geometric growth (a store grows by one entry per frame), at most what a full chunk needs.
  const std::size_t stride =
      std::min(chunk_entries_ + halo_, std::max({floats, 2 * chunk.stride, std::size_t{64}}));
  Buffer grown(*context_, length_ * stride * sizeof(float), MemoryUse::kDevice,
               chunk_buffer_name("sequence_search", "ring", c));
  if (chunk.ring && columns_ > 0) {
    // Each slot moves to its place at the new stride; the bytes past a column's end move too.
    std::vector<VkBufferCopy> regions(length_);
    for (std::size_t s = 0; s < length_; ++s)
      regions[s] = {s * chunk.stride * sizeof(float), s * stride * sizeof(float),
                    chunk.stride * sizeof(float)};
    VkCommandBuffer cmd = commands_.begin();
    // The enhancement writes of earlier submissions -> this copy's reads.
    memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    vkCmdCopyBuffer(cmd, chunk.ring.handle(), grown.handle(),
                    static_cast<std::uint32_t>(regions.size()), regions.data());
    commands_.submit_and_wait();  // the old ring may be destroyed only after the copy
    ++context_->growth_copies;
  }
  chunk.ring = std::move(grown);
  chunk.stride = stride;
}

std::vector<VulkanSequenceSearch::Span> VulkanSequenceSearch::prepare_push(std::size_t n) {
  if (n >= (std::size_t{1} << 31))
    throw std::length_error("SequenceSearch::push_column: at most 2^31 - 1 entries on vulkan");
  const std::size_t radius = std::min<std::size_t>(params_.enhancement_radius, n - 1);
  const std::size_t reached = chunks_reached(n);
  const VkDeviceSize max_bytes = context_->limits().max_buffer_bytes;
  // Buffers first: growth submits copies of its own.
  while (chunks_.size() < reached) {
    const std::size_t c = chunks_.size();
    Chunk chunk;
    chunk.raw = GrowableBuffer(*context_, MemoryUse::kDevice,
                               chunk_buffer_name("sequence_search", "raw", c), false);
    chunk.kept = GrowableBuffer(*context_, MemoryUse::kDevice,
                                chunk_buffer_name("sequence_search", "kept", c), false);
    chunk.scores = GrowableBuffer(*context_, MemoryUse::kDevice,
                                  chunk_buffer_name("sequence_search", "scores", c), false);
    chunk.group_best = GrowableBuffer(*context_, MemoryUse::kDevice,
                                      chunk_buffer_name("sequence_search", "group_best", c), false);
    chunks_.push_back(std::move(chunk));
  }
  std::vector<Span> spans(reached);
  for (std::size_t c = 0; c < reached; ++c) {
    const long long base = chunk_base(c);
    Span& span = spans[c];
    span.out_first = static_cast<std::size_t>(std::max(0LL, base));
    span.out_end = std::min(n, (c + 1) * chunk_entries_);
    span.raw_first = span.out_first > radius ? span.out_first - radius : 0;
    span.raw_end = std::min(n, span.out_end + radius);
    grow_ring(c, static_cast<std::size_t>(static_cast<long long>(span.out_end) - base));
    chunks_[c].raw.reserve((span.raw_end - span.raw_first) * sizeof(float), max_bytes, commands_);
  }
  return spans;
}

void VulkanSequenceSearch::push_column(const float* distances, std::size_t n) {
  check_column(distances, n);
  std::vector<Span> spans = prepare_push(n);
  if (!staging_ || staging_.size() < n * sizeof(float))
    staging_ = Buffer(*context_, std::max<VkDeviceSize>(2 * n * sizeof(float), 4096),
                      MemoryUse::kUpload, "sequence_search.staging");
  std::memcpy(staging_.mapped(), distances, n * sizeof(float));
  VkCommandBuffer cmd = commands_.begin();
  for (std::size_t c = 0; c < spans.size(); ++c)
    copy_buffer(cmd, staging_, spans[c].raw_first * sizeof(float), chunks_[c].raw.buffer(), 0,
                (spans[c].raw_end - spans[c].raw_first) * sizeof(float));
  // The distance copies above -> the enhancement's reads. (The ring slot it overwrites was last
  // read by a search whose submission has completed: no hazard left there.)
  memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  enhance_and_submit(cmd, n, std::move(spans));
  newest_source_ = Source::kHost;
}

void VulkanSequenceSearch::enhance_and_submit(VkCommandBuffer cmd, std::size_t n,
                                              std::vector<Span> spans) {
  const std::size_t target = columns_ == 0 ? 0 : (newest_ + 1) % length_;
  const std::size_t radius = std::min<std::size_t>(params_.enhancement_radius, n - 1);
  const std::uint32_t local = context_->limits().local_size;
  enhance_.reset_sets();
  for (std::size_t c = 0; c < spans.size(); ++c) {
    const Span& span = spans[c];
    VkDescriptorSet set = enhance_.make_set({&chunks_[c].raw.buffer(), &chunks_[c].ring});
    const std::size_t count = span.out_end - span.out_first;
    EnhancePush push{
        0,
        static_cast<std::uint32_t>(n),
        static_cast<std::uint32_t>(radius),
        static_cast<std::uint32_t>(span.raw_first),
        static_cast<std::uint32_t>(span.out_first),
        static_cast<std::uint32_t>(count),
        static_cast<std::uint32_t>(
            target * chunks_[c].stride +
            static_cast<std::size_t>(static_cast<long long>(span.out_first) - chunk_base(c)))};
    enhance_.bind(cmd, set, &push, sizeof(push));
    dispatch_sliced(cmd, enhance_, ceil_div(count, local));
  }
  commands_.submit_and_wait();
  lengths_[target] = n;
  newest_ = target;
  columns_ = std::min(columns_ + 1, length_);
  spans_ = std::move(spans);
}

}  // namespace ratslam::engine::vulkan
