// Vulkan batch SAD (shaders/sad_match.comp): the template store, resident on the device in
// chunks, and one query against all of it. Integer arithmetic throughout, so the results equal
// the reference backend's exactly.
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "read_range_check.hpp"
#include "vulkan/chunk_naming.hpp"
#include "vulkan/vulkan_kernels.hpp"

namespace ratslam::engine::vulkan {
namespace {

struct SadMatchPush {  // shaders/sad_match.comp `Push`
  std::uint32_t group_base;
  std::uint32_t count;
  std::uint32_t query_sum;
  std::uint32_t max_sum_difference;
};

}  // namespace

VulkanSadStore::VulkanSadStore(std::shared_ptr<Context> context, const SadShape& shape)
    : SadTemplateStore((shape.validate(), shape)),
      context_(std::move(context)),
      pixels_(static_cast<std::size_t>(shape.width) * shape.height),
      stride_words_(static_cast<std::uint32_t>(ceil_div(pixels_, 4))),
      commands_(*context_),
      match_pipeline_(*context_, Kernel::kSadMatch, spec_constants(), 5, sizeof(SadMatchPush)),
      // At least 64 wide: lavapipe stops a shader loop after 65,535 iterations, and one
      // invocation would loop over every workgroup of a chunk.
      reduce_pipeline_(*context_, Kernel::kSadReduce,
                       {std::max<std::uint32_t>(context_->limits().local_size, 64u)}, 2,
                       sizeof(SadReducePush)),
      query_(*context_, VkDeviceSize{stride_words_} * 4u, MemoryUse::kDevice, "sad_match.query"),
      queries_(*context_, MemoryUse::kDevice, "similarity_matrix.queries", false),
      listed_(*context_, MemoryUse::kDevice, "sad_listed.indices", false),
      listed_out_(*context_, MemoryUse::kDevice, "sad_listed.entries", false),
      listed_best_(*context_, 16, MemoryUse::kReadback, "sad_listed.best"),
      stretches_(*context_, MemoryUse::kDevice, "sad_stretches.stretches", false),
      stretches_out_(*context_, MemoryUse::kReadback, "sad_stretches.best", false) {
  const Limits& limits = context_->limits();
  const VkDeviceSize stride_bytes = VkDeviceSize{stride_words_} * 4u;
  // Every per-chunk buffer within max_buffer_bytes: pixels, 8-byte results, 16-byte group bests.
  chunk_capacity_ =
      std::min<std::uint64_t>({limits.max_buffer_bytes / stride_bytes, limits.max_buffer_bytes / 8,
                               limits.max_buffer_bytes / 16 * limits.local_size});
  if (chunk_capacity_ == 0)
    throw std::invalid_argument("SadShape: a " + std::to_string(stride_bytes) +
                                "-byte template exceeds the device's storage-buffer limit of " +
                                std::to_string(limits.max_buffer_bytes) + " bytes");
}

std::vector<std::uint32_t> VulkanSadStore::spec_constants() const {
  // shaders/sad_common.glsl constant_id 0..6
  return {context_->limits().local_size,
          static_cast<std::uint32_t>(shape_.width),
          static_cast<std::uint32_t>(shape_.height),
          static_cast<std::uint32_t>(shape_.shift),
          static_cast<std::uint32_t>(shape_.step),
          shape_.panoramic ? 1u : 0u,
          stride_words_};
}

void VulkanSadStore::pack(const std::uint8_t* pixels, std::size_t count,
                          std::uint32_t* words) const {
  std::memset(words, 0, count * stride_words_ * 4u);
  for (std::size_t t = 0; t < count; ++t) {
    const std::uint8_t* image = pixels + t * pixels_;
    std::uint32_t* out = words + t * stride_words_;
    for (std::size_t i = 0; i < pixels_; ++i)
      out[i >> 2] |= static_cast<std::uint32_t>(image[i]) << ((i & 3u) * 8u);
  }
}

void VulkanSadStore::ensure_staging(VkDeviceSize bytes) {
  if (staging_ && staging_.size() >= bytes) return;
  staging_ = Buffer(*context_, std::max<VkDeviceSize>(bytes, 4096), MemoryUse::kUpload,
                    "sad_match.staging");
}

void VulkanSadStore::append(const std::uint8_t* pixels, std::size_t count) {
  const VkDeviceSize stride_bytes = VkDeviceSize{stride_words_} * 4u;
  const std::uint32_t local = context_->limits().local_size;
  const std::size_t batch_limit = std::max<std::size_t>(1, kStagingBytes / (stride_bytes + 4));
  while (count > 0) {
    if (chunks_.empty() || chunks_.back().count == chunk_capacity_) {
      SadChunk chunk;
      const std::size_t k = chunks_.size();
      chunk.first = size_;
      chunk.templates = GrowableBuffer(*context_, MemoryUse::kDevice,
                                       chunk_buffer_name("sad_match", "templates", k), true);
      chunk.sums = GrowableBuffer(*context_, MemoryUse::kDevice,
                                  chunk_buffer_name("sad_match", "template_sums", k), true);
      chunk.per_template = GrowableBuffer(*context_, MemoryUse::kDevice,
                                          chunk_buffer_name("sad_match", "per_template", k), false);
      chunk.per_template_read =
          GrowableBuffer(*context_, MemoryUse::kReadback,
                         chunk_buffer_name("sad_match", "per_template_read", k), false);
      chunk.group_best = GrowableBuffer(*context_, MemoryUse::kDevice,
                                        chunk_buffer_name("sad_match", "group_best", k), false);
      chunk.best =
          Buffer(*context_, 16, MemoryUse::kReadback, chunk_buffer_name("sad_match", "best", k));
      chunk.similarity = GrowableBuffer(*context_, MemoryUse::kReadback,
                                        chunk_buffer_name("sad_match", "similarity", k), false);
      chunk.column = GrowableBuffer(*context_, MemoryUse::kDevice,
                                    chunk_buffer_name("sad_match", "column", k), false);
      chunks_.push_back(std::move(chunk));
    }
    SadChunk& chunk = chunks_.back();
    const std::size_t n = std::min({count, chunk_capacity_ - chunk.count, batch_limit});
    const std::size_t total = chunk.count + n;

    ensure_staging(n * (stride_bytes + 4));
    auto* words = static_cast<std::uint32_t*>(staging_.mapped());
    auto* sums = words + n * stride_words_;
    pack(pixels, n, words);
    for (std::size_t t = 0; t < n; ++t) {
      std::uint32_t sum = 0;  // < 2^32: SadShape::validate() bounds width * height
      for (std::size_t i = 0; i < pixels_; ++i) sum += pixels[t * pixels_ + i];
      sums[t] = sum;
    }

    chunk.templates.reserve(total * stride_bytes, chunk_capacity_ * stride_bytes, commands_);
    chunk.sums.reserve(total * 4, chunk_capacity_ * 4, commands_);
    chunk.per_template.reserve(total * 8, chunk_capacity_ * 8, commands_);
    chunk.group_best.reserve(ceil_div(total, local) * 16, ceil_div(chunk_capacity_, local) * 16,
                             commands_);
    VkCommandBuffer cmd = commands_.begin();
    copy_buffer(cmd, staging_, 0, chunk.templates.buffer(), chunk.count * stride_bytes,
                n * stride_bytes);
    copy_buffer(cmd, staging_, n * stride_bytes, chunk.sums.buffer(), chunk.count * 4, n * 4);
    commands_.submit_and_wait();

    chunk.count = total;
    size_ += n;
    pixels += n * pixels_;
    count -= n;
  }
}

void VulkanSadStore::read(std::size_t first, std::size_t count, std::uint8_t* out) {
  check_read_range("SadTemplateStore", first, count, size_);
  const VkDeviceSize stride_bytes = VkDeviceSize{stride_words_} * 4u;
  const std::size_t batch_limit = std::max<std::size_t>(1, kStagingBytes / stride_bytes);
  while (count > 0) {
    const SadChunk& chunk = chunks_[first / chunk_capacity_];  // every chunk but the last is full
    const std::size_t n = std::min({count, chunk.first + chunk.count - first, batch_limit});
    if (!read_back_ || read_back_.size() < n * stride_bytes)
      read_back_ = Buffer(*context_, std::max<VkDeviceSize>(n * stride_bytes, 4096),
                          MemoryUse::kReadback, "sad_match.read_back");
    VkCommandBuffer cmd = commands_.begin();
    copy_buffer(cmd, chunk.templates.buffer(), (first - chunk.first) * stride_bytes, read_back_, 0,
                n * stride_bytes);
    commands_.submit_and_wait();
    const auto* words = static_cast<const std::uint32_t*>(read_back_.mapped());
    for (std::size_t t = 0; t < n; ++t)  // as pack() made them: four pixels a word, first lowest
      for (std::size_t i = 0; i < pixels_; ++i)
        out[t * pixels_ + i] =
            static_cast<std::uint8_t>(words[t * stride_words_ + (i >> 2)] >> ((i & 3u) * 8u));
    first += n;
    count -= n;
    out += n * pixels_;
  }
}

SadMatch VulkanSadStore::match(const std::uint8_t* query, const SadQuery& options,
                               SadPerTemplate* per_template) {
  SadMatch best;
  if (per_template) {
    per_template->sad.assign(size_, SadMatch::kNoMatch);
    per_template->offset.assign(size_, 0);
  }
  if (size_ == 0) return best;
  const std::uint32_t local = context_->limits().local_size;

  ensure_staging(VkDeviceSize{stride_words_} * 4u);
  pack(query, 1, static_cast<std::uint32_t*>(staging_.mapped()));
  SadMatchPush push{};
  for (std::size_t i = 0; i < pixels_; ++i) push.query_sum += query[i];
  push.max_sum_difference = static_cast<std::uint32_t>(std::min<std::uint64_t>(
      options.max_sum_difference, std::numeric_limits<std::uint32_t>::max()));

  const std::size_t chunks = chunks_.size();
  if (per_template)
    for (SadChunk& chunk : chunks_)
      chunk.per_template_read.reserve(chunk.count * 8, chunk_capacity_ * 8, commands_);

  match_pipeline_.reset_sets();
  reduce_pipeline_.reset_sets();
  VkCommandBuffer cmd = commands_.begin();
  copy_buffer(cmd, staging_, 0, query_, 0, query_.size());
  // The query copy above (and the template uploads of earlier submissions) -> the shader's reads.
  memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  for (SadChunk& chunk : chunks_) {
    VkDescriptorSet set =
        match_pipeline_.make_set({&chunk.templates.buffer(), &chunk.sums.buffer(), &query_,
                                  &chunk.per_template.buffer(), &chunk.group_best.buffer()});
    push.count = static_cast<std::uint32_t>(chunk.count);
    match_pipeline_.bind(cmd, set, &push, sizeof(push));
    dispatch_sliced(cmd, match_pipeline_, ceil_div(chunk.count, local));
  }
  // The per-workgroup bests (and per-template results) -> the reduction's (and copies') reads.
  memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                 VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT);
  for (std::size_t c = 0; c < chunks; ++c) {
    SadChunk& chunk = chunks_[c];
    const SadReducePush reduce{0, static_cast<std::uint32_t>(ceil_div(chunk.count, local))};
    reduce_pipeline_.bind(cmd, reduce_pipeline_.make_set({&chunk.group_best.buffer(), &chunk.best}),
                          &reduce, sizeof(reduce));
    dispatch_sliced(cmd, reduce_pipeline_, 1);
    context_->count_shader_readback(16);
    if (per_template)
      copy_buffer(cmd, chunk.per_template.buffer(), 0, chunk.per_template_read.buffer(), 0,
                  chunk.count * 8);
  }
  // The reduction's writes and the copies -> the host's reads after the fence.
  memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                 VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT,
                 VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
  commands_.submit_and_wait();

  // Chunks in index order with a strict <: ties keep the lowest index.
  for (const SadChunk& chunk : chunks_) {
    const auto* entry = static_cast<const std::uint32_t*>(chunk.best.mapped());
    best.templates_read += entry[3];
    if (entry[0] < best.sad) {
      best.sad = entry[0];
      best.template_index = static_cast<std::int64_t>(chunk.first + entry[1]);
      best.offset = static_cast<int>(entry[2]);
    }
    if (per_template) {
      const auto* results =
          static_cast<const std::uint32_t*>(chunk.per_template_read.buffer().mapped());
      for (std::size_t t = 0; t < chunk.count; ++t) {
        per_template->sad[chunk.first + t] = results[2 * t];
        per_template->offset[chunk.first + t] = static_cast<std::int32_t>(results[2 * t + 1]);
      }
    }
  }
  return best;
}

}  // namespace ratslam::engine::vulkan
