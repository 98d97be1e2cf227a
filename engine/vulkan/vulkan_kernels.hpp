// Internal: the Vulkan backend's kernels. One .cpp per shader stem: sad_match.cpp (the SAD
// store: append, match), sad_listed.cpp (its match_among), sad_stretches.cpp (its min_sads),
// similarity_matrix.cpp (its similarity()), gist_distance.cpp, posecell_step.cpp,
// contrast_enhancement.cpp (VulkanSequenceSearch::push_column),
// distance_column.cpp (its columns straight from a store: push_sad_column, push_gist_column,
// newest_distances), sequence_search.cpp (the search) and sequence_reduce.cpp (its best and
// second score, reduced on the device); window_sequence_search.cpp runs the windowed search's
// three kernels (window_enhancement, window_lines, window_reduce) over sad_stretches' SADs. Stores
// share the backend's Context (shared_ptr: a store may outlive the backend object). Not
// thread-safe: one store is used from one thread at a time.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "ratslam/engine/gist_distance.hpp"
#include "ratslam/engine/posecell_step.hpp"
#include "ratslam/engine/sad_match.hpp"
#include "ratslam/engine/sequence_search.hpp"
#include "ratslam/engine/window_sequence_search.hpp"
#include "vulkan/buffer.hpp"
#include "vulkan/command.hpp"
#include "vulkan/context.hpp"
#include "vulkan/pipeline.hpp"

namespace ratslam::engine::vulkan {

//! A stretch of a distance column on the device, as a store's kernel wrote it: entries first ..
//! first + count - 1, one uint each from index 0 of `values` (a SAD, or the bits of a float
//! squared L2 distance). Valid until the store's next record_column or append.
struct DeviceColumnPart {
  std::size_t first = 0;
  std::size_t count = 0;
  const Buffer* values = nullptr;
};

//! Templates live in chunks: each chunk's buffers stay within limits().max_buffer_bytes, so a
//! store can exceed maxStorageBufferRange; each chunk is one or more dispatches.
struct SadChunk {
  std::size_t first = 0;             //!< store index of its first template
  std::size_t count = 0;             //!< templates held
  GrowableBuffer templates;          //!< packed pixels, stride_words uints per template (device)
  GrowableBuffer sums;               //!< uint pixel sum per template (device)
  GrowableBuffer per_template;       //!< uvec2 (sad, offset) per template (device)
  GrowableBuffer per_template_read;  //!< its copy, when a caller asks for it (readback)
  GrowableBuffer group_best;         //!< uvec4 (sad, chunk index, offset, read) per group (device)
  Buffer best;                       //!< the chunk's uvec4, reduced on the device (readback)
  GrowableBuffer similarity;         //!< uint per (query of a batch, template) (readback)
  GrowableBuffer column;             //!< uint best SAD per template of one query (device)
};

struct SadReducePush {  // shaders/sad_reduce.comp `Push` (sad_match.cpp, sad_listed.cpp)
  std::uint32_t group_base;
  std::uint32_t groups;
};

class VulkanSadStore final : public SadTemplateStore {
 public:
  VulkanSadStore(std::shared_ptr<Context> context, const SadShape& shape);

  void append(const std::uint8_t* pixels, std::size_t count) override;
  std::size_t size() const override { return size_; }
  SadMatch match(const std::uint8_t* query, const SadQuery& options,
                 SadPerTemplate* per_template) override;
  //! sad_listed.cpp: the listed templates on the device, their best reduced there (16 B back).
  SadMatch match_among(const std::uint8_t* query, const SadQuery& options,
                       const std::uint32_t* indices, std::size_t count) override;
  void similarity(const std::uint8_t* queries, std::size_t count, std::uint32_t* out) override;
  //! sad_stretches.cpp: the stretches on the device, 8 bytes a stretch up, one SAD each back.
  void min_sads(const std::uint8_t* query, const StoreRange* ranges, std::size_t count,
                std::uint32_t* out) override;
  void read(std::size_t first, std::size_t count, std::uint8_t* out) override;

  //! For VulkanSequenceSearch::push_sad_column: uploads `query` and records into `cmd` (of a
  //! stream on the same Context, recording) its best SAD against templates [0, n), n <= size(),
  //! into device buffers, one part per chunk. Nothing is submitted here.
  std::vector<DeviceColumnPart> record_column(VkCommandBuffer cmd, const std::uint8_t* query,
                                              std::size_t n);

