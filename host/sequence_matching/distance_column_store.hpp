// DistanceColumnStore: every frame's descriptor, resident in a compute backend (its only copy), and
// the distance column of a query against all of them (no pruning): the input of sequence search.
// Distances are in the front end's own units: mean |difference| per compared pixel in [0, 1] for
// 8-bit templates (best over the template shifts, as the raw view cells measure it), L2 distance
// for float vectors (the square root of gist_distance's squared distance).
//
// A fused layout (--frontend raw+gist) keeps one store per part. Its column is the mean of the
// parts' columns, each first z-scored over the column itself ((d - mean) / standard deviation
// over the query's distances to every stored frame; a column with no spread counts 0), so every
// part weighs the same whatever its units, then weighted by DescriptorLayout::part_weights
// ([sequence] fusion_weights; a weighted mean, all 1 by default); the result is in z units (mean
// 0 over the column), which the sequence search's local contrast enhancement takes as it takes
// any distance.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "ratslam/engine/backend.hpp"
#include "sequence_matching/frame_descriptor.hpp"

namespace ratslam::sequence_matching {

class DistanceColumnStore {
 public:
  //! backend: where the descriptors live and the distances are computed (not null).
  DistanceColumnStore(const DescriptorLayout& layout,
                      std::shared_ptr<engine::ComputeBackend> backend);

  const DescriptorLayout& layout() const { return layout_; }
  std::size_t size() const;

  //! Appends one descriptor. Throws std::invalid_argument for the wrong kind or size.
  void append(const FrameDescriptor& descriptor);
  //! Appends `count` descriptors given back to back (bytes or floats, layout().size() each).
  //! Not fused layouts only (std::invalid_argument otherwise).
  void append_bytes(const std::uint8_t* bytes, std::size_t count);
  void append_values(const float* values, std::size_t count);
  //! Appends `count` descriptors of any layout: descriptor k's bytes at bytes + k *
  //! layout().byte_size(), its floats at values + k * layout().value_size() (either null when
  //! that size is 0).
  void append_frames(const std::uint8_t* bytes, const float* values, std::size_t count);

  //! The backend's store of 8-bit descriptors, where they live (not fused; null otherwise): what
  //! a backend's windowed sequence search reads (ComputeBackend::create_window_sequence_search).
  engine::SadTemplateStore* sad_store() { return parts_.empty() ? sad_.get() : nullptr; }

  //! Bytes of one stored descriptor (layout().size() bytes, or floats of 4 bytes).
  std::size_t descriptor_bytes() const;
  //! Copies descriptors first, ..., first + count - 1 into `out` (count * descriptor_bytes(),
  //! floats in host order) from the backend, which holds the only copy. Throws
  //! std::out_of_range beyond size().
  void read(std::size_t first, std::size_t count, std::uint8_t* out) const;

  //! out[i] = distance of `query` to stored descriptor i, for every i < size().
  void column(const FrameDescriptor& query, float* out);
  //! The distances of `query` (descriptor_bytes() bytes, as read() gives a descriptor) to the
  //! stored descriptors of each of the `count` ranges in turn, one after another into out:
  //! column()'s values over stretches, at O(what they hold). 8-bit: the backend's
  //! SadTemplateStore::min_sads where the descriptors are; floats: read back and compared on the
  //! host (descriptor_distance). Not fused (std::invalid_argument); std::out_of_range beyond
  //! size().
  void distances(const std::uint8_t* query, const engine::StoreRange* ranges, std::size_t count,
                 float* out);
  //! Pushes the column of `query` against stored descriptors [0, n) (n <= size(); default all)
  //! into `search`, as column() then search.push_column() would (a fused column normalised over
  //! those n, as columns(..., against = n)). Not fused, the backend computes it where the
  //! descriptors are (SequenceSearch::push_sad_column, push_gist_column): on vulkan it never
  //! leaves the device. Fused layouts go through the host (the per-part z-scores).
  void push_column(const FrameDescriptor& query, engine::SequenceSearch& search,
                   std::size_t n = static_cast<std::size_t>(-1));
  //! A block of the difference matrix: out[q * size() + i] for `count` queries given back to
  //! back (bytes or floats, layout().size() each). The 8-bit kernel takes them as one batch.
  void columns(const void* queries, std::size_t count, float* out);
  //! The heading of `query` relative to stored descriptor `index` (< size()), rad in (-pi, pi]:
  //! its best offset as a share of the template width, as the raw view cells turn it into
  //! ViewMatch::relative_rad. 0 unless the layout is 8-bit and panoramic (one SAD scan then).
  double relative_rad(const FrameDescriptor& query, std::size_t index);
  //! The same for any layout, queries given as append_frames takes them. `against`: a fused
  //! column is normalised over its first `against` entries (default all; fewer when the
  //! stored frames after them were not there yet when the column was first made, see
  //! SequenceViewCells::restore), the rest of it is unspecified.
  void columns(const std::uint8_t* bytes, const float* values, std::size_t count, float* out,
               std::size_t against = static_cast<std::size_t>(-1));

 private:
  DescriptorLayout layout_;
  std::shared_ptr<engine::ComputeBackend> backend_;
  std::unique_ptr<engine::SadTemplateStore> sad_;
  std::unique_ptr<engine::GistStore> gist_;
  std::vector<std::uint32_t> sad_scratch_;
  std::vector<float> gist_scratch_;
  std::vector<DistanceColumnStore> parts_;  // fused: one store per part
  std::vector<std::uint8_t> part_bytes_;    // fused: one part's queries back to back
  std::vector<float> part_values_;
  std::vector<float> part_column_;
};

//! Replaces column[0 .. n) by its z-scores ((d - mean) / population standard deviation); all 0
//! when the standard deviation is 0 (every distance the same, or n = 1).
void z_score_column(float* column, std::size_t n);

}  // namespace ratslam::sequence_matching
