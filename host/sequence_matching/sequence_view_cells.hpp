// SequenceViewCells: sequence matching (SeqSLAM-style) in front of any front end's view cells.
//
// Every frame's descriptor is kept (not only the templates'): the search assumes a constant
// number of stored entries per query frame along a line, which holds for frames (one per frame)
// but not for templates, which are made only on novelty and so are spaced unevenly along the
// route (docs/architecture.md, "Sequence view cells", says what that choice measured). A frame
// t > 0 brings one distance column against frames 0 .. t-1 to the backend's SequenceSearch; once
// L columns are resident, the ends j < t - exclude_recent are searched. When the best end is
// unique enough (sequence_uniqueness.hpp's rule), the frame recognises frame j's place (and, when
// also as unique as map_uniqueness_threshold asks, hands it on): the
// ViewMatch is the template active at frame j (ViewMatch::frame = j, and, panoramic, the
// heading of the frame's best shift against frame j) and the front end's view cells do not see
// the frame. Otherwise (no decision yet, or not unique) the front end's view cells decide as they
// do alone (match or novelty); with single_frame_loops = 0 a match of theirs onto a template not
// active within the last exclude_recent frames is held back, and the frame stays at the previous
// frame's template (ViewMatch::frame = t - 1). Frames before the L-th, or with fewer than 2R+1
// or no searchable stored frames, get no sequence decision. With `[sequence] search = indexed`
// the search looks only at windows around an index's candidates (indexed_sequence_search.hpp),
// and a frame the sequence does not decide goes to the front end's process_among() (localising:
// recognise_among()) with the candidates front_end_candidates() gives (a front end that cannot
// restrict scans every cell).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "ratslam/engine/backend.hpp"
#include "sequence_matching/distance_column_store.hpp"
#include "sequence_matching/frame_descriptor_encoder.hpp"
#include "sequence_matching/indexed_sequence_search.hpp"
#include "sequence_matching/sequence_params.hpp"
#include "sequence_matching/sequence_uniqueness.hpp"
#include "slam/view_cells.hpp"

namespace ratslam::sequence_matching {

//! What the sequence search found for one frame (whether or not it decided).
struct SequenceDecision {
  bool searched = false;    //!< L columns and a searchable range were there
  long long end = -1;       //!< best end frame (-1 when not searched or none valid)
  double score = 0.0;       //!< its score (sum of L enhanced values)
  bool has_second = false;  //!< a candidate lies outside ±uniqueness_radius of `end`
  double uniqueness = 0.0;  //!< (second - best) / L; 0 without a second candidate
  bool recognised = false;  //!< recognised_at(the view cells' threshold): the frame matched `end`

  //! The decision rule at uniqueness threshold u (eval replays it for every u):
  //! sequence_uniqueness.hpp's, the one `ratslam match` uses.
  bool recognised_at(double u) const {
    return SequenceUniqueness{has_second, uniqueness}.unique_at(u);
  }
  //! The map's rule (SequenceViewCells and eval's replay of its full run): recognised at u and as
  //! unique as the map's threshold asks, map_uniqueness_threshold_other_traversal when the
  //! matched frame lies before `traversal_start` (the first frame of the query's traversal; every
  //! stored frame when localising), map_uniqueness_threshold otherwise. Else the front end
  //! decides the frame.
  bool handed_over_at(double u, std::size_t traversal_start, const SequenceParams& p) const {
    const bool other = end >= 0 && static_cast<std::size_t>(end) < traversal_start;
    return recognised_at(std::max(u, p.map_threshold(other)));
  }
};

//! True when a match of frame t onto template `id` closes a loop: the template was not active
//! within the last `exclude_recent` frames (last_active: template id -> last frame, -1 never).
inline bool closes_loop(const std::vector<long long>& last_active, int id, std::size_t t,
                        int exclude_recent) {
  const long long last =
      id >= 0 && static_cast<std::size_t>(id) < last_active.size() ? last_active[id] : -1;
  return static_cast<long long>(t) - last > exclude_recent;
}

class SequenceViewCells final : public ViewCells {
 public:
  //! inner: the front end's own view cells; encoder: its descriptor; backend: where the
  //! descriptors, the columns and the search live (not null). params are validated
  //! (ParameterError); params.length must be > 0.
  SequenceViewCells(std::unique_ptr<ViewCells> inner,
                    std::unique_ptr<FrameDescriptorEncoder> encoder, const SequenceParams& params,
                    std::shared_ptr<engine::ComputeBackend> backend);

  ViewMatch process(const cv::Mat& image, ChannelOrder order) override;
  std::size_t size() const override { return inner_->size(); }
  ViewScanStatistics scan_statistics() const override { return inner_->scan_statistics(); }

  //! Localisation against the stored frames (none are added): the same search over every stored
  //! frame (no exclude_recent: the query is another session), else the front end's recognise()
  //! (indexed, with a front end that restricts_to_candidates(): its recognise_among() over the
  //! windows' templates and the ±index_window cells around the last one recognised).
  ViewMatch recognise(const cv::Mat& image, ChannelOrder order) override;
  SequenceIndex* retrieval_index() const override {
    return indexed_ ? &indexed_->index() : nullptr;
  }
  //! The front end's records, with every stored frame's descriptor and the template active at
  //! it in `frames` (read back from the backend, which holds the only copy); front_end carries
  //! the front end's own front_end bytes and the descriptor layout (sequence_state.hpp).
  ViewCellsState state(std::size_t first = 0) const override { return state_since(first, 0); }
  //! As state(first), with the frames from first_frame on only (<= frames(), else
  //! std::invalid_argument).
  ViewCellsState state_since(std::size_t first, std::size_t first_frame) const override;
  bool cells_change() const override { return inner_->cells_change(); }
  //! Restores the front end and the stored frames (those of `frames`, after any a version-3
  //! front_end record holds: frames.first must be their count), and recomputes the newest L - 1
  //! columns from them, so the next frame decides exactly as in the run that saved the state.
  void restore(const ViewCellsState& state) override;
  //! No sequence spans the boundary: the resident columns are dropped, and the next search comes
  //! once L frames of the new traversal are in (start_length frames with
  //! SequenceParams::start_length; the frames before it still decide as the front end alone).
  //! Saved and restored with the state.
  void begin_traversal() override;
  std::vector<MapObject> last_frame_objects() const override {
    return inner_->last_frame_objects();
  }