  //! sad_stretches.cpp, for VulkanWindowSequenceSearch: records into `cmd` (a stream on the same
  //! Context, recording) the best SAD of each of `queries` packed images of `ring` (query q in
  //! slot (newest + slots - q) % slots, stride_words() words each) against the templates of the
  //! `count` ranges (each within size()), one range after another: query q's from entry q *
  //! out_stride of `out` (a device buffer of queries * out_stride uints). At most
  //! max_stretch_entries() entries in all (std::invalid_argument otherwise). The stretch table
  //! goes up through this store's own upload buffer: the caller submits and waits before it
  //! calls the store again. Nothing is submitted here.
  void record_stretches(VkCommandBuffer cmd, const Buffer& ring, std::uint32_t slots,
                        std::uint32_t newest, std::uint32_t queries, const StoreRange* ranges,
                        std::size_t count, const Buffer& out, std::size_t out_stride);
  std::size_t max_stretch_entries() const;
  std::uint32_t stride_words() const { return stride_words_; }
  //! One image packed as the shaders read it (stride_words() words, zero padding).
  void pack_query(const std::uint8_t* pixels, std::uint32_t* words) const {
    pack(pixels, 1, words);
  }

 private:
  std::vector<std::uint32_t> spec_constants() const;
  void make_similarity_pipeline();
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
  ComputePipeline reduce_pipeline_;  // sad_reduce.comp: each chunk's best on the device
  std::unique_ptr<ComputePipeline> similarity_pipeline_;  // created on first use
  Buffer staging_;                                        // uploads (templates, sums, queries)
  Buffer query_;                                          // one packed query (device)
  GrowableBuffer queries_;  // a batch of packed queries for similarity() (device)
  Buffer read_back_;        // templates copied back for read(), made on first use
  std::unique_ptr<ComputePipeline> listed_pipeline_;  // sad_listed.comp, created on first use
  GrowableBuffer listed_;                             // the listed templates' indices (device)
  GrowableBuffer listed_out_;  // their (SAD, position, offset, read) for the reduction (device)
  Buffer listed_best_;         // the list's best, reduced on the device (readback)
  std::unique_ptr<ComputePipeline> stretches_pipeline_;  // sad_stretches.comp, on first use
  GrowableBuffer stretches_;      // the stretches: (first in chunk, first entry) (device)
  Buffer stretch_staging_;        // their upload
  GrowableBuffer stretches_out_;  // min_sads' entries' best SADs (readback)
};

class VulkanGistStore final : public GistStore {
 public:
  VulkanGistStore(std::shared_ptr<Context> context, std::size_t dimension);

  void append(const float* vectors, std::size_t count) override;
  void update(std::size_t index, const float* vector) override;
  std::size_t size() const override { return size_; }
  GistMatch match(const float* query, std::vector<float>* distances) override;
  void read(std::size_t first, std::size_t count, float* out) override;

  //! For VulkanSequenceSearch::push_gist_column: as VulkanSadStore::record_column, the squared
  //! distances of `query` to vectors [0, n).
  std::vector<DeviceColumnPart> record_column(VkCommandBuffer cmd, const float* query,
                                              std::size_t n);

