#include "eval/loop_closure_metrics.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

namespace ratslam::eval {

const char* outcome_name(FrameOutcome outcome) {
  switch (outcome) {
    case FrameOutcome::kNewTemplate:
      return "new";
    case FrameOutcome::kNotLoop:
      return "not_loop";
    case FrameOutcome::kTrueLoop:
      return "true";
    case FrameOutcome::kFalseLoop:
      return "false";
  }
  return "?";
}

double MatchCounts::precision() const {
  const std::size_t detections = true_matches + false_matches;
  return detections == 0 ? 1.0 : static_cast<double>(true_matches) / detections;
}

double MatchCounts::recall() const {
  return positives == 0 ? 0.0 : static_cast<double>(true_matches) / positives;
}

double MatchCounts::f1() const {
  const double p = precision(), r = recall();
  return p + r > 0.0 && true_matches > 0 ? 2.0 * p * r / (p + r) : 0.0;
}

MatchCounts score_matches(const std::vector<ViewMatch>& matches, const LoopGroundTruth& truth,
                          std::vector<FrameScore>* per_frame) {
  if (matches.size() != truth.frames())
    throw std::invalid_argument("score_matches: " + std::to_string(matches.size()) +
                                " decisions for " + std::to_string(truth.frames()) + " frames");
  MatchCounts counts;
  counts.positives = truth.positives();
  std::vector<std::size_t> creator;  // template id -> frame that made it
  if (per_frame) per_frame->assign(matches.size(), FrameScore{});
  for (std::size_t f = 0; f < matches.size(); ++f) {
    const ViewMatch& m = matches[f];
    FrameScore score;
    if (m.is_new) {
      if (m.id != static_cast<int>(creator.size()))
        throw std::invalid_argument("score_matches: template " + std::to_string(m.id) +
                                    " made out of order at frame " + std::to_string(f));
      creator.push_back(f);
      score.reference = static_cast<long long>(f);
    } else {
      if (m.id < 0 || static_cast<std::size_t>(m.id) >= creator.size())
        throw std::invalid_argument("score_matches: frame " + std::to_string(f) +
                                    " matched unknown template " + std::to_string(m.id));
      if (m.frame >= static_cast<long long>(f))
        throw std::invalid_argument("score_matches: frame " + std::to_string(f) +
                                    " matched the later frame " + std::to_string(m.frame));
      // A sequence match names the frame it recognised; others the template's first frame.
      const std::size_t ref = m.frame >= 0 ? static_cast<std::size_t>(m.frame)
                                           : creator[static_cast<std::size_t>(m.id)];
      score.reference = static_cast<long long>(ref);
      if (!truth.counts(f, ref)) {
        score.outcome = FrameOutcome::kNotLoop;
      } else if (truth.correct(f, ref)) {
        score.outcome = FrameOutcome::kTrueLoop;
        ++counts.true_matches;
      } else {
        score.outcome = FrameOutcome::kFalseLoop;
        ++counts.false_matches;
      }
    }
    if (per_frame) (*per_frame)[f] = score;
  }
  counts.view_cells = creator.size();
  return counts;
}

PrPoint make_pr_point(double threshold, const MatchCounts& counts) {
  PrPoint p;
  p.threshold = threshold;
  p.precision = counts.precision();
  p.recall = counts.recall();
  p.f1 = counts.f1();
  p.counts = counts;
  return p;
}

double pr_auc(const std::vector<PrPoint>& curve) {
  std::map<double, double> best;  // recall -> highest precision
  for (const PrPoint& p : curve) {
    if (p.counts.true_matches + p.counts.false_matches == 0) continue;
    auto [it, inserted] = best.emplace(p.recall, p.precision);
    if (!inserted) it->second = std::max(it->second, p.precision);
  }
  if (best.empty()) return 0.0;
  double area = best.begin()->first * best.begin()->second;  // flat back to recall 0
  for (auto it = best.begin(), next = std::next(it); next != best.end(); ++it, ++next)
    area += (next->first - it->first) * (it->second + next->second) / 2.0;
  return area;
}

PrSummary summarise_curve(const std::vector<PrPoint>& curve) {
  PrSummary s;
  if (curve.empty()) return s;
  for (std::size_t i = 0; i < curve.size(); ++i)
    if (curve[i].f1 > curve[s.best_index].f1) s.best_index = i;
  const PrPoint& best = curve[s.best_index];
  s.best_f1 = best.f1;
  s.precision_at_best_f1 = best.precision;
  s.recall_at_best_f1 = best.recall;
  s.threshold_at_best_f1 = best.threshold;
  s.view_cells = best.counts.view_cells;
  for (const PrPoint& p : curve)
    if (p.counts.false_matches == 0 && p.counts.true_matches > 0)
      s.recall_at_100_precision = std::max(s.recall_at_100_precision, p.recall);
  s.auc = pr_auc(curve);
  return s;
}

}  // namespace ratslam::eval
