// IndexedSequenceSearch: `[sequence] search = indexed`. The same search as the engine's
// SequenceSearch (sequence_search.hpp's definitions: enhancement, lines, best and second end),
// but over the candidate ends of a SequenceIndex only: each frame retrieves K ends, and the ends
// within ±W of each are scored. Only the distances those windows read are computed (the
// windows' lines, widened by the enhancement's ±R), where the descriptors live
// (DistanceColumnStore::distances, stretch by stretch), and kept for the L frames that read them
// again, so a frame costs O(K * (W + R) * L) distances plus one index query and one insertion,
// whatever the number of stored frames.
//
// Within its windows the result is the exhaustive search's: the enhanced values are the
// reference's (the window truncated at the column's ends as there, summed in double in the same
// order), the scores the same float sums. What differs is where it looks. The best end is the
// exhaustive one when that end lies within a window. The second score (the uniqueness rule,
// sequence_uniqueness.hpp) is the lowest score outside ±uniqueness_radius of the best among the
// ends of every window, all K candidates' (best_and_second() below): never lower than the
// exhaustive second, equal to it when the exhaustive second lies in a window. The index ranks
// ends by what the sequence score rewards, so with K well above the handful of places a query
// resembles, the runner-up place is among the candidates; docs/results.md measures how often
// the decisions then agree.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <utility>
#include <vector>

#include "ratslam/engine/sequence_search.hpp"
#include "ratslam/engine/window_sequence_search.hpp"
#include "sequence_matching/frame_descriptor.hpp"
#include "sequence_matching/sequence_index.hpp"
#include "sequence_matching/sequence_index_vector.hpp"
#include "sequence_matching/sequence_params.hpp"
#include "sequence_matching/sparse_distance_cache.hpp"

namespace ratslam::sequence_matching {

//! The best end (lowest score; ties: the first in `scores`) and the second score, the lowest
//! among ends more than `radius` from the best (sequence_search.hpp's rule), over the scored
//! ends given as (end, score), ends ascending. Ends with an infinite score count as unscored.
engine::SequenceResult best_and_second(const std::vector<std::pair<std::size_t, float>>& scores,
                                       int radius);

class IndexedSequenceSearch {
 public:
  //! The distances of `query` (a descriptor's bytes, as DistanceColumnStore::read gives it) to
  //! the stored frames of each of `count` ranges in turn, one after another into out
  //! (DistanceColumnStore::distances).
  using StoredDistances = std::function<void(
      const std::uint8_t* query, const engine::StoreRange* ranges, std::size_t count, float* out)>;

  //! layout: not fused (std::invalid_argument). params: validated, enabled (length > 0).
  IndexedSequenceSearch(const DescriptorLayout& layout, const SequenceParams& params);

  //! From now on the windows are searched by `device` (the backend's windowed search over the
  //! store's templates, window_sequence_search.hpp; 8-bit layouts), where the templates are: the
  //! query frames go to it as they come, and only the windows and the result cross. Before any
  //! query (std::logic_error otherwise); null keeps the host search.
  void search_on_device(std::unique_ptr<engine::WindowSequenceSearch> device);

  //! A stored frame given back in order (SequenceViewCells::restore replays every stored frame
  //! through this): its index vector is made with the stored frames' running statistics and
  //! added to the index. Not while queries are pushed.
  void replay_stored(const std::uint8_t* bytes, const float* values);

  //! Stored frame t (one of the newest L replayed frames) as the query it was when it arrived,
  //! compared with frames [0, t) (restore: the newest L - 1 frames, oldest first). Its index
  //! vector is the replayed one. std::invalid_argument for another frame.
  void replay_query(const std::uint8_t* bytes, const float* values, std::size_t t);

