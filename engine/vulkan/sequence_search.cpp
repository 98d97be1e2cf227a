// VulkanSequenceSearch (shaders/sequence_search.comp): the line search over the resident ring,
// one dispatch per chunk of candidate ends, and the best/second reduction. The device writes
// every score and each workgroup's lowest (score, end) into device memory; sequence_reduce.comp
// (sequence_reduce.cpp) reduces them to two pairs per chunk (the chunk's best, and its best
// outside ±uniqueness_radius of the overall best), and the host reduces those few in end order
// (ties: lowest end). So a frame reads back 16 bytes per chunk whatever N, and the scores only
// when the caller asks for them.
#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "column_check.hpp"
#include "vulkan/chunk_naming.hpp"
#include "vulkan/vulkan_kernels.hpp"

namespace ratslam::engine::vulkan {
namespace {

struct SearchPush {  // shaders/sequence_search.comp `Push`
  std::uint32_t group_base;
  std::uint32_t end_first;
  std::uint32_t count;
  std::uint32_t chunk_first;
  std::int32_t chunk_base;
  std::uint32_t stride;
};

const SequenceSearchParams& checked(const SequenceSearchParams& params) {
  params.validate();
  return params;
}

std::size_t longest_offset(const std::vector<std::int32_t>& offsets) {
  return static_cast<std::size_t>(*std::max_element(offsets.begin(), offsets.end()));
}

}  // namespace

VulkanSequenceSearch::VulkanSequenceSearch(std::shared_ptr<Context> context,
                                           const SequenceSearchParams& params)
    : SequenceSearch(checked(params)),
      context_(std::move(context)),
      length_(static_cast<std::size_t>(params.length)),
      offsets_(params.line_offsets()),
      halo_(longest_offset(offsets_)),
      commands_(*context_),
      enhance_(*context_, Kernel::kContrastEnhancement, {context_->limits().local_size}, 2,
               sizeof(std::uint32_t) * 7),
      search_(*context_, Kernel::kSequenceSearch,
              {context_->limits().local_size, static_cast<std::uint32_t>(length_),
               static_cast<std::uint32_t>(params.speeds.size())},
              4, sizeof(SearchPush)),
      reduce_(*context_, Kernel::kSequenceReduce, {context_->limits().local_size}, 3,
              sizeof(std::uint32_t) * 10),
      lengths_(length_, 0) {
  const Limits& limits = context_->limits();
  const auto floats = static_cast<long long>(limits.max_buffer_bytes / sizeof(float));
  const auto halo = static_cast<long long>(halo_);
  // Within one buffer: the ring's L slots of C + H entries, and the distances one chunk's
  // enhancement reads (C + H + 2R).
  long long entries = std::min(floats / static_cast<long long>(length_) - halo,
                               floats - halo - 2LL * params.enhancement_radius);
  if (entries >= static_cast<long long>(limits.local_size))
    entries -= entries % limits.local_size;  // whole workgroups per chunk
  if (entries < 1)
    throw std::invalid_argument(
        "SequenceSearchParams: length " + std::to_string(length_) + " and enhancement_radius " +
        std::to_string(params.enhancement_radius) + " exceed the device's storage-buffer limit");
  chunk_entries_ = static_cast<std::size_t>(entries);
  const std::size_t table = offsets_.size() + length_ + 2 * params.speeds.size();
  lines_staging_ = Buffer(*context_, table * sizeof(std::uint32_t), MemoryUse::kUpload,
                          "sequence_search.lines_staging");
  lines_ =
      Buffer(*context_, table * sizeof(std::uint32_t), MemoryUse::kDevice, "sequence_search.lines");
  std::memcpy(lines_staging_.mapped(), offsets_.data(), offsets_.size() * sizeof(std::uint32_t));
}

long long VulkanSequenceSearch::chunk_base(std::size_t c) const {
  return static_cast<long long>(c * chunk_entries_) - static_cast<long long>(halo_);
}

std::size_t VulkanSequenceSearch::chunks_reached(std::size_t n) const {
  return (n + halo_ + chunk_entries_ - 1) / chunk_entries_;  // chunks c with c*C - H < n
}

// long: one submission read top to bottom: the line table, the chunks' dispatches, then the
// host's reduction of their workgroup minima; all share the Dispatch list.
SequenceResult VulkanSequenceSearch::search(std::size_t end_begin, std::size_t end_end,
                                            std::vector<float>* scores) {
  check_search_ready(columns_, length_);
  const std::size_t n = lengths_[newest_];
  end_end = std::min(end_end, n);
  if (scores) scores->assign(n, SequenceResult::kNoScore);
  if (end_begin >= end_end) return {};
  const std::uint32_t local = context_->limits().local_size;
  const VkDeviceSize max_bytes = context_->limits().max_buffer_bytes;

  // The table's slots and valid ends for this frame, copied to device memory below (every
  // invocation reads all of it; host memory would be read across the bus on a discrete GPU). A
  // line of speed s through end j is valid iff offset <= j < length + offset in every column.
  auto* table = static_cast<std::uint32_t*>(lines_staging_.mapped()) + offsets_.size();
  for (std::size_t k = 0; k < length_; ++k) table[k] = static_cast<std::uint32_t>(slot(k));
  std::uint32_t* valid = table + length_;
  for (std::size_t s = 0; s < params_.speeds.size(); ++s) {
    std::size_t first = 0, last = n;
    for (std::size_t k = 0; k < length_; ++k) {
      const auto offset = static_cast<std::size_t>(offsets_[s * length_ + k]);
      first = std::max(first, offset);
      last = std::min(last, lengths_[slot(k)] + offset);
    }
    valid[2 * s] = static_cast<std::uint32_t>(first);
    valid[2 * s + 1] = static_cast<std::uint32_t>(std::max(first, last));
  }

  std::vector<Searched> dispatches;
  for (std::size_t c = end_begin / chunk_entries_; c * chunk_entries_ < end_end; ++c) {
    Searched d{c, std::max(end_begin, c * chunk_entries_),
               std::min(end_end, (c + 1) * chunk_entries_)};
    chunks_[c].scores.reserve((d.end - c * chunk_entries_) * sizeof(float), max_bytes, commands_);
    chunks_[c].group_best.reserve(ceil_div(d.end - d.first, local) * 8,
                                  ceil_div(chunk_entries_, local) * 8, commands_);
    dispatches.push_back(d);
  }
  const VkDeviceSize pair_bytes = 2 * dispatches.size() * 2 * sizeof(std::uint32_t);
  if (!partials_ || partials_.size() < pair_bytes) {
    partials_ = Buffer(*context_, std::max<VkDeviceSize>(pair_bytes, 256), MemoryUse::kDevice,
                       "sequence_search.partials");
    partials_readback_ = Buffer(*context_, partials_.size(), MemoryUse::kReadback,
                                "sequence_search.partials_readback");
  }
  if (scores && (!scores_readback_ || scores_readback_.size() < n * sizeof(float)))
    scores_readback_ = Buffer(*context_, std::max<VkDeviceSize>(2 * n * sizeof(float), 4096),
                              MemoryUse::kReadback, "sequence_search.scores_readback");

  search_.reset_sets();
  VkCommandBuffer cmd = commands_.begin();
  copy_buffer(cmd, lines_staging_, 0, lines_, 0, lines_.size());
  // The table copy above -> the search's reads.
  memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  // The enhancement writes of earlier submissions -> the search's reads.
  memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  for (const Searched& d : dispatches) {
    Chunk& chunk = chunks_[d.chunk];
    VkDescriptorSet set = search_.make_set(
        {&chunk.ring, &lines_, &chunk.scores.buffer(), &chunk.group_best.buffer()});
    SearchPush push{0,
                    static_cast<std::uint32_t>(d.first),
                    static_cast<std::uint32_t>(d.end - d.first),
                    static_cast<std::uint32_t>(d.chunk * chunk_entries_),
                    static_cast<std::int32_t>(chunk_base(d.chunk)),
                    static_cast<std::uint32_t>(chunk.stride)};
    search_.bind(cmd, set, &push, sizeof(push));
    dispatch_sliced(cmd, search_, ceil_div(d.end - d.first, local));
  }
  record_reduction(cmd, dispatches);
  // The reduction's pairs and the search's scores -> the copies' reads.
  memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                 VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
  copy_buffer(cmd, partials_, 0, partials_readback_, 0, pair_bytes);
  if (scores)
    for (const Searched& d : dispatches)
      copy_buffer(cmd, chunks_[d.chunk].scores.buffer(),
                  (d.first - d.chunk * chunk_entries_) * sizeof(float), scores_readback_,
                  d.first * sizeof(float), (d.end - d.first) * sizeof(float));
  // The copies -> the host's reads after the fence.
  memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                 VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
  commands_.submit_and_wait();

  // The chunks' pairs in chunk (so end) order with strict comparisons: ties go to the lowest
  // end; a score of +infinity is no end.
  const auto* pairs = static_cast<const std::uint32_t*>(partials_readback_.mapped());
  auto lowest = [&](std::size_t first_pair, float* score, std::int64_t* end) {
    for (std::size_t i = 0; i < dispatches.size(); ++i) {
      float s;
      std::memcpy(&s, &pairs[2 * (first_pair + i)], sizeof(float));
      if (s < *score) {
        *score = s;
        *end = static_cast<std::int64_t>(pairs[2 * (first_pair + i) + 1]);
      }
    }
  };
  SequenceResult result;
  lowest(0, &result.score, &result.end);
  if (result.end >= 0) lowest(dispatches.size(), &result.second_score, &result.second_end);
  if (scores)
    for (const Searched& d : dispatches)
      std::memcpy(scores->data() + d.first,
                  static_cast<const float*>(scores_readback_.mapped()) + d.first,
                  (d.end - d.first) * sizeof(float));
  return result;
}

std::vector<float> VulkanSequenceSearch::enhanced_column() const {
  if (columns_ == 0) return {};
  const std::size_t n = lengths_[newest_];
  if (!readback_ || readback_.size() < n * sizeof(float))
    readback_ = Buffer(*context_, std::max<VkDeviceSize>(2 * n * sizeof(float), 4096),
                       MemoryUse::kReadback, "sequence_search.readback");
  VkCommandBuffer cmd = commands_.begin();
  // The enhancement writes of earlier submissions -> these copies' reads.
  memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                 VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
  for (std::size_t c = 0; c * chunk_entries_ < n; ++c) {
    const std::size_t first = c * chunk_entries_, end = std::min(n, first + chunk_entries_);
    const std::size_t index = newest_ * chunks_[c].stride + halo_;  // entry `first` in the slot
    copy_buffer(cmd, chunks_[c].ring, index * sizeof(float), readback_, first * sizeof(float),
                (end - first) * sizeof(float));
  }
  // The copies -> the host's reads after the fence.
  memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                 VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
  commands_.submit_and_wait();
  std::vector<float> out(n);
  std::memcpy(out.data(), readback_.mapped(), n * sizeof(float));
  return out;
}

}  // namespace ratslam::engine::vulkan
