// Vulkan batch Gist distance (shaders/gist_distance.comp): float vectors resident on the device
// in chunks, one query against all of them. Float sums in a different order from the reference
// (which accumulates in double): distances agree within a relative 1e-5.
#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "read_range_check.hpp"
#include "vulkan/chunk_naming.hpp"
#include "vulkan/vulkan_kernels.hpp"

namespace ratslam::engine::vulkan {
namespace {

struct GistPush {  // shaders/gist_distance.comp `Push`
  std::uint32_t group_base;
  std::uint32_t count;
};

std::size_t checked_dimension(std::size_t dimension) {
  if (dimension == 0) throw std::invalid_argument("GistStore: dimension must be >= 1");
  return dimension;
}

}  // namespace

VulkanGistStore::VulkanGistStore(std::shared_ptr<Context> context, std::size_t dimension)
    : GistStore(checked_dimension(dimension)),
      context_(std::move(context)),
      commands_(*context_),
      pipeline_(*context_, Kernel::kGistDistance,
                {context_->limits().local_size, static_cast<std::uint32_t>(dimension)}, 4,
                sizeof(GistPush)),
      query_(*context_, dimension * sizeof(float), MemoryUse::kDevice, "gist_distance.query") {
  const Limits& limits = context_->limits();
  chunk_capacity_ = std::min<std::uint64_t>({limits.max_buffer_bytes / (dimension * sizeof(float)),
                                             limits.max_buffer_bytes / 8 * limits.local_size});
  if (chunk_capacity_ == 0)
    throw std::invalid_argument("GistStore: dimension " + std::to_string(dimension) +
                                " exceeds the device's storage-buffer limit");
}

void VulkanGistStore::ensure_staging(VkDeviceSize bytes) {
  if (staging_ && staging_.size() >= bytes) return;
  staging_ = Buffer(*context_, std::max<VkDeviceSize>(bytes, 4096), MemoryUse::kUpload,
                    "gist_distance.staging");
}

void VulkanGistStore::append(const float* vectors, std::size_t count) {
  const VkDeviceSize vector_bytes = dimension_ * sizeof(float);
  const std::uint32_t local = context_->limits().local_size;
  const std::size_t batch_limit = std::max<std::size_t>(1, kStagingBytes / vector_bytes);
  while (count > 0) {
    if (chunks_.empty() || chunks_.back().count == chunk_capacity_) {
      Chunk chunk;
      const std::size_t k = chunks_.size();
      chunk.first = size_;
      chunk.vectors = GrowableBuffer(*context_, MemoryUse::kDevice,
                                     chunk_buffer_name("gist_distance", "vectors", k), true);
      chunk.distances = GrowableBuffer(*context_, MemoryUse::kReadback,
                                       chunk_buffer_name("gist_distance", "distances", k), false);
      chunk.group_best = GrowableBuffer(*context_, MemoryUse::kReadback,
                                        chunk_buffer_name("gist_distance", "group_best", k), false);
      chunk.column = GrowableBuffer(*context_, MemoryUse::kDevice,
                                    chunk_buffer_name("gist_distance", "column", k), false);
      chunk.column_groups =
          GrowableBuffer(*context_, MemoryUse::kDevice,
                         chunk_buffer_name("gist_distance", "column_groups", k), false);
      chunks_.push_back(std::move(chunk));
    }
    Chunk& chunk = chunks_.back();
    const std::size_t n = std::min({count, chunk_capacity_ - chunk.count, batch_limit});
    const std::size_t total = chunk.count + n;
    ensure_staging(n * vector_bytes);
    std::memcpy(staging_.mapped(), vectors, n * vector_bytes);
    chunk.vectors.reserve(total * vector_bytes, chunk_capacity_ * vector_bytes, commands_);
    chunk.distances.reserve(total * 4, chunk_capacity_ * 4, commands_);
    chunk.group_best.reserve(ceil_div(total, local) * 8, ceil_div(chunk_capacity_, local) * 8,
                             commands_);
    VkCommandBuffer cmd = commands_.begin();
    copy_buffer(cmd, staging_, 0, chunk.vectors.buffer(), chunk.count * vector_bytes,
                n * vector_bytes);
    commands_.submit_and_wait();
    chunk.count = total;
    size_ += n;
    vectors += n * dimension_;
    count -= n;
  }
}

void VulkanGistStore::read(std::size_t first, std::size_t count, float* out) {
  check_read_range("GistStore", first, count, size_);
  const VkDeviceSize vector_bytes = dimension_ * sizeof(float);
  const std::size_t batch_limit = std::max<std::size_t>(1, kStagingBytes / vector_bytes);
  while (count > 0) {
    const Chunk& chunk = chunks_[first / chunk_capacity_];  // every chunk but the last is full
    const std::size_t n = std::min({count, chunk.first + chunk.count - first, batch_limit});
    if (!read_back_ || read_back_.size() < n * vector_bytes)
      read_back_ = Buffer(*context_, std::max<VkDeviceSize>(n * vector_bytes, 4096),
                          MemoryUse::kReadback, "gist_distance.read_back");
    VkCommandBuffer cmd = commands_.begin();
    copy_buffer(cmd, chunk.vectors.buffer(), (first - chunk.first) * vector_bytes, read_back_, 0,
                n * vector_bytes);
    commands_.submit_and_wait();
    std::memcpy(out, read_back_.mapped(), n * vector_bytes);
    first += n;
    count -= n;
    out += n * dimension_;
  }
}

void VulkanGistStore::update(std::size_t index, const float* vector) {
  if (index >= size_)
    throw std::out_of_range("GistStore::update: index " + std::to_string(index) + " >= size " +
                            std::to_string(size_));
  const VkDeviceSize vector_bytes = dimension_ * sizeof(float);
  const Chunk& chunk = chunks_[index / chunk_capacity_];  // every chunk but the last is full
  ensure_staging(vector_bytes);
  std::memcpy(staging_.mapped(), vector, vector_bytes);
  VkCommandBuffer cmd = commands_.begin();
  copy_buffer(cmd, staging_, 0, chunk.vectors.buffer(), (index - chunk.first) * vector_bytes,
              vector_bytes);
  commands_.submit_and_wait();
}

std::vector<DeviceColumnPart> VulkanGistStore::record_column(VkCommandBuffer cmd,
                                                             const float* query, std::size_t n) {
  const std::uint32_t local = context_->limits().local_size;
  ensure_staging(query_.size());
  std::memcpy(staging_.mapped(), query, query_.size());
  std::vector<DeviceColumnPart> parts;
  for (Chunk& chunk : chunks_) {
    if (chunk.first >= n) break;
    // Outputs only (no contents kept): no submission, so this may run while `cmd` records.
    chunk.column.reserve(chunk.count * 4, chunk_capacity_ * 4, commands_);
    chunk.column_groups.reserve(ceil_div(chunk.count, local) * 8,
                                ceil_div(chunk_capacity_, local) * 8, commands_);
    parts.push_back({chunk.first, std::min(chunk.count, n - chunk.first), &chunk.column.buffer()});
  }
  pipeline_.reset_sets();
  copy_buffer(cmd, staging_, 0, query_, 0, query_.size());
  // The query copy above (and the vector uploads of earlier submissions) -> the shader's reads.
  memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  for (std::size_t c = 0; c < parts.size(); ++c) {
    VkDescriptorSet set =
        pipeline_.make_set({&chunks_[c].vectors.buffer(), &query_, &chunks_[c].column.buffer(),
                            &chunks_[c].column_groups.buffer()});
    GistPush push{0, static_cast<std::uint32_t>(parts[c].count)};
    pipeline_.bind(cmd, set, &push, sizeof(push));
    dispatch_sliced(cmd, pipeline_, ceil_div(parts[c].count, local));
  }
  return parts;
}

GistMatch VulkanGistStore::match(const float* query, std::vector<float>* distances) {
  GistMatch best;
  if (distances) distances->assign(size_, 0.0f);
  if (size_ == 0) return best;
  const std::uint32_t local = context_->limits().local_size;
  ensure_staging(query_.size());
  std::memcpy(staging_.mapped(), query, query_.size());

  pipeline_.reset_sets();
  VkCommandBuffer cmd = commands_.begin();
  copy_buffer(cmd, staging_, 0, query_, 0, query_.size());
  // The query copy above (and the vector uploads of earlier submissions) -> the shader's reads.
  memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  for (Chunk& chunk : chunks_) {
    VkDescriptorSet set = pipeline_.make_set(
        {&chunk.vectors.buffer(), &query_, &chunk.distances.buffer(), &chunk.group_best.buffer()});
    GistPush push{0, static_cast<std::uint32_t>(chunk.count)};
    pipeline_.bind(cmd, set, &push, sizeof(push));
    dispatch_sliced(cmd, pipeline_, ceil_div(chunk.count, local));
    context_->count_shader_readback(chunk.count * 4 + ceil_div(chunk.count, local) * 8);
  }
  // The shader's distance writes -> the host's reads after the fence.
  memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                 VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
  commands_.submit_and_wait();

  for (const Chunk& chunk : chunks_) {
    const auto* groups = static_cast<const std::uint32_t*>(chunk.group_best.buffer().mapped());
    for (std::uint64_t g = 0; g < ceil_div(chunk.count, local); ++g) {
      float distance;
      std::memcpy(&distance, &groups[2 * g], sizeof(distance));
      if (distance < best.distance) {  // strict, in index order: ties keep the lowest index
        best.distance = distance;
        best.index = static_cast<std::int64_t>(chunk.first + groups[2 * g + 1]);
      }
    }
    if (distances)
      std::memcpy(distances->data() + chunk.first, chunk.distances.buffer().mapped(),
                  chunk.count * sizeof(float));
  }
  return best;
}

}  // namespace ratslam::engine::vulkan
