// Scoring the experience map's loop closures against the same ground truth as the view cells:
// what the pose-cell network adds on top of the view matches. A frame whose action linked the
// current experience to an existing one (kCreateEdge) closes a loop onto that experience; it
// counts when the ground truth counts (frame, r), r the frame that made the experience (another
// traversal, or at least min_gap frames earlier), and is true when the ground truth says so.
//   precision = true / (true + false)   (1 when the map closed no loop)
//   recall    = true / positives        (the same positives as the view-cell figures)
#pragma once

#include <vector>

#include "eval/ground_truth.hpp"
#include "eval/loop_closure_metrics.hpp"
#include "slam/system.hpp"

namespace ratslam::eval {

//! results: one per frame of the run (results.size() == truth.frames(), std::invalid_argument
//! otherwise). view_cells in the counts is the number of experiences made.
MatchCounts score_experience_loop_closures(const std::vector<FrameResult>& results,
                                           const LoopGroundTruth& truth);

}  // namespace ratslam::eval
