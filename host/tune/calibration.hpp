// The calibration set of `ratslam tune` and one trial's scores on it.
//
// A calibration set is a reference traversal and a query traversal with ground truth (the
// `ratslam match` inputs), or one sequence that revisits itself (sequence_calibration.hpp: the
// `ratslam eval` inputs of one folder; what follows here is the pair form). Its queries are split
// in two at `split` (a fraction of the query count): the first part (queries 0 .. m-1) chooses, the
// second (m .. n-1) reports. Each part is matched as a traversal of its own against all the
// references, so nothing of the report part (not even as the earlier frames of a sequence, nor in
// the contrast enhancement, which runs along the references) reaches a score of the choose part.
// The scores are `ratslam match`'s: the batch sequence matcher and its uniqueness sweep against the
// ground truth.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "config/system_config.hpp"
#include "eval/loop_closure_metrics.hpp"
#include "eval/map_localisation.hpp"
#include "sequence_matching/frame_descriptor.hpp"
#include "tune/search_space.hpp"

namespace ratslam::tune {

struct CalibrationSet {
  std::vector<std::string> reference_images;  //!< full paths, in order; empty: one sequence
  std::vector<std::string> query_images;      //!< full paths, in order (one sequence: its frames)
  //! Pairs: correspondence CSV (match --ground-truth). One sequence: a pair list CSV or a matrix
  //! image, as `eval --ground-truth` reads them for one folder.
  std::string ground_truth;
  long long tolerance = -1;  //!< places either side; < 0: 3 for pairs, 0 for one sequence
  double split = 0.5;        //!< fraction of the queries (from the first) that chooses, in (0, 1)
  //! One sequence: frame q may close a loop onto frames at least min_gap earlier (eval's
  //! --min-gap).
  std::size_t min_gap = 10;
  //! One sequence: frames 0 .. choose_frames-1 choose (split_one_sequence sets it).
  std::size_t choose_frames = 0;
  //! Pairs: the first skip_queries queries of each part are matched (the sequences' history) but
  //! not scored. `tune --same-queries` sets it to the space's longest L - 1, so that every trial
  //! is scored on the same queries, the ones each can decide: the L - 1 queries a part starts
  //! without a decision are the calibration stretch's shortness, not a property of the setting
  //! (a route of thousands of frames loses the same L - 1 once).
  std::size_t skip_queries = 0;
  //! Settings every trial gets on this set (`tune --fixed`), after its own: what a route decides
  //! for itself rather than a preset (its front end, its sequence length), in the trials' form
  //! (`frontend` or `section.key`, then the value). None may be a setting the space varies
  //! (check_fixed_settings).
  std::vector<std::pair<std::string, std::string>> fixed;

  bool one_sequence() const { return reference_images.empty(); }
  //! m: the queries 0 .. m-1 choose (one sequence: the frames). Throws std::invalid_argument for
  //! a split that leaves a part empty.
  std::size_t choose_queries() const;
};

//! One part's map-level counts (tune --objective map: map_calibration.hpp), by eval's rules.
using MapCounts = eval::MapCounts;

//! One part's scores: the exact uniqueness sweep's curve and its summary.
struct PartScores {
  std::vector<eval::PrPoint> curve;
  eval::PrSummary summary;
  std::size_t queries = 0;
  eval::PrPoint at_fixed_threshold;  //!< score_part's fixed_threshold, when given
};

struct TrialResult {
  std::size_t index = 0;
  std::string label;     //!< Trial::label()
  std::string frontend;  //!< the trial's front end
  std::string error;     //!< not empty: the trial failed (why); no scores
  PartScores choose;     //!< the choosing part: what the pick reads
  PartScores report;     //!< the report part (its own best F1 is an oracle figure)
  //! The report part at the choose part's best-F1 threshold: the honest figure.
  eval::PrPoint report_at_chosen_threshold;
  double seconds = 0.0;
  //! tune --objective map: each part's map at the choose part's best-F1 threshold (empty
  //! otherwise, or when the trial failed).
  std::optional<MapCounts> choose_map, report_map;
  //! Several calibration sets (calibration_sets.hpp): each set's own scores, in the spec's order;
  //! the fields above are their sum. Empty for one set.
  std::vector<TrialResult> per_set;
};

//! Every frame's descriptor of one front end with one configuration, shared by the trials that
//! differ only in [sequence] settings.
struct EncodedSet {
  sequence_matching::DescriptorLayout layout;
  std::vector<sequence_matching::FrameDescriptor> references, queries;
};

//! Encodings by key (front end and every non-[sequence] setting); thread-safe.
class EncodingCache {
 public:
  //! The encoding of `set` for `frontend` with `config`, encoded now (images in parallel) unless
  //! already there. Throws std::invalid_argument naming an image that cannot be read or encoded.
  std::shared_ptr<const EncodedSet> get(const CalibrationSet& set, const std::string& frontend,
                                        const SystemConfig& config);

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<std::once_flag>> once_;
  std::map<std::string, std::shared_ptr<const EncodedSet>> done_;
};

//! The key an encoding is shared under.
std::string encoding_key(const std::string& frontend, const SystemConfig& config);

//! A trial before it is scored: its result's index, label and front end, and its configuration
//! (Trial::config: `base` with the trial's settings, exclude_recent raised to L where needed).
struct TrialSetup {
  TrialResult result;
  SystemConfig config;
};
//! `trial` as it runs on `set`: its settings, then the set's fixed ones.
Trial trial_on(const Trial& trial, const CalibrationSet& set);
//! The setup of trial_on(trial, set); the result's label is the trial's own (without the set's
//! fixed settings), so the pooled trials of several sets keep one label.
TrialSetup set_up_trial(const Trial& trial, const CalibrationSet& set, const SystemConfig& base,
                        const std::string& default_frontend);

//! Runs trial `trial` (front end default `default_frontend`) on `set`: its configuration is
//! `base` with the trial's settings (Trial::config, which raises exclude_recent to L). A
//! trial whose settings do not fit the data (a sequence longer than a part, an enhancement window
//! wider than the references) comes back with `error` set, not thrown; bad input files throw.
//! `cache` may be null (encode for this trial alone). `thresholds` (may be null): the sweep's
//! uniqueness thresholds for a pair set (default: every distinct outcome's); a one-sequence set
//! always sweeps eval's default grid.
TrialResult run_trial(const CalibrationSet& set, const Trial& trial, const SystemConfig& base,
                      const std::string& default_frontend, EncodingCache* cache,
                      const std::vector<double>* thresholds = nullptr);

//! Matches queries first_query .. first_query + queries - 1 alone (a traversal of their own)
//! against every reference and sweeps them against their ground truth at `thresholds` (null:
//! every distinct outcome's); fixed_threshold (may be null): also the point at that threshold.
PartScores score_part(const EncodedSet& encoded, std::size_t first_query, std::size_t queries,
                      const SystemConfig& config, const CalibrationSet& set,
                      const double* fixed_threshold = nullptr,
                      const std::vector<double>* thresholds = nullptr);

//! Every trial, in parallel on all cores (TBB), sharing encodings; results in trial order.
//! `thresholds`: as run_trial's.
std::vector<TrialResult> run_trials(const CalibrationSet& set, const std::vector<Trial>& trials,
                                    const SystemConfig& base, const std::string& default_frontend,
                                    const std::vector<double>* thresholds = nullptr);

}  // namespace ratslam::tune
