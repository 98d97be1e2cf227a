// Scoring the view cells' matching decisions against loop-closure ground truth, and summarising
// a precision-recall curve (best F1, recall at 100 % precision, area under the curve).
//
// One decision per frame: a frame that matched an existing template (not a new one) onto a
// template made at frame r (or, for a sequence match, onto the frame r it names in
// ViewMatch::frame) is a loop closure when the ground truth counts (q, r); it is a true
// match when correct, a false one otherwise. Frames that created a template, or matched a template
// the rule does not count (same traversal, or closer than min_gap), are no loop closure.
//   precision = true / (true + false)   (1 when there is no loop closure at all: nothing false)
//   recall    = true / positives        (positives: frames with a true place they may close onto)
// A wrong match costs precision and recall alike: its frame is a positive that got no true match.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "eval/ground_truth.hpp"
#include "slam/view_match.hpp"

namespace ratslam::eval {

enum class FrameOutcome {
  kNewTemplate,  //!< the frame created a template
  kNotLoop,      //!< matched a template the rule does not count as a loop closure
  kTrueLoop,     //!< a true loop closure
  kFalseLoop,    //!< a false loop closure
};
const char* outcome_name(FrameOutcome outcome);  //!< "new", "not_loop", "true", "false"

struct FrameScore {
  FrameOutcome outcome = FrameOutcome::kNewTemplate;
  long long reference = -1;  //!< frame that made the matched template (-1 when none)
};

struct MatchCounts {
  std::size_t true_matches = 0;
  std::size_t false_matches = 0;
  std::size_t positives = 0;
  std::size_t view_cells = 0;  //!< templates made
  double precision() const;
  double recall() const;
  double f1() const;
};

//! Scores one decision per frame (matches.size() must equal truth.frames(); throws
//! std::invalid_argument otherwise). Template ids must be made in order 0, 1, 2, ...
MatchCounts score_matches(const std::vector<ViewMatch>& matches, const LoopGroundTruth& truth,
                          std::vector<FrameScore>* per_frame = nullptr);

struct PrPoint {
  double threshold = 0.0;
  double precision = 1.0;
  double recall = 0.0;
  double f1 = 0.0;
  MatchCounts counts;
};
PrPoint make_pr_point(double threshold, const MatchCounts& counts);

struct PrSummary {
  double best_f1 = 0.0;
  double precision_at_best_f1 = 0.0;
  double recall_at_best_f1 = 0.0;
  double threshold_at_best_f1 = 0.0;
  std::size_t best_index = 0;            //!< index of the best-F1 point (first of equals)
  double recall_at_100_precision = 0.0;  //!< most recall with no false match and >= 1 true
  double auc = 0.0;                      //!< see pr_auc
  std::size_t view_cells = 0;            //!< templates made at the best-F1 threshold
};

//! Area under the precision-recall curve, trapezoid rule over recall. Convention: only points
//! with at least one loop closure take part (precision is otherwise undefined); at equal recall
//! the highest precision is kept; the curve is extended flat from the lowest recall back to
//! recall 0 and not beyond the highest recall reached. 0 when no point has a loop closure.
double pr_auc(const std::vector<PrPoint>& curve);

//! Summarises a curve (in any threshold order; the best F1 is the first maximum in that order).
//! An empty curve gives all zeros.
PrSummary summarise_curve(const std::vector<PrPoint>& curve);

}  // namespace ratslam::eval
