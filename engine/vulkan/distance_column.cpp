// VulkanSequenceSearch's columns straight from a Vulkan store (shaders/distance_column.comp): one
// submission records the store's kernel for the query (only the query goes up), the conversion
// of its output into each search chunk's raw buffer (device to device) and the enhancement, so
// the column never crosses to the host; newest_distances() then copies back only the entries
// asked for: the store's own values (SAD, squared L2), converted on the host exactly as the host
// path converts them, so a match error is the same on every backend.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "column_check.hpp"
#include "vulkan/chunk_naming.hpp"
#include "vulkan/vulkan_kernels.hpp"

namespace ratslam::engine::vulkan {
namespace {

struct ConvertPush {  // shaders/distance_column.comp `Push`
  std::uint32_t group_base;
  std::uint32_t count;
  std::uint32_t source_first;
  std::uint32_t raw_first;
  std::uint32_t squared_l2;
  float scale;
};

}  // namespace

void VulkanSequenceSearch::record_conversion(VkCommandBuffer cmd,
                                             const std::vector<DeviceColumnPart>& parts,
                                             const std::vector<Span>& spans, bool squared_l2,
                                             float scale) {
  if (!convert_)
    convert_ = std::make_unique<ComputePipeline>(
        *context_, Kernel::kDistanceColumn,
        std::vector<std::uint32_t>{context_->limits().local_size}, 3, sizeof(ConvertPush));
  convert_->reset_sets();
  // The store kernel's writes -> the conversion's reads.
  memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  const std::uint32_t local = context_->limits().local_size;
  // Each search chunk's raw range from every store chunk that holds part of it.
  for (std::size_t c = 0; c < spans.size(); ++c)
    for (const DeviceColumnPart& part : parts) {
      const std::size_t first = std::max(spans[c].raw_first, part.first);
      const std::size_t end = std::min(spans[c].raw_end, part.first + part.count);
      if (first >= end) continue;
      VkDescriptorSet set =
          convert_->make_set({part.values, &chunks_[c].raw.buffer(), &chunks_[c].kept.buffer()});
      ConvertPush push{0,
                       static_cast<std::uint32_t>(end - first),
                       static_cast<std::uint32_t>(first - part.first),
                       static_cast<std::uint32_t>(first - spans[c].raw_first),
                       squared_l2 ? 1u : 0u,
                       scale};
      convert_->bind(cmd, set, &push, sizeof(push));
      dispatch_sliced(cmd, *convert_, ceil_div(end - first, local));
    }
  // The conversion's writes -> the enhancement's reads.
  memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
}

void VulkanSequenceSearch::reserve_kept(const std::vector<Span>& spans) {
  for (std::size_t c = 0; c < spans.size(); ++c)
    chunks_[c].kept.reserve((spans[c].raw_end - spans[c].raw_first) * sizeof(std::uint32_t),
                            context_->limits().max_buffer_bytes, commands_);
}

void VulkanSequenceSearch::push_sad_column(SadTemplateStore& store, const std::uint8_t* query,
                                           std::size_t n, double scale) {
  auto* own = dynamic_cast<VulkanSadStore*>(&store);
  if (!own) return SequenceSearch::push_sad_column(store, query, n, scale);
  check_column_source(n, store.size());
  std::vector<Span> spans = prepare_push(n);
  reserve_kept(spans);
  VkCommandBuffer cmd = commands_.begin();
  const std::vector<DeviceColumnPart> parts = own->record_column(cmd, query, n);
  record_conversion(cmd, parts, spans, false, static_cast<float>(scale));
  enhance_and_submit(cmd, n, std::move(spans));
  newest_source_ = Source::kSad;
  newest_scale_ = scale;
}

void VulkanSequenceSearch::push_gist_column(GistStore& store, const float* query, std::size_t n) {
  auto* own = dynamic_cast<VulkanGistStore*>(&store);
  if (!own) return SequenceSearch::push_gist_column(store, query, n);
  check_column_source(n, store.size());
  std::vector<Span> spans = prepare_push(n);
  reserve_kept(spans);
  VkCommandBuffer cmd = commands_.begin();
  const std::vector<DeviceColumnPart> parts = own->record_column(cmd, query, n);
  record_conversion(cmd, parts, spans, true, 1.0f);
  enhance_and_submit(cmd, n, std::move(spans));
  newest_source_ = Source::kSquaredL2;
}

void VulkanSequenceSearch::newest_distances(const std::size_t* entries, std::size_t count,
                                            float* out) const {
  check_distance_entries(entries, count, columns_, columns_ == 0 ? 0 : lengths_[newest_]);
  if (count == 0) return;
  if (!readback_ || readback_.size() < count * sizeof(float))
    readback_ = Buffer(*context_, std::max<VkDeviceSize>(count * sizeof(float), 4096),
                       MemoryUse::kReadback, "sequence_search.readback");
  VkCommandBuffer cmd = commands_.begin();
  // The conversion or upload writes of earlier submissions -> these copies' reads.
  memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                 VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT,
                 VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
  for (std::size_t k = 0; k < count; ++k) {
    // The first chunk whose output covers the entry holds it (raw, or kept for a store's column).
    const std::size_t j = entries[k];
    std::size_t c = 0;
    while (j >= spans_[c].out_end) ++c;
    const Buffer& from =
        newest_source_ == Source::kHost ? chunks_[c].raw.buffer() : chunks_[c].kept.buffer();
    copy_buffer(cmd, from, (j - spans_[c].raw_first) * sizeof(float), readback_, k * sizeof(float),
                sizeof(float));
  }
  // The copies -> the host's reads after the fence.
  memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                 VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
  commands_.submit_and_wait();
  const auto* values = static_cast<const std::uint32_t*>(readback_.mapped());
  for (std::size_t k = 0; k < count; ++k) {
    float value;
    std::memcpy(&value, &values[k], sizeof(value));
    // The host path's conversions (DistanceColumnStore::columns, sequence_search_columns.cpp).
    if (newest_source_ == Source::kSad)
      out[k] = static_cast<float>(values[k] * newest_scale_);
    else if (newest_source_ == Source::kSquaredL2)
      out[k] = std::sqrt(std::max(0.0f, value));
    else
      out[k] = value;
  }
}

}  // namespace ratslam::engine::vulkan
