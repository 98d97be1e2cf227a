// SequenceParams: the `[sequence]` section of a config file (ours: OpenRatSLAM has none), the
// settings of sequence matching online (sequence view cells, `--sequence L`) and in batch
// (`ratslam match`). Units are frames (entries of the descriptor store) unless said otherwise.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "ratslam/engine/sequence_search.hpp"

namespace ratslam::sequence_matching {

struct SequenceParams {
  //! `length`: L, the frames of one sequence (the query and the L - 1 before it). 0 = off (the
  //! front end decides alone); `--sequence L` sets it. The search keeps L columns of one float
  //! per stored frame resident (resident_ring.hpp): a run or a match whose L x frames x 4 bytes
  //! would pass half of the machine's memory is refused, naming the estimate.
  int length = 0;
  //! `speed_min`, `speed_max`, `speed_step`: the speeds searched, stored frames per query frame:
  //! speed_min, speed_min + step, ... up to speed_max (inclusive, within 1e-9).
  double speed_min = 0.8;
  double speed_max = 1.2;
  double speed_step = 0.1;
  //! `enhancement_radius`: R of the contrast enhancement (±R stored frames).
  int enhancement_radius = 10;
  //! `uniqueness_radius`: the second-best end is taken outside ±this many frames of the best.
  int uniqueness_radius = 10;
  //! `uniqueness_threshold`: a sequence match is declared when uniqueness =
  //! (second score - best score) / L reaches this (enhanced units: z-scores per frame), and
  //! never without a second candidate (sequence_uniqueness.hpp).
  double uniqueness_threshold = 0.5;
  //! `map_uniqueness_threshold` (online only; ours): a recognised match (uniqueness_threshold)
  //! is the frame's view, handed to the pose cells and the experience map, only when its
  //! uniqueness also reaches this; a less unique one still counts as the view cells'
  //! recognition (SequenceViewCells::last_decision, eval's view-level scores) but the front end
  //! decides the frame, as when the sequence does not decide. So a map can ask more of a match
  //! than a recognition report does. 0 (the default): every recognised match is handed on.
  double map_uniqueness_threshold = 0.0;
  //! `map_uniqueness_threshold_other_traversal` (online only; ours): the same for a match of a
  //! frame of an earlier traversal (the previous folder of a run, an earlier session of an
  //! extended map): such a match is what a multi-traversal map is for, while a match within the
  //! traversal claims the route revisited itself. -1 (the default): map_uniqueness_threshold.
  double map_uniqueness_threshold_other_traversal = -1.0;
  //! The map's threshold for a match of a frame before / from `traversal_start`.
  double map_threshold(bool other_traversal) const {
    return other_traversal && map_uniqueness_threshold_other_traversal >= 0.0
               ? map_uniqueness_threshold_other_traversal
               : map_uniqueness_threshold;
  }
  //! `exclude_recent` (online only): the newest frames of the store that a query may not match,
  //! so a route is not recognised as itself a moment ago (at least L frames).
  int exclude_recent = 50;
  //! `single_frame_loops` (online only): 1 (the default) lets the front end's own single-frame
  //! match close a loop when the sequence decides nothing, as the issue's rule says ("otherwise
  //! the front end decides"); 0 holds such a match back: a frame the sequence does not recognise
  //! and that the front end matched to a template not active within the last exclude_recent
  //! frames stays at the previous frame's template (no loop closure by one frame alone).
  bool single_frame_loops = true;
  //! `start_length` (exhaustive search, online and `ratslam match`; ours): the first L - 1 frames
  //! of a traversal (in batch, the first L - 1 queries) have no sequence of L frames. 0 (the
  //! default) leaves them to the front end, as before; a value S >= 2 searches each of them from
  //! the S-th frame of the traversal on with the sequence it has, c < L frames (the same lines
  //! over its c columns; uniqueness = (second - best) / c), so a traversal's first stretch is
  //! matched as soon as a short sequence exists. S >= L changes nothing (every frame with a
  //! sequence already has L frames), so one value serves every L. With search = indexed it has
  //! no effect: the short search reads every stored frame's distance, which the indexed search
  //! exists not to do (a traversal's first L - 1 frames go to the front end there, as before).
  int start_length = 0;
  //! `search` (online only): "exhaustive" (the default) computes every stored frame's distance
  //! and searches every end, O(stored frames) per frame; "indexed" retrieves `index_candidates`
  //! ends from an approximate nearest-neighbour index of short sequences (hnswlib;
  //! sequence_index.hpp, sequence_index_vector.hpp say what it holds) and searches only the
  //! ends within ±`index_window` of each, with those windows' distances alone
  //! (indexed_sequence_search.hpp, which also gives its uniqueness rule). Not for fused front
  //! ends (raw+gist). `ratslam match` always searches exhaustively.
  std::string search = "exhaustive";
  //! `index_candidates`: K, the ends the index returns per frame, 1 .. 10000.
  int index_candidates = 50;
  //! `index_window`: ±W ends searched around each candidate, 0 .. 10000.
  int index_window = 20;
  //! `index_frames`: F, the frames whose index vectors one index item joins (the end and the
  //! F - 1 before it), 0 .. length; 0 (the default) = length, 1 = single frames.
  int index_frames = 0;
  //! `index_cell`: 8-bit templates are averaged over cell x cell pixels for the index vector
  //! (float descriptors are kept whole), 1 .. 64.
  int index_cell = 4;
  //! `index_zscore_frames`: M, the newest frames whose running mean and standard deviation
  //! z-score each index vector value (0: none), 0 .. 100000.
  int index_zscore_frames = 50;
  //! `index_localise_scan` (search = indexed, localising): what a frame the sequence does not
  //! decide is compared with in the front end: "candidates" (the default) the templates of the
  //! search's windows and the ±index_window around the last one recognised, O(K * W) a frame;
  //! "every" every template, O(templates) a frame (at 1M frames 18 ms against 2.5 ms, with about
  //! 9 points more revisits recognised: docs/performance.md, "Localisation against the index's
  //! candidates"). Mapping always compares with the candidates when indexed.
  std::string index_localise_scan = "candidates";
  //! `fusion_weights` (fused front ends, --frontend A+B): each part's weight in the fused
  //! distance, as `name:weight` pairs joined by commas, e.g. `raw:1,gist:2`; a part not named
  //! weighs 1, a name that is not a part is unused. Weights are finite and >= 0. Empty (the
  //! default): every part weighs the same (distance_column_store.hpp says how they combine).
  std::string fusion_weights;

  bool indexed() const { return search == "indexed"; }
  bool localises_among_candidates() const { return index_localise_scan == "candidates"; }
  //! fusion_weights for a fused front end of these parts (in order): one weight per part, or
  //! empty when fusion_weights is. Throws ParameterError when fusion_weights is malformed, or
  //! weighs every one of these parts 0.
  std::vector<double> fusion_weights_of(const std::vector<std::string>& parts) const;
  //! index_frames with 0 resolved to length.
  int frames_per_index_vector() const { return index_frames == 0 ? length : index_frames; }

  bool enabled() const { return length > 0; }
  //! Throws ParameterError naming the INI key and its value.
  void validate() const;
  //! The speeds as a list (speed_min, speed_min + step, ..., <= speed_max).
  std::vector<double> speeds() const;
  //! The engine's search parameters (length must be > 0).
  engine::SequenceSearchParams search_params() const;
};

}  // namespace ratslam::sequence_matching
