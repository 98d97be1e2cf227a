// Internal: the Vulkan backend's kernels. One .cpp per shader stem: sad_match.cpp (the SAD
// store: append, match), similarity_matrix.cpp (its similarity()), gist_distance.cpp,
// posecell_step.cpp. Stores share the backend's Context (shared_ptr: a store may outlive the
// backend object). Not thread-safe: one store is used from one thread at a time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "ratslam/engine/gist_distance.hpp"
#include "ratslam/engine/posecell_step.hpp"
#include "ratslam/engine/sad_match.hpp"
#include "vulkan/buffer.hpp"
#include "vulkan/command.hpp"
#include "vulkan/context.hpp"
#include "vulkan/pipeline.hpp"

namespace ratslam::engine::vulkan {

//! Templates live in chunks: each chunk's buffers stay within limits().max_buffer_bytes, so a
//! store can exceed maxStorageBufferRange; each chunk is one or more dispatches.
struct SadChunk {
  std::size_t first = 0;        //!< store index of its first template
  std::size_t count = 0;        //!< templates held
  GrowableBuffer templates;     //!< packed pixels, stride_words uints per template (device)
  GrowableBuffer sums;          //!< uint pixel sum per template (device)
  GrowableBuffer per_template;  //!< uvec2 (sad, offset) per template (readback)
  GrowableBuffer group_best;    //!< uvec4 (sad, chunk index, offset, read) per group (readback)
  GrowableBuffer similarity;    //!< uint per (query of a batch, template) (readback)
};

class VulkanSadStore final : public SadTemplateStore {
 public:
  VulkanSadStore(std::shared_ptr<Context> context, const SadShape& shape);

  void append(const std::uint8_t* pixels, std::size_t count) override;
  std::size_t size() const override { return size_; }
  SadMatch match(const std::uint8_t* query, const SadQuery& options,
                 SadPerTemplate* per_template) override;
  void similarity(const std::uint8_t* queries, std::size_t count, std::uint32_t* out) override;

 private:
  std::vector<std::uint32_t> spec_constants() const;
  //! Packs `count` images into `words` (stride_words_ each) and returns nothing; zero padding.
  void pack(const std::uint8_t* pixels, std::size_t count, std::uint32_t* words) const;
  void ensure_staging(VkDeviceSize bytes);

  std::shared_ptr<Context> context_;
  std::size_t pixels_ = 0;  // width * height
  std::uint32_t stride_words_ = 0;
  std::size_t chunk_capacity_ = 0;  // most templates per chunk
  std::size_t size_ = 0;
  std::vector<SadChunk> chunks_;
  CommandStream commands_;
  ComputePipeline match_pipeline_;
  std::unique_ptr<ComputePipeline> similarity_pipeline_;  // created on first use
  Buffer staging_;                                        // uploads (templates, sums, queries)
  Buffer query_;                                          // one packed query (device)
  GrowableBuffer queries_;  // a batch of packed queries for similarity() (device)
};

class VulkanGistStore final : public GistStore {
 public:
  VulkanGistStore(std::shared_ptr<Context> context, std::size_t dimension);

  void append(const float* vectors, std::size_t count) override;
  void update(std::size_t index, const float* vector) override;
  std::size_t size() const override { return size_; }
  GistMatch match(const float* query, std::vector<float>* distances) override;

 private:
  struct Chunk {
    std::size_t first = 0;
    std::size_t count = 0;
    GrowableBuffer vectors;     // dimension floats per vector (device)
    GrowableBuffer distances;   // float per vector (readback)
    GrowableBuffer group_best;  // uvec2 (distance bits, chunk index) per group (readback)
  };
  void ensure_staging(VkDeviceSize bytes);

  std::shared_ptr<Context> context_;
  std::size_t chunk_capacity_ = 0;
  std::size_t size_ = 0;
  std::vector<Chunk> chunks_;
  CommandStream commands_;
  ComputePipeline pipeline_;
  Buffer staging_;
  Buffer query_;
};

//! The pose-cell step: two convolution passes on the device, sum and normalisation on the host.
class VulkanPosecellStep {
 public:
  explicit VulkanPosecellStep(std::shared_ptr<Context> context);
  void run(double* grid, const PoseCellStepParams& params);

 private:
  void prepare(const PoseCellStepParams& params);  // pipelines and buffers for this geometry

  std::shared_ptr<Context> context_;
  CommandStream commands_;
  std::vector<int> geometry_;  // dim_xy, dim_th, excite_dim, inhibit_dim of the pipelines
  std::unique_ptr<ComputePipeline> excite_;
  std::unique_ptr<ComputePipeline> inhibit_;
  Buffer staging_;  // grid, excite weights, inhibit weights (floats, back to back)
  Buffer activity_, excite_weights_, inhibit_weights_, excited_, result_;
};

}  // namespace ratslam::engine::vulkan
