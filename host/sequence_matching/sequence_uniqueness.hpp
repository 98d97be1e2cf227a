// The one rule by which a sequence search's best end becomes a match, online (SequenceViewCells:
// `run`/`eval --sequence L`) and in batch (BatchSequenceMatcher: `ratslam match`).
//
// uniqueness = (second - best) / L, where `second` is the best score of an end outside
// ±uniqueness_radius of the best (enhanced units: z-scores per frame). A match is declared at
// threshold u when there is such a second candidate and uniqueness >= u.
//
// Without a second candidate (every searchable end lies within ±uniqueness_radius of the best, or
// no other end has a valid line) nothing shows that the best is unique, so there is no match at
// any threshold, and the uniqueness is 0. Online this is the ordinary case of the first frames
// after exclude_recent, where the searchable range is a few frames long: declaring a match there
// would close a loop onto the route's first frames in every run.
#pragma once

#include <cmath>

#include "ratslam/engine/sequence_search.hpp"

namespace ratslam::sequence_matching {

struct SequenceUniqueness {
  bool has_second = false;  //!< a candidate lies outside ±uniqueness_radius of the best
  double value = 0.0;       //!< (second - best) / L; 0 without a second candidate or a best

  //! The decision rule at threshold u.
  bool unique_at(double u) const { return has_second && value >= u; }
};

//! The uniqueness of a search result over sequences of `length` frames.
inline SequenceUniqueness sequence_uniqueness(const engine::SequenceResult& r, int length) {
  SequenceUniqueness u;
  if (r.end < 0 || r.second_end < 0 || !std::isfinite(r.score) || !std::isfinite(r.second_score))
    return u;
  u.has_second = true;
  u.value = (static_cast<double>(r.second_score) - r.score) / length;
  return u;
}

}  // namespace ratslam::sequence_matching
