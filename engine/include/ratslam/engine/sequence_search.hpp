// Sequence matching (SeqSLAM-style) over distance columns: each new frame brings one column of
// distances to every stored entry (sad_match's similarity(), or gist_distance's distances); the
// column is contrast-enhanced on the backend and kept resident with the L - 1 columns before it,
// and a search along straight lines of constant speed through those L columns scores every
// candidate end entry. Two kernels, each under its own stem across shaders/ and
// engine/{reference,cpu,vulkan}: contrast_enhancement (push_column) and sequence_search (search).
//
// Definitions (what every backend computes):
//   Contrast enhancement of a column d[0..n): for each i, the window W = [max(0, i-R),
//   min(n-1, i+R)] (truncated at the ends), mean m and population standard deviation s of d over
//   W, and e[i] = (d[i] - m) / s, or 0 when s <= 1e-12 * max(1, |m|) (a flat window says nothing).
//   Sequence search with the newest column as k = 0 and older ones k = 1 .. L-1: for speed v the
//   line through end entry j visits entry j - offset(v, k) of column k, offset(v, k) =
//   floor(v * k + 0.5). A line is valid when every entry it visits lies in [0, n_k) of its column
//   (n_k: that column's length). score(j) = min over speeds of the valid lines' sums of e (summed
//   k = 0 .. L-1 in that order); +infinity when no line is valid. Lower is better.
//   The best end is the lowest score among candidate ends [end_begin, end_end) (ties: lowest j);
//   the second score is the lowest score among candidates with |j - best| > uniqueness_radius.
//
// Equivalence between backends: the enhancement is computed in double on reference and cpu and
// in float on vulkan, and stored as float; every backend's e agrees with the reference within
// 1e-4 absolute (e is a z-score of order 1), the cpu backend's within 1e-6 (sliding double
// sums; flat windows exactly 0 on every backend). Scores are float sums of L such values, in
// the same order on every backend (the shaders' sums are `precise`, so the GLSL compiler may not
// reorder or fuse them): they agree within L * 1e-4 (L * 1e-6 on cpu). So best ends
// agree wherever the best and the next-best score differ by more than 2 * L * 1e-4;
// tests/engine/sequence_search_test.cpp checks those tolerances and that the decisions agree on
// generated columns.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "ratslam/engine/gist_distance.hpp"
#include "ratslam/engine/sad_match.hpp"

namespace ratslam::engine {

struct SequenceSearchParams {
  int length = 10;  //!< L: columns per sequence (the newest and L - 1 before it), >= 1
  //! Entries advanced per column along a line (1 = one stored entry per frame); each > 0,
  //! finite, at most 16; at least one. Duplicates are allowed and change nothing.
  std::vector<double> speeds{0.8, 0.9, 1.0, 1.1, 1.2};
  //! R: the enhancement window is ±R entries, 0 .. kMaxEnhancementRadius. What a column's
  //! enhancement costs: O(n) on cpu (prefix sums over segments of max(256, 2R) entries, so at
  //! most about 3 sums per entry whatever R), O(n * R) on reference and vulkan (each entry sums
  //! its 2R + 1 window twice); docs/performance.md measures both against R.
  int enhancement_radius = 10;
  //! The largest R accepted: vulkan's O(n * R) enhancement at R = 1000 is ~100x its cost at the
  //! usual R = 10 (measured in docs/performance.md, "Contrast enhancement against R"), and a
  //! window of 2001 frames is already minutes of a run; beyond it the cost is not worth a claim.
  static constexpr int kMaxEnhancementRadius = 1000;
  int uniqueness_radius = 10;  //!< the second score is taken outside ±this of the best, >= 0

  //! Throws std::invalid_argument naming the field and its value.
  void validate() const;
  //! offset(v, k) for every speed (row) and k = 0 .. L-1 (column): speeds.size() * L values.
  std::vector<std::int32_t> line_offsets() const;
};

struct SequenceResult {
  static constexpr float kNoScore = std::numeric_limits<float>::infinity();
  std::int64_t end = -1;          //!< best end entry; -1 when no candidate has a valid line
  float score = kNoScore;         //!< its score
  float second_score = kNoScore;  //!< best score outside ±uniqueness_radius of `end`
  std::int64_t second_end = -1;   //!< where the second score is (-1 when none)
};

class SequenceSearch {
 public:
  virtual ~SequenceSearch() = default;
  const SequenceSearchParams& params() const { return params_; }

  //! Enhances `n` distances (n >= 1, finite) and makes them the newest column; the oldest of L
  //! resident columns is dropped. Columns may grow between pushes (an online store grows by one
  //! entry per frame). Throws std::invalid_argument for n = 0 or a non-finite value (naming its
  //! index); the resident columns are then unchanged.
  virtual void push_column(const float* distances, std::size_t n) = 0;
  //! The distance column of `query` against templates [0, n) of `store`, d[i] = scale * the
  //! best SAD of template i over all offsets (SadTemplateStore::similarity), pushed as
  //! push_column(d, n) would. A store of the same backend keeps the column there: on vulkan it
  //! is computed, converted and enhanced on the device and only the query goes up. Requires
  //! 1 <= n <= store.size() (std::invalid_argument otherwise).
  virtual void push_sad_column(SadTemplateStore& store, const std::uint8_t* query, std::size_t n,
                               double scale);
  //! The same for float vectors: d[i] = sqrt(max(0, squared L2 distance to vector i)).
  virtual void push_gist_column(GistStore& store, const float* query, std::size_t n);
  //! The newest column's distances as pushed (before enhancement) at `count` entries: out[k] =
  //! d[entries[k]], each entry below the column's length (std::out_of_range otherwise; and
  //! std::logic_error when no column is resident). Vulkan reads back those entries only.
  virtual void newest_distances(const std::size_t* entries, std::size_t count,
                                float* out) const = 0;
  //! Columns resident now: min(pushed so far, L).
  virtual std::size_t columns() const = 0;
  //! Searches candidate ends [end_begin, end_end) of the newest column (clamped to its length).
  //! Requires columns() == L (throws std::logic_error otherwise). scores, if not null, receives
  //! score(j) for every j of the newest column (+infinity outside the range).
  virtual SequenceResult search(std::size_t end_begin, std::size_t end_end,
                                std::vector<float>* scores = nullptr) = 0;
  //! The newest column's enhanced values (a copy, for tests and plots).
  virtual std::vector<float> enhanced_column() const = 0;
  //! Drops every resident column.
  virtual void clear() = 0;

 protected:
  explicit SequenceSearch(const SequenceSearchParams& params) : params_(params) {}
  SequenceSearchParams params_;
};

}  // namespace ratslam::engine
