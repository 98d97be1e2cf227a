// DistanceColumnStore: every frame's descriptor, resident in a compute backend (its only copy), and
// the distance column of a query against all of them (no pruning): the input of sequence search.
// Distances are in the front end's own units: mean |difference| per compared pixel in [0, 1] for
// 8-bit templates (best over the template shifts, as the raw view cells measure it), L2 distance
// for float vectors (the square root of gist_distance's squared distance).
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
  void append_bytes(const std::uint8_t* bytes, std::size_t count);
  void append_values(const float* values, std::size_t count);

  //! Bytes of one stored descriptor (layout().size() bytes, or floats of 4 bytes).
  std::size_t descriptor_bytes() const;
  //! Copies descriptors first, ..., first + count - 1 into `out` (count * descriptor_bytes(),
  //! floats in host order) from the backend, which holds the only copy. Throws
  //! std::out_of_range beyond size().
  void read(std::size_t first, std::size_t count, std::uint8_t* out) const;

  //! out[i] = distance of `query` to stored descriptor i, for every i < size().
  void column(const FrameDescriptor& query, float* out);
  //! A block of the difference matrix: out[q * size() + i] for `count` queries given back to
  //! back (bytes or floats, layout().size() each). The 8-bit kernel takes them as one batch.
  void columns(const void* queries, std::size_t count, float* out);

 private:
  DescriptorLayout layout_;
  std::shared_ptr<engine::ComputeBackend> backend_;
  std::unique_ptr<engine::SadTemplateStore> sad_;
  std::unique_ptr<engine::GistStore> gist_;
  std::vector<std::uint32_t> sad_scratch_;
  std::vector<float> gist_scratch_;
};

}  // namespace ratslam::sequence_matching
