// Several calibration sets scored as one: a stretch of each condition the route will meet (a day
// pair and a night pair, a loop of the robot's own), so that tune's pick must be good on all of
// them. Each set is split and matched as it would be alone (calibration.hpp,
// sequence_calibration.hpp), every set on the same uniqueness grid (eval's default, 0:3:61), and
// a trial's score on a part is the sum of the sets' counts at each threshold: true and false
// matches and the frames with a true place, pooled, so a set weighs by its revisit frames. The
// pick reads the pooled choose parts only; the chosen threshold is one grid value for every set.
// With one set, the set's own scores (pairs: every distinct outcome's threshold) are used as
// before.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "tune/calibration.hpp"
#include "tune/map_calibration.hpp"

namespace ratslam::tune {

//! What a user names the sets by (the CLI's repeated options, the Python lists).
struct CalibrationInputs {
  std::vector<std::string> reference_folders, query_folders;  //!< pairs, by order
  std::vector<std::string> sequence_folders;  //!< one-sequence sets, after the pairs
  std::vector<std::string> ground_truths;     //!< one for all sets, or one per set
  std::vector<long long> tolerances;          //!< none (each set's default), one, or one per set
  //! none, one for all, or one per set: settings every trial gets on the set (parse_fixed_settings)
  std::vector<std::string> fixed;
  double split = 0.5;
  std::size_t min_gap = 10;
};

//! The sets, the pairs first, each split (a one-sequence set reads its ground truth now).
//! Throws std::invalid_argument naming a count that does not fit (folders not in pairs, no set,
//! ground truths or tolerances neither one nor one per set) or a split that leaves a part empty;
//! InputError for a folder without images.
std::vector<CalibrationSet> make_calibration_sets(const CalibrationInputs& in);

//! `tune --fixed`'s text, "frontend=gist sequence.length=10": space-separated setting=value
//! pairs (settings as the space names them). Throws std::invalid_argument naming a bad token, a
//! setting given twice, or an empty list.
std::vector<std::pair<std::string, std::string>> parse_fixed_settings(const std::string& text);

//! Throws SearchSpaceError naming the set when a set fixes a setting a trial varies, or when a
//! trial with a set's fixed settings is not a valid trial (enumerate_trials' checks).
void check_fixed_settings(const std::vector<CalibrationSet>& sets, const std::vector<Trial>& trials,
                          const SystemConfig& base, const std::string& default_frontend);

//! The sum of per-set results of one trial on the same grid (their per_set is the input); an
//! error of any set is the trial's, prefixed with the set's number. Throws std::invalid_argument
//! when the sets' grids differ.
TrialResult pool_trial_results(std::vector<TrialResult> per_set);

//! `tune --same-queries`: every pair set's skip_queries = the longest sequence of `trials` - 1
//! (CalibrationSet::skip_queries). Throws std::invalid_argument when a part would keep no query.
void score_same_queries(std::vector<CalibrationSet>& sets, const std::vector<Trial>& trials,
                        const SystemConfig& base);

//! Trial `trial` on every set (see above); `sets` must not be empty. With objective.map, then
//! each set's map at the pooled choose part's best-F1 threshold (map_calibration.hpp), summed.
TrialResult run_trial(const std::vector<CalibrationSet>& sets, const Trial& trial,
                      const SystemConfig& base, const std::string& default_frontend,
                      const TuneObjective& objective = {});

//! Every trial on every set, in parallel (TBB), results in trial order.
std::vector<TrialResult> run_trials(const std::vector<CalibrationSet>& sets,
                                    const std::vector<Trial>& trials, const SystemConfig& base,
                                    const std::string& default_frontend,
                                    const TuneObjective& objective = {});

}  // namespace ratslam::tune
