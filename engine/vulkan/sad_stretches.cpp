// Vulkan SAD against stretches of consecutive templates (shaders/sad_stretches.comp):
// SadTemplateStore::min_sads (one query, its SADs read back) and record_stretches (a ring of
// queries, their SADs left on the device: the windowed sequence search). The templates stay on
// the device; per call the queries and 8 bytes a stretch go up, so the bytes moved follow the
// stretches, never the store. Each chunk's stretches are one dispatch.
#include <algorithm>
#include <stdexcept>
#include <string>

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
  std::uint32_t queries;
  std::uint32_t ring_slots;
  std::uint32_t ring_newest;
  std::uint32_t out_stride;
};

constexpr std::size_t kEntryBatch = 1u << 20;  // entries per submission: 4 MB back

// Part of a caller's range inside one chunk, and where its SADs go in the caller's output.
struct Piece {
  std::size_t chunk = 0, first_in_chunk = 0, count = 0, out_at = 0;
};

}  // namespace

std::size_t VulkanSadStore::max_stretch_entries() const {
  return std::min<std::size_t>(kEntryBatch, context_->limits().max_buffer_bytes / 8);
}

void VulkanSadStore::record_stretches(VkCommandBuffer cmd, const Buffer& ring, std::uint32_t slots,
                                      std::uint32_t newest, std::uint32_t queries,
                                      const StoreRange* ranges, std::size_t count,
                                      const Buffer& out, std::size_t out_stride) {
  // The ranges cut at chunk ends; the pieces of one chunk follow each other when the ranges
  // ascend (grouped below otherwise).
  std::vector<Piece> pieces;
  std::size_t entries = 0;
  for (std::size_t r = 0; r < count; ++r) {
    check_read_range("SadTemplateStore", ranges[r].first, ranges[r].count, size_, "stretches");
    for (std::size_t t = ranges[r].first, left = ranges[r].count; left > 0;) {
      const std::size_t c = t / chunk_capacity_;
      const std::size_t n = std::min(left, chunks_[c].first + chunks_[c].count - t);
      pieces.push_back({c, t - chunks_[c].first, n, entries});
      t += n, left -= n, entries += n;
    }
  }
  if (entries > max_stretch_entries() || out_stride < entries)
    throw std::invalid_argument("SadTemplateStore stretches: " + std::to_string(entries) +
                                " entries (at most " + std::to_string(max_stretch_entries()) +
                                " a call, within rows of " + std::to_string(out_stride) + ")");
  if (pieces.empty()) return;
  if (!stretches_pipeline_)
    stretches_pipeline_ = std::make_unique<ComputePipeline>(
        *context_, Kernel::kSadStretches, spec_constants(), 4, sizeof(SadStretchesPush));
  // One dispatch a chunk: the pieces grouped by chunk (a counting sort, stable).
  std::vector<std::size_t> bucket(chunks_.size() + 1, 0);
  for (const Piece& p : pieces) ++bucket[p.chunk + 1];
  for (std::size_t c = 0; c < chunks_.size(); ++c) bucket[c + 1] += bucket[c];
  std::vector<std::size_t> order(pieces.size());
  std::vector<std::size_t> fill(bucket.begin(), bucket.end() - 1);
  for (std::size_t i = 0; i < pieces.size(); ++i) order[fill[pieces[i].chunk]++] = i;

  const VkDeviceSize table_bytes = pieces.size() * 8;
  if (!stretch_staging_ || stretch_staging_.size() < table_bytes)
    stretch_staging_ = Buffer(*context_, std::max<VkDeviceSize>(table_bytes, 4096),
                              MemoryUse::kUpload, "sad_stretches.staging");
  stretches_.reserve(table_bytes, max_stretch_entries() * 8, commands_);
  auto* stretch = static_cast<std::uint32_t*>(stretch_staging_.mapped());
  for (std::size_t s = 0; s < order.size(); ++s) {
    const Piece& p = pieces[order[s]];
    stretch[2 * s] = static_cast<std::uint32_t>(p.first_in_chunk);
    stretch[2 * s + 1] = static_cast<std::uint32_t>(p.out_at);
  }
  stretches_pipeline_->reset_sets();
  copy_buffer(cmd, stretch_staging_, 0, stretches_.buffer(), 0, table_bytes);
  // The table copy (and the caller's query copies, earlier template uploads) -> the reads.
  memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  const std::uint32_t local = context_->limits().local_size;
  for (std::size_t c = 0; c < chunks_.size(); ++c) {
    if (bucket[c + 1] == bucket[c]) continue;
    SadStretchesPush push{};
    // The chunk's stretches cover its entries in order only when they are contiguous in the
    // output; a chunk whose pieces are not (ranges out of order) is dispatched piece by piece.
    bool contiguous = true;
    for (std::size_t s = bucket[c] + 1; s < bucket[c + 1]; ++s)
      contiguous = contiguous && pieces[order[s]].out_at ==
                                     pieces[order[s - 1]].out_at + pieces[order[s - 1]].count;
    VkDescriptorSet set = stretches_pipeline_->make_set(
        {&chunks_[c].templates.buffer(), &ring, &stretches_.buffer(), &out});
    push.queries = queries;
    push.ring_slots = slots;
    push.ring_newest = newest;
    push.out_stride = static_cast<std::uint32_t>(out_stride);
    for (std::size_t s = bucket[c]; s < bucket[c + 1];) {
      const std::size_t last = contiguous ? bucket[c + 1] : s + 1;
      push.first_stretch = static_cast<std::uint32_t>(s);
      push.stretch_count = static_cast<std::uint32_t>(last - s);
      push.first_out = static_cast<std::uint32_t>(pieces[order[s]].out_at);
      std::size_t n = 0;
      for (std::size_t q = s; q < last; ++q) n += pieces[order[q]].count;
      push.count = static_cast<std::uint32_t>(n);
      stretches_pipeline_->bind(cmd, set, &push, sizeof(push));
      dispatch_sliced(cmd, *stretches_pipeline_, ceil_div(n, local));
      s = last;
    }
  }
}