  struct Outcome {
    bool searched = false;  //!< L query frames, >= 2R + 1 stored frames and end_limit > 0
    engine::SequenceResult result;
    float distance_at_end = 0.0f;  //!< the query's distance to result.end (when >= 0)
    std::size_t candidates = 0;    //!< ends the index returned
    std::size_t scored = 0;        //!< ends scored (the windows' total)
  };
  //! The query frame `query`, compared with stored frames [0, n); candidate ends
  //! [0, end_limit). As SequenceSearch: n = 0 pushes nothing. `scores`, if set, gets every
  //! stored frame's score as an end (+infinity outside the windows).
  Outcome search(const FrameDescriptor& query, std::size_t n, std::size_t end_limit,
                 const StoredDistances& distances, std::vector<float>* scores = nullptr);
  //! The last searched query becomes stored frame n (process(): the frame is appended).
  void store_last_query();
  //! A new session (localisation): the query frames and their running statistics are dropped;
  //! the stored frames and their index stay.
  void start_session();
  //! A new traversal of a mapping run (SequenceViewCells::begin_traversal): the query frames
  //! are dropped, so no query sequence spans the boundary; the running statistics go on (a
  //! restore replays them over every stored frame alike).
  void begin_traversal();

  //! The last search's windows of ends, [begin, end) merged and ascending; empty when it was
  //! not searched. SequenceViewCells gives the front end the templates active at these frames.
  const std::vector<std::pair<std::size_t, std::size_t>>& last_windows() const { return windows_; }
  std::size_t query_frames() const { return queries_.size(); }
  const SequenceIndex& index() const { return index_; }
  SequenceIndex& index() { return index_; }

 private:
  struct QueryFrame {
    std::vector<std::uint8_t> descriptor;  // its bytes (floats as bytes)
    std::size_t length = 0;                // stored frames it is compared with
    SparseDistanceCache distance;          // stored frame -> distance, as computed
    SparseDistanceCache enhanced;          // stored frame -> enhanced distance, as computed
  };
  //! Column k's entries on the lines through ends [a, b) are [lo, hi]; its enhancement reads
  //! [raw_lo, raw_hi] (±R, truncated at the column's ends). Empty when lo > hi.
  struct ColumnReach {
    long long lo = 0, hi = -1, raw_lo = 0, raw_hi = -1;
  };
  ColumnReach reach(std::size_t a, std::size_t b, std::size_t k) const;
  //! Computes (and caches) every query frame's missing distances that the windows read: one
  //! call of `distances` per query frame, over the stretches it lacks.
  void fill_distances(const std::vector<std::pair<std::size_t, std::size_t>>& windows,
                      const StoredDistances& distances);
  //! Merged, sorted windows [begin, end) of ends around the retrieved candidates.
  //! Pushes a query frame compared with n stored frames, and its index vector.
  void push_query(const std::uint8_t* bytes, const float* values, std::size_t n);
  std::vector<std::pair<std::size_t, std::size_t>> windows(std::size_t end_limit,
                                                           std::size_t* candidates);
  //! search()'s rest on the device (search_on_device): the windows there, the result back.
  Outcome search_device(std::size_t n, std::vector<float>* scores, Outcome outcome);
  //! scores of ends [a, b) appended to `out` as (end, score).
  void score_window(std::size_t a, std::size_t b, std::vector<std::pair<std::size_t, float>>& out);

  DescriptorLayout layout_;
  SequenceParams params_;
  std::size_t descriptor_bytes_;
  std::vector<std::int32_t> offsets_;                             // line_offsets(): speeds x L
  std::vector<long long> column_min_offset_, column_max_offset_;  // over the speeds, per column
  IndexVectorMaker stored_maker_;   // the stored frames' running statistics
  IndexVectorMaker session_maker_;  // a localisation session's own
  bool in_session_ = false;
  SequenceIndex index_;
  std::vector<float> last_vector_;           // the last query's index vector
  std::deque<std::vector<float>> replayed_;  // the newest L replayed frames' vectors
  std::deque<QueryFrame> queries_;           // newest first, at most L
  std::vector<engine::StoreRange> missing_;  // scratch: one query frame's missing stretches
  std::vector<float> stretch_;               // scratch: their distances
  std::vector<float> raw_;  // scratch: one column's distances over a window's reach
  std::vector<std::vector<float>> enhanced_;
  std::vector<float> line_sum_, best_;  // scratch: one window's line sums, best per end
  std::vector<std::uint8_t> line_valid_;
  std::vector<long long> enhanced_first_;
  std::vector<std::pair<std::size_t, std::size_t>> windows_;  // the last search's
  std::unique_ptr<engine::WindowSequenceSearch> device_;      // search_on_device()
  std::vector<engine::SequenceWindow> device_windows_;        // scratch: windows_ for it
  std::vector<float> device_scores_;                          // scratch: its window scores
};

}  // namespace ratslam::sequence_matching
