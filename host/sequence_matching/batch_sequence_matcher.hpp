// BatchSequenceMatcher: SeqSLAM-style matching of a whole query traversal against a whole
// reference traversal (`ratslam match`). The reference descriptors live in a DistanceColumnStore;
// the difference matrix (queries x references) is computed a tile of query rows at a time, so
// memory stays bounded however long the traversals are; each query's row (its distance column
// over the references) is pushed, in query order, into the backend's SequenceSearch and every
// reference is searched as a candidate end.
//
// Online in the queries: the decision of query q uses only queries q-L+1 .. q, so the first L-1
// queries get no decision (SequenceMatch::decided() is false for them). A match is declared by
// the rule online sequence matching uses (sequence_uniqueness.hpp): a second candidate outside
// ±uniqueness_radius exists and (second score - best score) / L reaches the threshold.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "ratslam/engine/backend.hpp"
#include "sequence_matching/distance_column_store.hpp"
#include "sequence_matching/frame_descriptor.hpp"
#include "sequence_matching/resident_ring.hpp"
#include "sequence_matching/sequence_uniqueness.hpp"

namespace ratslam::sequence_matching {

//! The decision of one query.
struct SequenceMatch {
  std::int64_t reference = -1;   //!< best end (reference index); -1: no decision
  std::int64_t second_end = -1;  //!< where the second score is (-1: no candidate outside ±radius)
  float score = std::numeric_limits<float>::infinity();         //!< best score (lower is better)
  float second_score = std::numeric_limits<float>::infinity();  //!< best outside ±radius
  //! (second_score - score) / L in z-scores per frame; 0 without a decision or without a
  //! second candidate (sequence_uniqueness.hpp).
  double uniqueness = 0.0;

  bool decided() const { return reference >= 0; }
  bool has_second() const { return second_end >= 0; }
  //! A match is declared at `threshold` by sequence_uniqueness.hpp's rule: decided, with a
  //! second candidate, and uniqueness >= threshold.
  bool declared(double threshold) const {
    return decided() && SequenceUniqueness{has_second(), uniqueness}.unique_at(threshold);
  }
};

//! Receives the rows of the difference matrix as they are computed (for the heat map):
//! `count` rows from query `first`, references() values each, row-major.
using DifferenceRowsSink =
    std::function<void(std::size_t first, const float* rows, std::size_t count)>;

//! Receives a searched query's score of every reference as an end (lower is better, +infinity
//! where no line is valid): Recall@N's ranking. Queries before the L-th are never searched.
using EndScoresSink = std::function<void(std::size_t query, const std::vector<float>& scores)>;

//! Seconds spent in each stage of match() (wall clock).
struct BatchMatchTimings {
  double difference_matrix_s = 0.0;  //!< distance tiles on the backend
  double sequence_search_s = 0.0;    //!< contrast enhancement + line search
};

class BatchSequenceMatcher {
 public:
  //! params: the engine's search parameters (validated here; std::invalid_argument naming the
  //! field). tile_queries: query rows per difference-matrix tile; 0 chooses
  //! tile_queries_for(references) at match time.
  BatchSequenceMatcher(const DescriptorLayout& layout,
                       std::shared_ptr<engine::ComputeBackend> backend,
                       const engine::SequenceSearchParams& params, std::size_t tile_queries = 0);

  //! Appends reference descriptors (in traversal order). Throws std::invalid_argument for a
  //! descriptor of the wrong kind or size.
  void add_references(const std::vector<FrameDescriptor>& references);
  std::size_t references() const { return store_.size(); }
  const engine::SequenceSearchParams& params() const { return params_; }

  //! Throws std::invalid_argument naming the value when `queries` queries cannot be matched
  //! against `references` references: no references, a sequence longer than the queries, an
  //! enhancement window 2R+1 wider than the references, or a resident ring of L columns over the
  //! references larger than ring_limit_bytes (resident_ring.hpp; 0: no limit).
  static void check_fits(const engine::SequenceSearchParams& params, std::size_t references,
                         std::size_t queries,
                         std::uint64_t ring_limit_bytes = resident_ring_limit_bytes());
  //! Query rows per tile: at most 512, and at most 2^24 matrix values (64 MiB of floats).
  static std::size_t tile_queries_for(std::size_t references);

  //! One decision per query, in order (check_fits first). `rows`, if set, sees every tile of
  //! the difference matrix; `progress`, if set, is called with the queries done so far;
  //! `scores`, if set, every searched query's score per end.
  std::vector<SequenceMatch> match(const std::vector<FrameDescriptor>& queries,
                                   const DifferenceRowsSink& rows = {},
                                   const std::function<void(std::size_t)>& progress = {},
                                   const EndScoresSink& scores = {});

  //! SequenceParams::start_length: from the frames-th query on, the first L - 1 queries (the
  //! query traversal's start) are searched with the sequence they have, c < L queries, as the
  //! online view cells search a traversal's first frames; 0 (the default) leaves them
  //! undecided. Values >= L change nothing; 1 or below 0: std::invalid_argument.
  void set_start_length(int frames);

  //! The stage times of the last match().
  const BatchMatchTimings& timings() const { return timings_; }

 private:
  DistanceColumnStore store_;
  std::shared_ptr<engine::ComputeBackend> backend_;
  engine::SequenceSearchParams params_;
  std::size_t tile_queries_;
  int start_length_ = 0;
  BatchMatchTimings timings_;
};

}  // namespace ratslam::sequence_matching
