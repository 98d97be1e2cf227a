// Recall@N, the place-recognition figure (NetVLAD, VPR-Bench): the share of queries with a true
// place whose N best-ranked candidates include a correct one.
//
// A query's candidates are the frames the ground truth would count as a loop closure for it
// (LoopGroundTruth::counts: an earlier traversal, or an earlier frame at least min_gap away) with
// a finite distance; they are ranked by distance, lower first, ties to the lower frame index. A
// candidate is correct as LoopGroundTruth::correct decides (the same tolerance as every other
// figure). The query's rank is the number of candidates ranked before its best-ranked correct
// one, so it is a hit at N when rank < N. The denominator is every query with a true place
// (has_true_place, recall's denominator), so a query never ranked (no distances yet, e.g. the
// first L-1 frames of a sequence search) is a miss at every N.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "eval/ground_truth.hpp"

namespace ratslam::eval {

//! The default --recall-at list.
inline constexpr const char* kDefaultRecallAt = "1,5,10,20";

//! A query never ranked, or whose candidates hold no correct one.
inline constexpr std::size_t kNoCorrectCandidate = std::numeric_limits<std::size_t>::max();

//! Parses "1,5,10,20": positive integers up to 100000, ascending after sorting, no duplicates.
//! Throws std::invalid_argument naming the spec and the bad value.
std::vector<std::size_t> parse_recall_at(const std::string& spec);

//! The rank of `query`'s best-ranked correct candidate (see the header comment), or
//! kNoCorrectCandidate. distances[j]: query's distance to frame j, for j < distances.size()
//! (+infinity or NaN: not a candidate). `offset` maps index j to stream frame j + offset (a batch
//! match's references are frames 0.., its queries frames references + q).
std::size_t first_correct_rank(const std::vector<float>& distances, std::size_t query,
                               const LoopGroundTruth& truth, std::size_t offset = 0);

struct RecallAtN {
  std::size_t n = 0;
  std::size_t hits = 0;     //!< queries with a true place and a correct candidate in the top n
  std::size_t queries = 0;  //!< queries with a true place
  double recall() const { return queries ? static_cast<double>(hits) / queries : 0.0; }
};

//! Collects one rank per query and gives Recall@N for every N asked.
class RecallAtNCounter {
 public:
  explicit RecallAtNCounter(std::vector<std::size_t> ns) : ns_(std::move(ns)) {}
  //! A query with a true place and its first_correct_rank; queries without one are not added.
  void add(std::size_t rank) { ranks_.push_back(rank); }
  std::vector<RecallAtN> result() const;
  //! Every rank added, in order (kNoCorrectCandidate: never a hit).
  const std::vector<std::size_t>& ranks() const { return ranks_; }

 private:
  std::vector<std::size_t> ns_;
  std::vector<std::size_t> ranks_;
};

}  // namespace ratslam::eval
