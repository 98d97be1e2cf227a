// Several calibration sets: each on the common grid, then their counts summed.
#include "tune/calibration_sets.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <sstream>
#include <stdexcept>

#include "eval/sequence_eval_frontend.hpp"
#include "eval/threshold_sweep.hpp"
#include "io/frame_source.hpp"
#include "tune/sequence_calibration.hpp"

namespace ratslam::tune {
namespace {

const std::vector<double>& common_grid() {
  static const std::vector<double> grid = eval::parse_thresholds(eval::kDefaultSequenceThresholds);
  return grid;
}

PartScores pool_parts(const std::vector<TrialResult>& per_set, PartScores TrialResult::*part) {
  PartScores pooled;
  pooled.curve = (per_set.front().*part).curve;
  for (eval::PrPoint& p : pooled.curve) p.counts = eval::MatchCounts{};
  for (const TrialResult& r : per_set) {
    const PartScores& s = r.*part;
    if (s.curve.size() != pooled.curve.size())
      throw std::invalid_argument("tune: the calibration sets were swept on different grids");
    pooled.queries += s.queries;
    for (std::size_t i = 0; i < s.curve.size(); ++i) {
      if (s.curve[i].threshold != pooled.curve[i].threshold)
        throw std::invalid_argument("tune: the calibration sets were swept on different grids");
      eval::MatchCounts& c = pooled.curve[i].counts;
      c.true_matches += s.curve[i].counts.true_matches;
      c.false_matches += s.curve[i].counts.false_matches;
      c.positives += s.curve[i].counts.positives;
      c.view_cells += s.curve[i].counts.view_cells;
    }
  }
  for (eval::PrPoint& p : pooled.curve) p = eval::make_pr_point(p.threshold, p.counts);
  pooled.summary = eval::summarise_curve(pooled.curve);
  return pooled;
}

// The sum of the per-set maps into r (the map objective), when every set has them.
void pool_maps(TrialResult& r) {
  const bool maps = std::all_of(r.per_set.begin(), r.per_set.end(),
                                [](const TrialResult& s) { return s.choose_map && s.report_map; });
  if (!maps) return;
  MapCounts choose, report;
  for (const TrialResult& s : r.per_set) {
    choose += *s.choose_map;
    report += *s.report_map;
  }
  r.choose_map = choose;
  r.report_map = report;
}

// The map objective's step after the view sweep (map_calibration.hpp): every set at the (pooled)
// choose part's best-F1 threshold, their counts summed.
void add_map_scores(const std::vector<CalibrationSet>& sets, const Trial& trial,
                    const SystemConfig& base, TrialResult& r) {
  if (!r.error.empty()) return;
  const auto start = std::chrono::steady_clock::now();
  const double threshold = r.choose.summary.threshold_at_best_f1;
  if (r.per_set.empty()) {
    score_trial_map(sets.front(), trial_on(trial, sets.front()).config(base), threshold, r);
  } else {
    for (std::size_t k = 0; k < sets.size(); ++k) {
      score_trial_map(sets[k], trial_on(trial, sets[k]).config(base), threshold, r.per_set[k]);
      if (!r.per_set[k].error.empty()) {
        r.error = "calibration set " + std::to_string(k + 1) + ": " + r.per_set[k].error;
        return;
      }
    }
    pool_maps(r);
  }
  r.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// "N <what> for M calibration sets" unless N is 1 (or, where allowed, 0) or M.
void check_count(std::size_t n, std::size_t sets, bool none_allowed, const char* what) {
  if (n == sets || n == 1 || (none_allowed && n == 0)) return;
  throw std::invalid_argument("tune: " + std::to_string(n) + " " + what + " for " +
                              std::to_string(sets) +
                              " calibration sets: give one for all, or one per set (pairs first)");
}

}  // namespace

std::vector<std::pair<std::string, std::string>> parse_fixed_settings(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> fixed;
  std::istringstream in(text);
  for (std::string token; in >> token;) {
    const std::size_t eq = token.find('=');
    const std::string setting = token.substr(0, eq);
    if (eq == std::string::npos || eq == 0 || eq + 1 == token.size() ||
        (setting != "frontend" && setting.find('.') == std::string::npos))
      throw std::invalid_argument("tune: fixed setting '" + token +
                                  "' is not frontend=NAME or section.key=value");
    for (const auto& f : fixed)
      if (f.first == setting)
        throw std::invalid_argument("tune: fixed setting '" + setting + "' given twice in '" +
                                    text + "'");
    fixed.emplace_back(setting, token.substr(eq + 1));
  }
  if (fixed.empty()) throw std::invalid_argument("tune: a fixed setting list is empty");
  return fixed;
}

void check_fixed_settings(const std::vector<CalibrationSet>& sets, const std::vector<Trial>& trials,
                          const SystemConfig& base, const std::string& default_frontend) {
  for (std::size_t k = 0; k < sets.size(); ++k) {
    if (sets[k].fixed.empty()) continue;
    const std::string set = "calibration set " + std::to_string(k + 1);
    for (const Trial& t : trials) {
      for (const auto& [setting, value] : sets[k].fixed)
        for (const auto& [varied, unused] : t.settings)
          if (varied == setting)
            throw SearchSpaceError(set + " fixes '" + setting +
                                   "', which the search space varies: give it one or the other");
      std::vector<SearchAxis> axes;  // one trial's settings with the set's, as a space of one
      for (const auto& [setting, value] : trial_on(t, sets[k]).settings)
        axes.push_back({setting, {value}});
      try {
        enumerate_trials(SearchSpace{axes}, base, default_frontend);
      } catch (const SearchSpaceError& e) {
        throw SearchSpaceError(set + ", with its fixed settings: " + e.what());
      }
    }
  }
}

std::vector<CalibrationSet> make_calibration_sets(const CalibrationInputs& in) {
  if (in.reference_folders.size() != in.query_folders.size())
    throw std::invalid_argument("tune: " + std::to_string(in.reference_folders.size()) +
                                " reference and " + std::to_string(in.query_folders.size()) +
                                " query folders: give them in pairs");
  const std::size_t n = in.reference_folders.size() + in.sequence_folders.size();
  if (n == 0 || in.ground_truths.empty())
    throw std::invalid_argument(
        "tune needs reference and query folders with a ground truth, or a sequence folder with "
        "one");
  check_count(in.ground_truths.size(), n, false, "ground truths");
  check_count(in.tolerances.size(), n, true, "tolerances");
  check_count(in.fixed.size(), n, true, "fixed settings");
  std::vector<CalibrationSet> sets(n);
  for (std::size_t k = 0; k < n; ++k) {
    CalibrationSet& set = sets[k];
    const bool pair = k < in.reference_folders.size();
    if (pair) {
      set.reference_images = list_image_folder(in.reference_folders[k]);
      set.query_images = list_image_folder(in.query_folders[k]);
    } else {
      set.query_images = list_image_folder(in.sequence_folders[k - in.reference_folders.size()]);
    }
    set.ground_truth = in.ground_truths[in.ground_truths.size() == 1 ? 0 : k];
    if (!in.tolerances.empty()) set.tolerance = in.tolerances[in.tolerances.size() == 1 ? 0 : k];
    if (!in.fixed.empty()) set.fixed = parse_fixed_settings(in.fixed[in.fixed.size() == 1 ? 0 : k]);
    set.split = in.split;
    set.min_gap = in.min_gap;
    if (!pair) split_one_sequence(set);  // reads the ground truth now
    set.choose_queries();                // a split that leaves a part empty fails now
  }
  return sets;
}

TrialResult pool_trial_results(std::vector<TrialResult> per_set) {
  if (per_set.empty()) throw std::invalid_argument("tune: no calibration set");
  TrialResult r;
  r.index = per_set.front().index;
  r.label = per_set.front().label;
  r.frontend = per_set.front().frontend;
  // Sets with front ends of their own (tune --fixed): each set's, in order.
  for (std::size_t k = 1; k < per_set.size(); ++k)
    if (per_set[k].frontend != per_set.front().frontend) {
      r.frontend.clear();
      for (const TrialResult& s : per_set)
        r.frontend += (r.frontend.empty() ? "" : "|") + s.frontend;
      break;
    }
  for (std::size_t k = 0; k < per_set.size(); ++k) {
    r.seconds += per_set[k].seconds;
    if (r.error.empty() && !per_set[k].error.empty())
      r.error = "calibration set " + std::to_string(k + 1) + ": " + per_set[k].error;
  }
  if (r.error.empty()) {
    r.choose = pool_parts(per_set, &TrialResult::choose);
    r.report = pool_parts(per_set, &TrialResult::report);
    // The choose part's threshold is a grid value: the report's point there is the honest one.
    r.report.at_fixed_threshold = r.report.curve.at(r.choose.summary.best_index);
    r.report_at_chosen_threshold = r.report.at_fixed_threshold;
  }
  r.per_set = std::move(per_set);
  if (r.error.empty()) pool_maps(r);  // the map objective's counts, each set's at that threshold
  return r;
}

void score_same_queries(std::vector<CalibrationSet>& sets, const std::vector<Trial>& trials,
                        const SystemConfig& base) {
  for (CalibrationSet& set : sets) {
    int longest = 0;  // of this set's trials (its fixed settings may set L)
    for (const Trial& t : trials)
      longest = std::max(longest, trial_on(t, set).config(base).sequence.length);
    if (set.one_sequence() || longest < 1) continue;
    const std::size_t m = set.choose_queries();
    const auto skip = static_cast<std::size_t>(longest - 1);
    if (skip >= m || skip >= set.query_images.size() - m)
      throw std::invalid_argument("tune --same-queries: the longest sequence (" +
                                  std::to_string(longest) + ") leaves no query of a part of " +
                                  std::to_string(std::min(m, set.query_images.size() - m)) +
                                  " to score");
    set.skip_queries = skip;
  }
}

TrialResult run_trial(const std::vector<CalibrationSet>& sets, const Trial& trial,
                      const SystemConfig& base, const std::string& default_frontend,
                      const TuneObjective& objective) {
  if (sets.empty()) throw std::invalid_argument("tune: no calibration set");
  TrialResult r;
  if (sets.size() == 1) {
    r = run_trial(sets.front(), trial, base, default_frontend, nullptr);
  } else {
    std::vector<TrialResult> per_set;
    per_set.reserve(sets.size());
    for (const CalibrationSet& set : sets)
      per_set.push_back(run_trial(set, trial, base, default_frontend, nullptr, &common_grid()));
    r = pool_trial_results(std::move(per_set));
  }
  if (objective.map) add_map_scores(sets, trial, base, r);
  return r;
}

std::vector<TrialResult> run_trials(const std::vector<CalibrationSet>& sets,
                                    const std::vector<Trial>& trials, const SystemConfig& base,
                                    const std::string& default_frontend,
                                    const TuneObjective& objective) {
  if (sets.empty()) throw std::invalid_argument("tune: no calibration set");
  std::vector<TrialResult> pooled;
  if (sets.size() == 1) {
    pooled = run_trials(sets.front(), trials, base, default_frontend);
  } else {
    std::vector<std::vector<TrialResult>> by_set;
    by_set.reserve(sets.size());
    for (const CalibrationSet& set : sets)
      by_set.push_back(run_trials(set, trials, base, default_frontend, &common_grid()));
    pooled.reserve(trials.size());
    for (std::size_t k = 0; k < trials.size(); ++k) {
      std::vector<TrialResult> per_set;
      per_set.reserve(by_set.size());
      for (const std::vector<TrialResult>& results : by_set) per_set.push_back(results[k]);
      pooled.push_back(pool_trial_results(std::move(per_set)));
    }
  }
  if (objective.map)
    tbb::parallel_for(std::size_t{0}, trials.size(),
                      [&](std::size_t k) { add_map_scores(sets, trials[k], base, pooled[k]); });
  return pooled;
}

}  // namespace ratslam::tune
