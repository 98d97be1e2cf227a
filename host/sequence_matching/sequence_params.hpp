// SequenceParams: the `[sequence]` section of a config file (ours: OpenRatSLAM has none), the
// settings of sequence matching online (sequence view cells, `--sequence L`) and in batch
// (`ratslam match`). Units are frames (entries of the descriptor store) unless said otherwise.
#pragma once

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
  //! `exclude_recent` (online only): the newest frames of the store that a query may not match,
  //! so a route is not recognised as itself a moment ago (at least L frames).
  int exclude_recent = 50;
  //! `single_frame_loops` (online only): 1 (the default) lets the front end's own single-frame
  //! match close a loop when the sequence decides nothing, as the issue's rule says ("otherwise
  //! the front end decides"); 0 holds such a match back: a frame the sequence does not recognise
  //! and that the front end matched to a template not active within the last exclude_recent
  //! frames stays at the previous frame's template (no loop closure by one frame alone).
  bool single_frame_loops = true;

  bool enabled() const { return length > 0; }
  //! Throws ParameterError naming the INI key and its value.
  void validate() const;
  //! The speeds as a list (speed_min, speed_min + step, ..., <= speed_max).
  std::vector<double> speeds() const;
  //! The engine's search parameters (length must be > 0).
  engine::SequenceSearchParams search_params() const;
};

}  // namespace ratslam::sequence_matching
