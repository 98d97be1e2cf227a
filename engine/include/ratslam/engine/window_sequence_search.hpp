// WindowSequenceSearch: sequence_search.hpp's search over the ends of a few windows only, with
// everything it reads computed where a SadTemplateStore keeps its templates: each query frame's
// SADs against the stretches the windows' lines reach (widened by the enhancement's ±R), their
// contrast enhancement, the lines and the best and second end. Only the windows go in and the
// result comes out, so what crosses between host and device follows the windows, never the
// store: the indexed sequence search on a GPU (host/sequence_matching/indexed_sequence_search.hpp
// retrieves the candidate ends and makes the windows; it computes them itself on backends
// without one).
//
// Definitions: sequence_search.hpp's, for the L newest queries pushed (k = 0 the newest; column
// k's length n_k is the n it was pushed with), d = SAD * scale, the enhancement window of entry i
// truncated to [0, n_k), lines valid when every entry lies in [0, n_k). The best end is the
// lowest finite score over the windows' ends (ties: the lowest end), the second the lowest finite
// score more than uniqueness_radius from it (ties: the lowest end). Vulkan enhances in float, as
// its exhaustive search does, so against the host's double sums the scores agree within
// L * 1e-4 (sequence_search.hpp's equivalence); the SADs are exact.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "ratslam/engine/sequence_search.hpp"

namespace ratslam::engine {

//! Candidate ends [begin, end) of one window.
struct SequenceWindow {
  std::size_t begin = 0;
  std::size_t end = 0;
};

struct WindowSearchResult {
  SequenceResult result;
  std::uint32_t sad_at_end = 0;  //!< the newest query's best SAD at result.end (when >= 0)
};

class WindowSequenceSearch {
 public:
  virtual ~WindowSequenceSearch() = default;
  const SequenceSearchParams& params() const { return params_; }

  //! Makes `query` (the store's width*height bytes) the newest of the L queries, compared with
  //! the store's templates [0, n); the oldest of L is dropped. Throws std::invalid_argument for
  //! n = 0 or n beyond the store's size.
  virtual void push_query(const std::uint8_t* query, std::size_t n) = 0;
  //! Queries held: min(pushed since clear(), L).
  virtual std::size_t queries() const = 0;
  virtual void clear() = 0;
  //! Scores the ends of `count` windows: non-empty, ascending and disjoint, each end within the
  //! newest query's n (std::invalid_argument otherwise); requires queries() == L
  //! (std::logic_error). scale: distance = SAD * scale (> 0, finite). scores, if not null,
  //! receives the score of every window end in order (+infinity where no line is valid).
  virtual WindowSearchResult search(const SequenceWindow* windows, std::size_t count, double scale,
                                    std::vector<float>* scores = nullptr) = 0;

 protected:
  explicit WindowSequenceSearch(const SequenceSearchParams& params) : params_(params) {}
  SequenceSearchParams params_;
};

}  // namespace ratslam::engine