void VulkanSadStore::min_sads(const std::uint8_t* query, const StoreRange* ranges,
                              std::size_t count, std::uint32_t* out) {
  for (std::size_t r = 0; r < count; ++r)
    check_read_range("SadTemplateStore", ranges[r].first, ranges[r].count, size_, "min_sads");
  const std::size_t batch_limit = max_stretch_entries();
  const VkDeviceSize stride_bytes = VkDeviceSize{stride_words_} * 4u;
  // The ranges cut into batches of at most batch_limit entries, one submission each.
  std::vector<StoreRange> batch;
  std::size_t in_batch = 0;
  auto run = [&] {
    if (in_batch == 0) return;
    stretches_out_.reserve(in_batch * 4, batch_limit * 4, commands_);
    ensure_staging(stride_bytes);
    pack(query, 1, static_cast<std::uint32_t*>(staging_.mapped()));
    VkCommandBuffer cmd = commands_.begin();
    copy_buffer(cmd, staging_, 0, query_, 0, stride_bytes);
    record_stretches(cmd, query_, 1, 0, 1, batch.data(), batch.size(), stretches_out_.buffer(),
                     in_batch);
    context_->count_shader_readback(VkDeviceSize{in_batch} * 4);
    // The shader's result writes -> the host's reads after the fence.
    memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
    commands_.submit_and_wait();
    const auto* results = static_cast<const std::uint32_t*>(stretches_out_.buffer().mapped());
    out = std::copy_n(results, in_batch, out);
    batch.clear();
    in_batch = 0;
  };
  for (std::size_t r = 0; r < count; ++r)
    for (std::size_t t = ranges[r].first, left = ranges[r].count; left > 0;) {
      const std::size_t n = std::min(left, batch_limit - in_batch);
      batch.push_back({t, n});
      t += n, left -= n, in_batch += n;
      if (in_batch == batch_limit) run();
    }
  run();
}

}  // namespace ratslam::engine::vulkan