 private:
  struct Chunk {
    std::size_t first = 0;
    std::size_t count = 0;
    GrowableBuffer vectors;        // dimension floats per vector (device)
    GrowableBuffer distances;      // float per vector (readback)
    GrowableBuffer group_best;     // uvec2 (distance bits, chunk index) per group (readback)
    GrowableBuffer column;         // record_column's distances (device)
    GrowableBuffer column_groups;  // and its group minima, unused (device)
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
  Buffer read_back_;  // vectors copied back for read(), made on first use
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
  std::unique_ptr<ComputePipeline> scatter_;
  std::unique_ptr<ComputePipeline> excite_;
  std::unique_ptr<ComputePipeline> inhibit_;
  // Only the grid's nonzero cells cross: (cell, float bits) pairs up (staging_ -> entries_,
  // scattered into the zeroed activity_) and down (result_, written by the inhibit pass at the
  // slots it counts in nonzero_). The weights go up only when they change.
  Buffer staging_, entries_, weight_staging_;
  Buffer activity_, excite_weights_, inhibit_weights_, excited_;
  Buffer nonzero_, nonzero_read_, result_;
  std::vector<double> uploaded_excite_, uploaded_inhibit_;  // what the weight buffers hold
  std::vector<float> dense_;                                // the result, scattered
};

//! Sequence matching: the L enhanced columns stay resident on the device. Entries are cut into
//! chunks of chunk_entries_ candidate ends; chunk c keeps, for every column, the entries
//! [c*C - H, (c+1)*C) (H = halo_, the longest line offset), so every line through an end of
//! the chunk reads that chunk's buffer only, and each buffer stays within max_buffer_bytes.
class VulkanSequenceSearch final : public SequenceSearch {
 public:
  //! Throws std::invalid_argument on bad params, or when L and the radius leave no room for a
  //! chunk within the device's storage-buffer limit.
  VulkanSequenceSearch(std::shared_ptr<Context> context, const SequenceSearchParams& params);

  void push_column(const float* distances, std::size_t n) override;
  //! A VulkanSadStore's or VulkanGistStore's column stays on the device; any other store's goes
  //! the host way (SequenceSearch's).
  void push_sad_column(SadTemplateStore& store, const std::uint8_t* query, std::size_t n,
                       double scale) override;
  void push_gist_column(GistStore& store, const float* query, std::size_t n) override;
  void newest_distances(const std::size_t* entries, std::size_t count, float* out) const override;
  std::size_t columns() const override { return columns_; }
  SequenceResult search(std::size_t end_begin, std::size_t end_end,
                        std::vector<float>* scores) override;
  std::vector<float> enhanced_column() const override;
  void clear() override { columns_ = 0; }

 private:
  struct Chunk {
    Buffer ring;                //!< L slots of `stride` floats: the enhanced columns (device)
    std::size_t stride = 0;     //!< floats per slot
    GrowableBuffer raw;         //!< the distances this chunk's enhancement reads (device)
    GrowableBuffer kept;        //!< a store's values behind `raw` (push from a store; device)
    GrowableBuffer scores;      //!< float per candidate end of the chunk (device)
    GrowableBuffer group_best;  //!< uvec2 (score bits, end) per workgroup (device)
  };
  struct Span {  //!< one chunk's share of the newest column, in column entries
    std::size_t raw_first = 0, raw_end = 0, out_first = 0, out_end = 0;
  };
  //! A push's first half: chunks made, rings grown and raw buffers reserved for n entries (these
  //! submit copies of their own); returns each reached chunk's span.
  std::vector<Span> prepare_push(std::size_t n);
  //! Records, after the raw buffers are written, the enhancement of the column into the next
  //! ring slot; then submits, waits and makes it the newest column.
  void enhance_and_submit(VkCommandBuffer cmd, std::size_t n, std::vector<Span> spans);
  //! Makes the chunks' kept buffers hold their spans' values (no contents kept: no submission).
  void reserve_kept(const std::vector<Span>& spans);
  //! Records the conversion of a store's parts into the chunks' raw and kept buffers.
  void record_conversion(VkCommandBuffer cmd, const std::vector<DeviceColumnPart>& parts,
                         const std::vector<Span>& spans, bool squared_l2, float scale);
  struct Searched {  //!< one chunk's candidate ends [first, end) in a search
    std::size_t chunk = 0, first = 0, end = 0;
  };
  //! Records sequence_reduce.comp over the searched chunks (see there) into partials_, after
  //! the search's dispatches.
  void record_reduction(VkCommandBuffer cmd, const std::vector<Searched>& searched);
  //! Column entry held at index 0 of chunk c's slots (negative for chunk 0).
  long long chunk_base(std::size_t c) const;
  //! Chunks whose entries a column of n entries reaches, halo included.
  std::size_t chunks_reached(std::size_t n) const;
  //! Makes chunk c's slots hold at least `floats`, keeping the resident columns.
  void grow_ring(std::size_t c, std::size_t floats);
  std::size_t slot(std::size_t k) const { return (newest_ + length_ - k) % length_; }

