// The index vector of one frame: what the indexed sequence search (`[sequence] search = indexed`)
// retrieves candidate ends by. A frame's descriptor is reduced to cell averages (8-bit templates:
// cell x cell pixels averaged, in [0, 1]; float descriptors: kept whole), and each value is then
// z-scored against the running statistics of the same value over the newest M frames of the
// stream, the frame itself included (online: only past frames): (v - mean) / std, with the std
// floored at kMinStd. That is what lets retrieval survive a change of season or light. Snow or
// night shifts every frame of a traversal the same way, so raw distances between traversals are
// large at every place alike; the deviation of a frame from its own traversal's recent look is
// what the two traversals share. The exhaustive search gets the same from its contrast enhancement
// over the column, which an index cannot do (docs/results.md measures both). Optionally
// (`unit`) each vector is scaled to unit L2 norm and compared by cosine distance, 1 - a.b: a frame
// with nothing left after the z-scores (a blank frame, a traversal's first frame) stays the zero
// vector, at distance 1 from every frame, as far as an unrelated one (by squared L2 it would be
// nearer to every unit vector than most of them are to each other, and be retrieved for all).
//
// The vectors depend only on the frames before them, in order: replaying the stored descriptors
// from frame 0 (SequenceViewCells::restore) gives the same vectors bit for bit.
#pragma once

#include <cstddef>
#include <deque>
#include <vector>

#include "sequence_matching/frame_descriptor.hpp"

namespace ratslam::sequence_matching {

struct IndexVectorParams {
  //! Cell size of 8-bit templates (cell x cell pixels averaged into one value), >= 1.
  int cell = 4;
  //! M: frames of the running statistics (0: no z-scores, the cell averages themselves).
  int zscore_frames = 50;
  //! Scale each vector to unit L2 norm.
  bool unit = false;
};

class IndexVectorMaker {
 public:
  //! The smallest standard deviation divided by (in the values' units: [0, 1] for bytes).
  static constexpr double kMinStd = 1e-3;

  IndexVectorMaker(const DescriptorLayout& layout, const IndexVectorParams& params);

  //! Values per vector.
  std::size_t dimension() const { return dimension_; }
  //! The next frame's vector (its statistics include it). Fused layouts: every part's values
  //! side by side (bytes parts as cells, float parts whole).
  std::vector<float> next(const FrameDescriptor& descriptor);
  //! As next(), the descriptor given as DistanceColumnStore::append_frames takes it.
  std::vector<float> next(const std::uint8_t* bytes, const float* values);
  //! Forgets the running statistics (a new session starts).
  void reset();

 private:
  std::vector<float> reduce(const std::uint8_t* bytes, const float* values) const;

  DescriptorLayout layout_;
  IndexVectorParams params_;
  std::size_t dimension_ = 0;
  std::deque<std::vector<float>> recent_;  // the newest M reduced vectors, oldest first
  std::vector<double> sum_, squares_;      // over recent_
};

//! Squared L2 distance of two n-value vectors.
float index_vector_distance(const float* a, const float* b, std::size_t n);
//! 1 - a.b (the cosine distance of unit vectors; 1 against a zero vector).
float index_vector_cosine_distance(const float* a, const float* b, std::size_t n);

}  // namespace ratslam::sequence_matching