  //! The last processed (or recognised) frame's search.
  const SequenceDecision& last_decision() const { return last_; }
  //! Keep every end's score of each search (off by default): eval's Recall@N ranks by them.
  void keep_scores(bool keep) { keep_scores_ = keep; }
  //! With keep_scores: the last search's score of every stored frame as an end (+infinity outside
  //! the searched range); empty when the last frame was not searched.
  const std::vector<float>& last_scores() const { return scores_; }
  const SequenceParams& params() const { return params_; }
  std::size_t frames() const { return template_of_frame_.size(); }
  //! Indexed: the templates the front end compared the last frame with (ascending), empty when
  //! the sequence decided or the front end scanned every template (not indexed, a front end
  //! that cannot restrict, or no search yet: the first L frames of a traversal).
  const std::vector<int>& last_front_end_candidates() const { return candidates_; }

 private:
  //! Pushes the column of `d` against the stored frames, and searches [0, end_limit).
  SequenceDecision search(const FrameDescriptor& d, std::size_t end_limit);
  SequenceDecision indexed_search(const FrameDescriptor& d, std::size_t end_limit);
  //! Of n stored frames, the first whose column a restore recomputes (the resident ones).
  std::size_t first_resident_frame(std::size_t n) const;
  //! SequenceDecision::handed_over_at at the view cells' threshold: the match is the frame's view.
  bool hands_over(const SequenceDecision& decision, std::size_t traversal_start) const {
    return decision.handed_over_at(params_.uniqueness_threshold, traversal_start, params_);
  }
  //! The view of query `d` recognising the last search's best end (the template active there).
  ViewMatch sequence_match(const FrameDescriptor& d);
  //! A searched frame's decision from the search's best and second end over sequences of
  //! `length` frames (the shared rule).
  SequenceDecision decide(const engine::SequenceResult& r, int length) const;
  //! start_length: query `d` and the c - 1 query frames before it (recent_queries_), the
  //! traversal's or session's first c < L, searched as a sequence of c frames over
  //! [0, end_limit).
  engine::SequenceResult search_start(const FrameDescriptor& d, std::size_t c,
                                      std::size_t end_limit);
  //! start_length: remembers a query frame whose column was pushed against `against` stored
  //! frames, while a later frame's start search may read it.
  void remember_query(const FrameDescriptor& d, std::size_t against);
  //! Drops the resident columns and the query frames behind them (a new traversal or session).
  void drop_columns();
  void append_frame(const FrameDescriptor& d, int template_id);
  //! The newest column's distance to stored frame j (the match error), read from the search.
  float newest_distance(std::size_t j) const;
  //! single_frame_loops = 0: the front end's match of frame t, held back if it closes a loop.
  ViewMatch hold_back_single_frame_loop(const ViewMatch& match, std::size_t t) const;
  void clear_frames();
  //! Indexed, frame t searched: the templates active at the frames of the search's windows, and
  //! the local continuity a route relies on between sequence matches: mapping, the templates
  //! active at the last exclude_recent frames and the newest exclude_recent templates;
  //! localising (no frame of its session is stored), the ±index_window cells around the last
  //! one recognised. Ascending, into candidates_.
  void front_end_candidates(std::size_t t, bool mapping);
  //! restore(), indexed: rebuilds the index from every stored frame's bytes and floats.
  void restore_index(const std::vector<std::uint8_t>& bytes, const std::vector<float>& values);
  //! indexed_ afresh, on the device where the backend offers a windowed search of store_.
  void make_indexed_search();

  std::unique_ptr<ViewCells> inner_;
  std::unique_ptr<FrameDescriptorEncoder> encoder_;
  SequenceParams params_;
  std::shared_ptr<engine::ComputeBackend> backend_;
  DistanceColumnStore store_;  // every stored frame's descriptor: their only copy
  std::unique_ptr<engine::SequenceSearch> search_;
  // start_length (exhaustive): the traversal's first L - 2 query frames, oldest first, each with
  // the stored frames its column was made against. Mapping, they are stored frames too;
  // localising, they are stored nowhere else.
  std::deque<std::pair<FrameDescriptor, std::size_t>> recent_queries_;
  std::vector<int> template_of_frame_;
  std::vector<long long> last_active_;  // template id -> last frame it was active at
  SequenceDecision last_;
  bool keep_scores_ = false;
  std::vector<float> scores_;        // keep_scores: the last search's scores per end
  bool localising_ = false;          // recognise() has cleared the mapping run's columns
  int last_recognised_ = -1;         // localising: the last view cell a frame recognised
  std::size_t traversal_start_ = 0;  // first frame of the current traversal (begin_traversal)
  // [sequence] search = indexed: the index and its windowed search (search_ then unused).
  std::unique_ptr<IndexedSequenceSearch> indexed_;
  float indexed_distance_ = 0.0f;  // indexed: the last search's distance to its best end
  std::vector<int> candidates_;    // indexed: the last frame's front-end candidates
};

}  // namespace ratslam::sequence_matching