  std::shared_ptr<Context> context_;
  std::size_t length_;
  std::vector<std::int32_t> offsets_;
  std::size_t halo_ = 0;           //!< H: the longest line offset
  std::size_t chunk_entries_ = 0;  //!< C
  mutable CommandStream commands_;
  ComputePipeline enhance_;
  ComputePipeline search_;
  std::unique_ptr<ComputePipeline> convert_;  //!< distance_column.comp, made on first use
  ComputePipeline reduce_;
  std::vector<Chunk> chunks_;
  std::vector<std::size_t> lengths_;  //!< entries of each ring slot's column
  std::size_t newest_ = 0;            //!< ring slot of column k = 0
  std::size_t columns_ = 0;
  Buffer staging_;           //!< the pushed distances (upload)
  Buffer lines_staging_;     //!< offsets, slots and valid ends, written per search (upload)
  Buffer lines_;             //!< their copy the search reads (device)
  mutable Buffer readback_;  //!< enhanced_column()'s copy
  std::vector<Span> spans_;  //!< the newest column's spans (its distances in the raw buffers)
  //! Where the newest column came from: the host (raw holds it), or a store (kept holds the
  //! store's values, converted on the host as the host path converts them).
  enum class Source { kHost, kSad, kSquaredL2 };
  Source newest_source_ = Source::kHost;
  double newest_scale_ = 1.0;  //!< kSad: distance = SAD * this
  Buffer partials_;            //!< sequence_reduce.comp's pairs, 2 per searched chunk (device)
  Buffer partials_readback_;   //!< their copy for the host (readback)
  Buffer scores_readback_;     //!< search()'s scores when the caller asks for them (readback)
};

//! The windowed sequence search (window_sequence_search.hpp) over a VulkanSadStore: the L query
//! frames in a device ring, their SADs over the windows' raw segments (sad_stretches.comp), the
//! enhancement (window_enhancement.comp), the lines (window_lines.comp) and the best and second
//! end (window_reduce.comp) on the device; up go the newest query and the tables (the columns'
//! lengths, the segments and the windows: 12 bytes each) and the store's stretch table, back 20
//! bytes (window_sequence_search.cpp).
class VulkanWindowSequenceSearch final : public WindowSequenceSearch {
 public:
  //! Throws std::invalid_argument on bad params.
  VulkanWindowSequenceSearch(std::shared_ptr<Context> context, VulkanSadStore& store,
                             const SequenceSearchParams& params);

  void push_query(const std::uint8_t* query, std::size_t n) override;
  std::size_t queries() const override { return queries_; }
  void clear() override {
    queries_ = 0;
    std::fill(pending_.begin(), pending_.end(), std::uint8_t{0});  // nothing of them goes up
  }
  WindowSearchResult search(const SequenceWindow* windows, std::size_t count, double scale,
                            std::vector<float>* scores) override;

 private:
  std::shared_ptr<Context> context_;
  VulkanSadStore* store_;
  std::size_t length_;
  std::vector<std::int32_t> offsets_;  //!< line_offsets(): speeds x L
  std::int32_t max_offset_ = 0;        //!< the longest line offset
  CommandStream commands_;
  ComputePipeline enhance_, lines_, reduce_;
  Buffer ring_;                        //!< L packed queries (device)
  Buffer ring_staging_;                //!< the queries pushed since the last search (upload)
  std::vector<std::uint8_t> pending_;  //!< ring slots whose query waits in ring_staging_
  std::vector<std::size_t> lengths_;   //!< n of each ring slot's query
  std::size_t newest_ = 0;             //!< ring slot of query 0
  std::size_t queries_ = 0;
  Buffer offsets_buffer_;           //!< offsets_ (device; uploaded once)
  Buffer tables_staging_;           //!< lengths, segments, windows (upload)
  GrowableBuffer tables_;           //!< their copy (device)
  GrowableBuffer raw_;              //!< SADs: L rows of the segments' positions (device)
  GrowableBuffer enhanced_;         //!< their enhancement, as raw_ (device)
  GrowableBuffer scores_;           //!< one per window end (device)
  Buffer result_;                   //!< window_reduce.comp's 5 uints (readback)
  GrowableBuffer scores_readback_;  //!< scores_ when the caller asks for them (readback)
};

}  // namespace ratslam::engine::vulkan
