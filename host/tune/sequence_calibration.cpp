// One-sequence calibration: the online view cells once per trial, scored part by part.
#include "tune/sequence_calibration.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "eval/eval_frontend.hpp"
#include "eval/loop_closure_metrics.hpp"
#include "eval/sequence_eval_frontend.hpp"
#include "eval/threshold_sweep.hpp"
#include "io/frame_source.hpp"
#include "registry/frontend_registry.hpp"

namespace ratslam::tune {
namespace {

using Clock = std::chrono::steady_clock;

// The counts of frames first .. last-1 only (positives: theirs).
eval::MatchCounts part_counts(const std::vector<eval::FrameScore>& scores,
                              const eval::LoopGroundTruth& truth, std::size_t first,
                              std::size_t last, std::size_t view_cells) {
  eval::MatchCounts c;
  c.view_cells = view_cells;
  for (std::size_t f = first; f < last; ++f) {
    if (truth.has_true_place(f)) ++c.positives;
    if (scores[f].outcome == eval::FrameOutcome::kTrueLoop) ++c.true_matches;
    if (scores[f].outcome == eval::FrameOutcome::kFalseLoop) ++c.false_matches;
  }
  return c;
}

}  // namespace

eval::LoopGroundTruth sequence_ground_truth(const CalibrationSet& set) {
  std::vector<eval::FrameOrigin> origins;
  origins.reserve(set.query_images.size());
  for (const std::string& path : set.query_images) {
    const std::filesystem::path p(path);
    origins.push_back({0, p.parent_path().filename().string(), p.filename().string()});
  }
  return eval::LoopGroundTruth::load(set.ground_truth, origins, set.tolerance, set.min_gap);
}

void split_one_sequence(CalibrationSet& set) {
  if (!(set.split > 0.0 && set.split < 1.0))
    throw std::invalid_argument("tune: the split must lie strictly between 0 and 1, not " +
                                std::to_string(set.split));
  const eval::LoopGroundTruth truth = sequence_ground_truth(set);
  std::vector<std::size_t> positive;
  for (std::size_t f = 0; f < truth.frames(); ++f)
    if (truth.has_true_place(f)) positive.push_back(f);
  if (positive.size() < 2)
    throw std::invalid_argument("tune: the sequence has " + std::to_string(positive.size()) +
                                " frame(s) with a true place (at least " +
                                std::to_string(set.min_gap) +
                                " frames back); a split needs at least 2");
  const auto m = std::clamp<std::size_t>(
      static_cast<std::size_t>(std::floor(set.split * static_cast<double>(positive.size()))), 1,
      positive.size() - 1);
  set.choose_frames = positive[m - 1] + 1;
}

TrialResult run_sequence_trial(const CalibrationSet& set, const Trial& trial,
                               const SystemConfig& base, const std::string& default_frontend) {
  const auto start = Clock::now();
  auto [r, config] = set_up_trial(trial, set, base, default_frontend);
  const std::size_t c = set.choose_queries();
  const std::size_t n = set.query_images.size();
  if (static_cast<std::size_t>(config.sequence.length) > c) {
    r.error = "a sequence of " + std::to_string(config.sequence.length) +
              " frames is longer than the " + std::to_string(c) + " frames of the choose part";
    return r;
  }
  const eval::LoopGroundTruth truth = sequence_ground_truth(set);
  std::unique_ptr<eval::EvalFrontEnd> frontend;
  try {
    frontend = eval::make_sequence_eval_frontend(r.frontend, config);
  } catch (const std::invalid_argument& e) {
    r.error = e.what();
    return r;
  }
  for (const std::string& path : set.query_images) frontend->add_frame(read_image(path));

  const std::vector<double> thresholds = eval::parse_thresholds(eval::kDefaultSequenceThresholds);
  std::vector<eval::PrPoint> choose(thresholds.size()), report(thresholds.size());
  tbb::parallel_for(std::size_t{0}, thresholds.size(), [&](std::size_t i) {
    std::vector<eval::FrameScore> scores;
    const eval::MatchCounts all =
        eval::score_matches(frontend->replay(thresholds[i]), truth, &scores);
    choose[i] =
        eval::make_pr_point(thresholds[i], part_counts(scores, truth, 0, c, all.view_cells));
    report[i] =
        eval::make_pr_point(thresholds[i], part_counts(scores, truth, c, n, all.view_cells));
  });
  r.choose.curve = choose;
  r.choose.summary = eval::summarise_curve(choose);
  r.choose.queries = c;
  r.report.curve = report;
  r.report.summary = eval::summarise_curve(report);
  r.report.queries = n - c;
  // The report part at the choose part's threshold (a point of the same sweep): the honest figure.
  r.report.at_fixed_threshold = report[r.choose.summary.best_index];
  r.report_at_chosen_threshold = r.report.at_fixed_threshold;
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

}  // namespace ratslam::tune
