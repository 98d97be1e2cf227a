// `ratslam tune --objective map`: a trial scored by the map it makes, not only by its view cells.
//
// RatSLAM's product is the experience map (issue 21): a setting whose view cells recognise a
// revisit is worth only what reaches the map, and the map's own keys (exp_anchor*,
// exp_delta_pc_threshold, [sequence] map_uniqueness_threshold*) do not change the view-level
// scores at all, so the view objective cannot choose them. With the map objective each trial,
// after its view-level sweep, is run as `ratslam eval`'s full run is (the whole RatSLAM system,
// visual odometry, pose cells, experience map) at the choose part's best-F1 uniqueness threshold,
// the threshold chosen.ini will carry, and scored per frame by eval's map-level rules
// (eval/map_localisation.hpp):
//   pairs         two runs: the references then the choose queries, the references then the
//                 report queries (each part a traversal after the references, as in
//                 calibration.hpp, so no report frame reaches a choose score);
//   one sequence  one run over every frame in order: frames 0 .. c-1 choose, c .. n-1 report
//                 (the run is causal: a choose frame's place reads earlier frames only).
// The pick (tune_report.hpp) then reads the choose part's map: the most frames on the map at the
// true place among the trials whose map precision reaches min_map_precision, else the highest
// map precision; the view-level rules break ties.
#pragma once

#include <cstddef>
#include <string>

#include "config/system_config.hpp"
#include "tune/calibration.hpp"

namespace ratslam::tune {

struct TuneObjective {
  bool map = false;  //!< false: the view cells' best F1 (the default); true: the map (above)
  //! Several calibration sets, the view objective: pick the trial whose largest shortfall on any
  //! one set (that set's best choose F1 over every trial, less the trial's) is the smallest,
  //! instead of the best F1 of the pooled counts, where the set with the most frames weighs most
  //! (`tune --pick worst-set`; tune_report.hpp). Not with `map`.
  bool worst_set = false;
  //! The map precision (localised / (localised + wrong)) a trial must reach on the choose part
  //! to compete on frames localised, in [0, 1].
  double min_map_precision = 0.95;
  //! Throws std::invalid_argument for a precision outside [0, 1] or NaN, or map with worst_set.
  void validate() const;
  //! The names `tune` takes and writes: "view" / "map", "pooled" / "worst-set".
  const char* objective_name() const { return map ? "map" : "view"; }
  const char* pick_name() const { return worst_set ? "worst-set" : "pooled"; }
};

//! From those names (--objective, --pick; Python objective=, pick=), validated. Throws
//! std::invalid_argument naming a bad name or value.
TuneObjective make_tune_objective(const std::string& objective, double min_map_precision,
                                  const std::string& pick);

//! Scores the trial `r` (its view-level sweep done, no error) on `set` with `config` (the trial's
//! configuration) at uniqueness threshold `threshold`: fills r.choose_map and r.report_map. A
//! run that fails on the data (a configuration the images do not fit) sets r.error; unreadable
//! images throw InputError.
void score_trial_map(const CalibrationSet& set, const SystemConfig& config, double threshold,
                     TrialResult& r);

}  // namespace ratslam::tune
