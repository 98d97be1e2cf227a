// TuneSpec: everything a trial needs (the calibration set, the base configuration, the search
// space), as one JSON document, so a trial runs anywhere from it alone: `ratslam tune
// --trials-out` writes it, `--run-trial K` and the Python module's Dask path read it. Trial
// results go through JSON the same way (`--run-trial` writes one, `--merge` reads them).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/system_config.hpp"
#include "tune/calibration.hpp"
#include "tune/calibration_sets.hpp"
#include "tune/search_space.hpp"

namespace ratslam::tune {

struct TuneSpec {
  //! One or more (calibration_sets.hpp: several are scored as one).
  std::vector<CalibrationSet> sets;
  SearchSpace space;
  SystemConfig base;
  std::string base_label = "gardens_point";  //!< where `base` came from (preset or file)
  std::string default_frontend = "raw";      //!< without a `frontend` axis
  TuneObjective objective;                   //!< what the pick reads (map_calibration.hpp)
};

//! The sequence length of a base configuration without one (`ratslam match`'s default).
inline constexpr int kDefaultTuneSequenceLength = 10;
//! `base` as tune takes it: [sequence] length kDefaultTuneSequenceLength when it has none (a
//! preset such as gardens_point), so that every trial matches sequences.
SystemConfig tune_base_config(SystemConfig base);

//! The spec's trials, checked (enumerate_trials, then each set's fixed settings:
//! check_fixed_settings); with same_queries, every pair set then scores the same queries
//! (score_same_queries). What the CLI and the Python module do once the spec has its sets, base
//! and space. Throws SearchSpaceError, or std::invalid_argument for same_queries on too short a
//! set.
std::vector<Trial> prepare_tune_trials(TuneSpec& spec, bool same_queries);

//! The spec and its trial list (index and settings of each; informative: the space decides).
nlohmann::json spec_json(const TuneSpec& spec);
//! Reads spec_json's document back; throws SearchSpaceError naming what is missing or wrong.
TuneSpec spec_from_json(const nlohmann::json& j);

nlohmann::json trial_result_json(const TrialResult& r);
//! Throws SearchSpaceError naming a missing field.
TrialResult trial_result_from_json(const nlohmann::json& j);

}  // namespace ratslam::tune
