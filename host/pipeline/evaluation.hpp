// `ratslam eval`: loop-closure precision and recall of one or more front ends and
// configurations over a threshold sweep, against ground truth, on (optionally perturbed) frames.
//
// Per configuration (front end x config), each threshold t replays the view cells' decisions from
// an empty template store, exactly what a run with vt_match_threshold = t decides (templates made
// depend on t); the curve is scored with loop_closure_metrics. Then one full RatSLAM run at the
// best-F1 threshold writes its outputs (experience map, frames.csv, plots) for the report.
//
// Outputs in out_dir:
//   summary.json        {"configs": [{"name", "best_f1", "precision_at_best_f1",
//                        "recall_at_best_f1", "recall_at_100_precision", "auc", "view_cells",
//                        "curve": [{"threshold", "precision", "recall", "f1"}...],
//                        "recall_at_n": [{"n", "recall", "hits", "queries"}...], ...}...], ...}
//   pr_NAME.csv threshold,precision,recall,f1,true_matches,false_matches,positives,view_cells
//   recall_at_n_NAME.csv n,recall,hits,queries (eval/recall_at_n.hpp; front ends that rank)
//   frames_NAME.csv     per frame at the best-F1 threshold: frame,segment,image,template_id,
//                       template_new,match_error,reference_frame,outcome,has_true_place
//   runs/NAME/          the full run at the best-F1 threshold (`ratslam run` outputs)
//   map_frames_NAME.csv the full run per frame: frame,segment,experience_id,maker_frame,placement
//                       (eval/map_localisation.hpp: localised, wrong, new; - without a true place)
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "config/system_config.hpp"
#include "eval/eval_frames.hpp"
#include "eval/eval_frontend.hpp"
#include "eval/ground_truth.hpp"
#include "eval/loop_closure_metrics.hpp"
#include "eval/map_localisation.hpp"
#include "eval/recall_at_n.hpp"
#include "pipeline/sequence_runner.hpp"
#include "ratslam/engine/backend.hpp"

namespace ratslam::eval {

struct EvalConfiguration {
  std::string label;  //!< e.g. the preset name or the config file's stem
  SystemConfig config;
};

//! The default sweep of the raw front end: 60 thresholds from 0.005 to 0.3 (mean |diff|).
inline constexpr const char* kDefaultThresholds = "0.005:0.3:60";

struct EvalOptions {
  std::vector<std::string> image_folders;
  std::string ground_truth;
  long long tolerance = -1;  //!< < 0: 3 for traversals, 0 for a single sequence
  std::size_t min_gap = 10;  //!< single sequence: matches closer than this many frames not counted
  //! UTM ground truth (a database/ + queries/ folder): metres within which a reference is true.
  double positive_radius = kDefaultPositiveRadius;
  std::vector<std::string> frontends{"raw"};
  std::vector<EvalConfiguration> configs;
  std::string perturb;                   //!< perturbation spec (empty: none)
  std::size_t perturb_from_segment = 0;  //!< perturb frames of this traversal and later ones
  std::vector<double> thresholds;        //!< empty: kDefaultThresholds (kDefaultSequenceThresholds)
  //! > 0: sequence view cells of this length over each front end (`--sequence L`); the sweep is
  //! then over the uniqueness threshold, the front end keeping its configured threshold.
  int sequence_length = 0;
  std::string out_dir;
  bool full_runs = true;   //!< run RatSLAM at each best-F1 threshold into out_dir/runs/NAME
  bool overwrite = false;  //!< replace an earlier evaluation's outputs in out_dir
  //! Where the full runs' template scans and pose-cell steps run (--backend, --device); every
  //! backend gives the same results. The sweep's replays run on the CPU.
  engine::BackendKind backend = engine::BackendKind::kCpu;
  engine::BackendOptions backend_options;
  bool progress = true;  //!< progress line on stderr while the frames are encoded
  //! The N of Recall@N (--recall-at; parse_recall_at's rules), ascending.
  std::vector<std::size_t> recall_at{1, 5, 10, 20};
};

struct EvalConfigResult {
  std::string name;  //!< frontend_label, unique; names pr_NAME.csv
  std::string frontend;
  std::string config;
  int sequence_length = 0;  //!< 0: the front end alone; else sequences of this length
  double configured_threshold = 0.0;
  std::vector<PrPoint> curve;
  PrSummary summary;
  std::string run_dir;    //!< full run outputs relative to out_dir ("" when not run)
  std::string run_error;  //!< why the full run failed ("" when it did not)
  //! The full run's experience-level loop closures (eval/experience_loop_closures.hpp), judged
  //! with the view cells' ground truth; empty when there was no full run.
  std::optional<MatchCounts> experience_loops;
  //! The full run's map-level scores (eval/map_localisation.hpp): which experience each frame
  //! with a true place sits on; empty when there was no full run.
  std::optional<MapLocalisationScores> map_localisation;
  //! Why the best point says little (eval/result_warnings.hpp); empty when it stands.
  std::vector<std::string> warnings;
  //! Recall@N for each EvalOptions::recall_at (eval/recall_at_n.hpp); empty when the front end
  //! does not rank earlier frames (EvalFrontEnd::ranks).
  std::vector<RecallAtN> recall_at_n;
};

struct ImageQualitySummary {
  double entropy = 0.0;             //!< mean over frames, bits
  double mean = 0.0;                //!< mean over frames of the pixel mean
  double variance = 0.0;            //!< mean over frames of the pixel variance
  double cosine_to_original = 1.0;  //!< mean cosine similarity perturbed vs original
};

struct EvalResult {
  std::size_t frames = 0;
  std::size_t positives = 0;
  std::string ground_truth_kind;  //!< "traversals" or "sequence"
  long long tolerance = 0;
  std::size_t min_gap = 0;
  std::string perturbation;  //!< resolved spec
  ImageQualitySummary image_quality;
  std::vector<EvalConfigResult> configs;
  double seconds = 0.0;
};

//! Runs the evaluation and writes every output (atomically). Throws GroundTruthError,
//! InputError, ConfigError, PerturbationError or std::invalid_argument naming the problem.
EvalResult run_evaluation(const EvalOptions& options);

//! The whole system over `frames` (perturbed from perturb_from_segment on) with `fe`'s view cells
//! at threshold `t`: `[sequence] uniqueness_threshold` when `sequences`, else vt_match_threshold.
//! Eval's full run at the best threshold, and tune's map runs; `run` names the output folder and
//! the backend (keep_results and make_view_cells are set here). Throws as run_sequence does.
RunSummary run_full_system(SystemConfig config, const EvalFrontEnd& fe, double t, bool sequences,
                           const std::vector<EvalFrame>& frames, RunOptions run,
                           const Perturbation& perturbation = Perturbation(),
                           std::size_t perturb_from_segment = 0);

//! Writes pr_NAME.csv (header threshold,precision,recall,f1,true_matches,false_matches,
//! positives,view_cells; one row per point) atomically; `ratslam match` writes the same file.
void write_pr_csv(const std::vector<PrPoint>& curve, const std::string& path);

//! Writes recall_at_n_NAME.csv (header n,recall,hits,queries; one row per N) atomically;
//! `ratslam match` writes the same file.
void write_recall_at_n_csv(const std::vector<RecallAtN>& recall, const std::string& path);

//! summary.json's document.
nlohmann::json eval_summary_json(const EvalResult& result);

}  // namespace ratslam::eval
