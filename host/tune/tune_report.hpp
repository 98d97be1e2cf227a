// The pick of `ratslam tune` and what it writes: the chosen INI, the table of every trial, the
// chosen trial's curves on both parts, a Markdown report and summary.json.
//
// The pick reads the choose part only: the trial with the highest best F1 there; among equal
// ones the one whose best F1 holds at the most thresholds of its sweep (best_f1_plateau: the
// setting least sensitive to its threshold), then the lower trial index. With the map objective
// (map_calibration.hpp) the choose part's map ranks first: at or above the map precision asked,
// the most frames on the map at the true place; below it, the highest map precision; the view
// rules then break ties. With the worst-set pick (several sets) the smallest largest shortfall
// from any set's best (worst_set_shortfalls) ranks first, then the rules above. Its uniqueness
// threshold at that best F1 becomes the chosen INI's `[sequence] uniqueness_threshold`. The
// report part is reported, never read by the pick.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "tune/tune_spec.hpp"

namespace ratslam::tune {

//! The index into `results` of the chosen trial. Throws SearchSpaceError when every trial failed
//! (or, with the map objective, when a trial has no map scores).
std::size_t pick_trial(const std::vector<TrialResult>& results,
                       const TuneObjective& objective = {});
//! The worst-set pick's figure of each trial (NaN for a failed one): the largest, over the
//! calibration sets, of the set's best choose F1 among the trials that ran less the trial's own
//! choose F1 on that set. 0: the trial is the best on every set.
std::vector<double> worst_set_shortfalls(const std::vector<TrialResult>& results);
//! The thresholds of the trial's choose sweep at which its F1 equals its best F1.
std::size_t best_f1_plateau(const TrialResult& r);
//! The trials (indices into `results`) whose choose best F1 equals the chosen one's (the map
//! objective: whose choose map ranks the same), the chosen first: more than one means the choose
//! part cannot tell them apart (the pick is the tie-break).
std::vector<std::size_t> tied_trials(const std::vector<TrialResult>& results, std::size_t chosen,
                                     const TuneObjective& objective = {});

//! The chosen configuration: `spec.base` with the trial's settings and the threshold.
SystemConfig chosen_config(const TuneSpec& spec, const TrialResult& chosen);

//! Files written into `out` (an existing folder): chosen.ini, trials.csv, pr_choose.csv,
//! pr_report.csv, report.md, summary.json.
std::vector<std::string> tune_output_files();
//! Writes them, each atomically; `seconds`: the tuning's wall time.
void write_tune_outputs(const std::string& out, const TuneSpec& spec,
                        const std::vector<TrialResult>& results, std::size_t chosen,
                        double seconds);

}  // namespace ratslam::tune
