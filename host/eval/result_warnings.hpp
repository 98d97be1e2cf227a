// Warnings about a best-F1 point that says little: a store collapsed to a few view cells (every
// frame "recognises" one of them), or a recall resting on a handful of frames. `eval` prints
// them, writes them to summary.json ("warnings") and the report shows them, so that a figure
// such as best F1 0.05 at a threshold where the run made 4 view cells is not taken at face value.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "eval/loop_closure_metrics.hpp"

namespace ratslam::eval {

struct ResultWarningLimits {
  //! The best point's view cells under this fraction of the frames: the store collapsed.
  double min_view_cell_fraction = 0.05;
  //! Fewer true matches than this at the best point: the recall rests on a handful of frames.
  std::size_t min_true_matches = 10;
};

//! One line per problem with the best-F1 point of `curve` (summarised in `summary`) over
//! `frames` frames; empty when there is none (or the curve is empty).
std::vector<std::string> result_warnings(const std::vector<PrPoint>& curve,
                                         const PrSummary& summary, std::size_t frames,
                                         const ResultWarningLimits& limits = {});

//! `ratslam run`'s form of the first warning: a run of `frames` frames that made `templates`
//! templates, fewer than limits.min_view_cell_fraction of its frames (and at least 20 frames,
//! below which a short run may well revisit one place); empty when fine.
std::string template_collapse_warning(std::size_t templates, std::size_t frames,
                                      const ResultWarningLimits& limits = {});

}  // namespace ratslam::eval
