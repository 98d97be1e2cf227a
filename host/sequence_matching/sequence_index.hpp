// SequenceIndex: approximate nearest-neighbour retrieval of candidate sequence ends (hnswlib's
// HNSW graph; docs/dependencies.md says why hnswlib). What it holds is a short sequence, not a
// single frame: end j stands for the index vectors (sequence_index_vector.hpp: cell averages,
// z-scored against the stream's recent frames, unit norm) of frames j, j-1, ..., j-F+1, and two
// ends are compared by the sum of their frames' cosine distances, sum over f of (1 - a_f . b_f),
// so one frame that looks unlike itself (night, a season, a passing truck) weighs 1/F. The
// joined vectors are never stored: the index's items are frame numbers, and the distance reads
// each frame's vector from one array, so the index costs one vector per frame plus the graph.
// The vectors are kept quantised to int8 (each value times 127, rounded; the dot product exact
// in int32, then divided by 127^2): a quarter of the bytes that every distance reads, which is
// what the cost of a query is made of once the vectors no longer fit in cache.
//
// Deterministic: a fixed seed and single-threaded insertion in frame order give the same graph
// for the same frames (a restored run rebuilds the index it had).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "ratslam/engine/huge_page_allocator.hpp"

namespace hnswlib {
template <typename T>
class HierarchicalNSW;
}

namespace ratslam::sequence_matching {

class SequenceIndex {
 public:
  //! dimension: values per frame vector (>= 1); frames: F >= 1.
  SequenceIndex(std::size_t dimension, int frames);
  ~SequenceIndex();
  SequenceIndex(const SequenceIndex&) = delete;
  SequenceIndex& operator=(const SequenceIndex&) = delete;

  //! Stores frame `frames_stored()`'s vector (dimension values; not yet retrievable).
  void add_frame(const std::vector<float>& vector);
  std::size_t frames_stored() const { return vectors_.size() / dimension_; }

  //! Makes every end j < n retrievable, in frame order (an end j < F - 1 repeats frame 0 for the
  //! frames before the first).
  void make_retrievable(std::size_t n);
  std::size_t retrievable() const { return inserted_; }

  //! A query frame's vector (the newest of the current session); a query uses the newest F.
  void push_query(const std::vector<float>& vector);
  void clear_queries();
  //! Up to k retrievable ends nearest the query's newest F frames, nearest first; empty before
  //! F query frames. ef: hnswlib's search breadth (at least k is used).
  std::vector<std::size_t> nearest(std::size_t k, std::size_t ef);

  //! Bytes held (the frame vectors, the graph's arrays as hnswlib allocates them).
  std::size_t bytes() const;

  //! The stored frames' quantised vectors, frame-major (frames_stored() * dimension() values):
  //! what the graph's distances read, so what a saved graph must be checked against.
  const std::int8_t* frame_vectors() const { return vectors_.data(); }
  std::size_t dimension() const { return dimension_; }
  int frames() const { return static_cast<int>(frames_); }

  //! What a saved graph needs beside hnswlib's file: the ends it holds, its slots, and the state
  //! of hnswlib's level generator, so that the ends inserted after a load get the levels (and
  //! so the graph) an uninterrupted run gives them.
  struct GraphState {
    std::size_t retrievable = 0;
    std::size_t capacity = 0;
    std::string level_generator;  //!< the engine's state as its operator<< writes it
  };
  //! Writes the graph to `path` (hnswlib's format) and returns the rest of its state. Throws
  //! std::logic_error when no end is retrievable yet.
  GraphState save_graph(const std::string& path) const;
  //! Loads a graph that save_graph() wrote for the first state.retrievable of the frames stored
  //! now (the caller checks that they are the same frames: frame_vectors()), so a restored run
  //! need not insert them again. Only into an index with nothing retrievable yet. Throws
  //! std::invalid_argument for a state that cannot belong to this index, std::runtime_error
  //! for a file hnswlib cannot read; the index is then as before.
  void load_graph(const std::string& path, const GraphState& state);

 private:
  struct Space;
  std::size_t dimension_, frames_;
  std::vector<std::int8_t, engine::HugePageAllocator<std::int8_t>> vectors_;  // frame-major, int8
  std::deque<std::vector<std::int8_t>> queries_;  // newest first, at most F, quantised
  std::vector<std::int8_t> query_run_;            // the F queries oldest first (when F are there)
  std::unique_ptr<Space> space_;
  std::unique_ptr<hnswlib::HierarchicalNSW<float>> graph_;
  std::size_t inserted_ = 0;  // ends j < inserted_ were offered to the graph
  std::size_t capacity_ = 0;
};

}  // namespace ratslam::sequence_matching
