// `ratslam eval`: loop-closure precision/recall of front ends and configurations over a
// threshold sweep against ground truth (host/eval/evaluation.hpp).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/backend_option.hpp"
#include "cli/commands.hpp"
#include "cli/config_options.hpp"
#include "cli/output_option.hpp"
#include "cli/recall_at_columns.hpp"
#include "config/ini_config.hpp"
#include "eval/sequence_eval_frontend.hpp"
#include "eval/threshold_sweep.hpp"
#include "pipeline/evaluation.hpp"
#include "pipeline/tuc_threshold_sweep.hpp"
#include "registry/frontend_registry.hpp"

namespace ratslam::cli {
namespace {

struct EvalArguments {
  eval::EvalOptions options;
  ConfigChoice config;
  BackendChoice backend;
  std::string thresholds;
  bool no_runs = false;
  bool no_progress = false;
  long long min_gap = 10;
  std::string map_solver;  //!< --map-solver (empty: each config's map_solver)
  TucSweepOptions tuc;     //!< --tuc: a loop-threshold sweep of a TUC run instead
  std::string loop_thresholds = "0.5,0.6,0.7,0.8,0.9,1";
  std::string recall_at = eval::kDefaultRecallAt;
};

//! `eval --tuc`: one run per loop threshold with one configuration, the ATE table on stdout.
void execute_tuc(EvalArguments& args) {
  if (args.config.files.size() + args.config.presets.size() > 1)
    throw std::invalid_argument(
        "--tuc sweeps one configuration: give at most one --config or --preset");
  SystemConfig config = args.config.resolve_one("tuc").config;
  if (!args.map_solver.empty()) config.experience_map.map_solver = args.map_solver;
  config.validate();
  args.tuc.thresholds = eval::parse_thresholds(args.loop_thresholds);
  args.tuc.out_dir = args.options.out_dir;
  const std::vector<TucSweepRow> rows = run_tuc_threshold_sweep(config, args.tuc);
  std::printf("%10s %12s %12s %12s %8s\n", "threshold", "ate_map_m", "ate_online_m", "ate_dr_m",
              "loops");
  for (const TucSweepRow& r : rows)
    std::printf("%10.3f %12.3f %12.3f %12.3f %8zu\n", r.threshold, r.ate_rmse_m,
                r.ate_rmse_online_m, r.ate_rmse_dead_reckoning_m, r.loop_closures);
}

void execute(EvalArguments& args) {
  if (!args.tuc.tuc.empty()) return execute_tuc(args);
  if (args.options.image_folders.empty() || args.options.ground_truth.empty())
    throw std::invalid_argument("eval needs --images and --ground-truth (or --tuc)");
  eval::EvalOptions& o = args.options;
  o.configs.clear();
  for (LabelledConfig& c : args.config.resolve_all("general")) {
    // eval's sequences are what --sequence L turns on (one L for every configuration); a
    // configuration's own [sequence] length (a tuned chosen.ini) is not used without it.
    if (o.sequence_length == 0 && c.config.sequence.length > 0)
      spdlog::warn(
          "{} has [sequence] length = {}, but eval matches sequences only with --sequence L: "
          "evaluating the front end alone (add --sequence {} for its sequences)",
          c.label, c.config.sequence.length, c.config.sequence.length);
    o.configs.push_back({c.label, std::move(c.config)});
  }
  if (!args.map_solver.empty())
    for (eval::EvalConfiguration& c : o.configs) {
      c.config.experience_map.map_solver = args.map_solver;
      c.config.validate();
    }
  RunOptions run;
  args.backend.apply(run);
  o.backend = run.backend;
  o.backend_options = run.backend_options;
  o.progress = !args.no_progress;
  if (!args.thresholds.empty()) o.thresholds = eval::parse_thresholds(args.thresholds);
  o.full_runs = !args.no_runs;
  o.min_gap = static_cast<std::size_t>(args.min_gap);
  o.recall_at = eval::parse_recall_at(args.recall_at);
  const eval::EvalResult r = eval::run_evaluation(o);
  spdlog::info("{} configuration(s), {} thresholds, {:.1f} s; outputs in {}", r.configs.size(),
               r.configs.empty() ? 0 : r.configs[0].curve.size(), r.seconds, o.out_dir);
  // One table on stdout, side by side; the name column as wide as the longest name.
  int width = 32;
  for (const eval::EvalConfigResult& c : r.configs)
    width = std::max(width, static_cast<int>(c.name.size()));
  // The map columns (full runs only): fractions of the frames with a true place on the map at
  // the true place, at a wrong place, on a new experience, and the map precision.
  std::printf("%-*s %8s %8s %8s %8s %8s %8s %10s", width, "name", "best_f1", "P@bestF1", "R@bestF1",
              "R@P100", "AUC", "thresh", "view_cells");
  for (std::size_t n : o.recall_at) std::printf(" %7s", ("R@" + std::to_string(n)).c_str());
  std::printf(" %8s %8s %8s %8s\n", "map_loc", "map_wrng", "map_new", "map_P");
  for (const eval::EvalConfigResult& c : r.configs) {
    std::printf("%-*s %8.3f %8.3f %8.3f %8.3f %8.3f %8.4f %10zu", width, c.name.c_str(),
                c.summary.best_f1, c.summary.precision_at_best_f1, c.summary.recall_at_best_f1,
                c.summary.recall_at_100_precision, c.summary.auc, c.summary.threshold_at_best_f1,
                c.summary.view_cells);
    print_recall_at_n(c.recall_at_n, o.recall_at.size());
    if (const auto& m = c.map_localisation)
      std::printf(" %8.3f %8.3f %8.3f %8.3f\n", m->localised_fraction(), m->wrong_fraction(),
                  m->new_fraction(), m->precision());
    else
      std::printf(" %8s %8s %8s %8s\n", "-", "-", "-", "-");
  }
}

}  // namespace

// long: one table of options, read top to bottom.
void add_eval_command(CLI::App& app) {
  auto args = std::make_shared<EvalArguments>();
  eval::EvalOptions& o = args->options;
  CLI::App* cmd = app.add_subcommand(
      "eval", "Loop-closure precision/recall over a threshold sweep against ground truth");
  auto* images =
      cmd->add_option("--images", o.image_folders,
                      "image folder (repeat: traversals in order, one stream; natural name order)");
  auto* ground_truth =
      cmd->add_option("--ground-truth", o.ground_truth,
                      "ground truth: correspondence CSV (index,<folder>,...), pair CSV "
                      "(query_image,matching_image), N x N matrix image, per-query list CSV "
                      "(query_index,query_file,ref_indices; with --images REF --images QUERY) "
                      "or a folder with database/ and queries/ (UTM in the file names)")
          ->check(CLI::ExistingPath);
  auto* tuc = cmd->add_option("--tuc", args->tuc.tuc,
                              "instead of images: sweep --loop-thresholds over this TUC input "
                              "(one run each; summary.json holds the ATE per threshold)")
                  ->check(CLI::ExistingFile)
                  ->excludes(images)
                  ->excludes(ground_truth);
  cmd->add_option("--trajectory-gt", args->tuc.trajectory_gt,
                  "with --tuc: metric ground truth (TUC point2 lines or time,x,y[,th] CSV)")
      ->check(CLI::ExistingFile)
      ->needs(tuc);
  cmd->add_option("--loop-thresholds", args->loop_thresholds,
                  "with --tuc: loop-candidate thresholds a:b:n or t1,t2,...")
      ->needs(tuc)
      ->capture_default_str();
  cmd->add_option("--view-period", args->tuc.view_period_s,
                  "with --tuc: seconds a frame without a loop match keeps the previous view cell")
      ->check(CLI::NonNegativeNumber)
      ->needs(tuc)
      ->capture_default_str();
  cmd->add_option("--tolerance", o.tolerance,
                  "places (frames) either side that still count as the true place "
                  "(default 3 for traversals, 0 for a single sequence)")
      ->check(CLI::Range(0LL, 100000LL));
  cmd->add_option("--positive-radius", o.positive_radius,
                  "UTM ground truth: metres within which a database image is a true place")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--min-gap", args->min_gap,
                  "single sequence: matches onto frames closer than this do not count")
      ->check(CLI::Range(1LL, 1000000LL))
      ->capture_default_str();
  cmd->add_option(
         "--frontend", o.frontends,
         "front end(s), comma separated (available: " +
             join_front_end_names(eval::eval_frontend_names()) +
             "; gist sweeps "
             "the GSOM novelty threshold; semantic uses the offline detectors, semantic_nolabels "
             "none; with --sequence, A+B such as raw+gist fuses the sequence descriptors)")
      ->delimiter(',')
      ->capture_default_str();
  add_config_options(cmd, args->config, ConfigCount::kMany, "default general");
  add_backend_option(cmd, args->backend);
  cmd->add_flag("--no-progress", args->no_progress, "do not draw the progress line");
  cmd->add_option("--perturb", o.perturb,
                  "perturbation, e.g. noise:sigma=0.05,seed=3 | blur:length=9,angle=30 | "
                  "brightness:offset=10 | gamma:g=1.5 (chain with +)");
  cmd->add_option("--perturb-from", o.perturb_from_segment,
                  "perturb only this traversal (0-based --images index) and later ones")
      ->capture_default_str();
  cmd->add_option("--sequence", o.sequence_length,
                  "sequence view cells of this length over each front end (raw, hsi, ft, "
                  "gist); the sweep is then over [sequence] uniqueness_threshold")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--thresholds", args->thresholds,
                  std::string("match thresholds a:b:n or t1,t2,... (default ") +
                      eval::kDefaultThresholds + "; with --sequence " +
                      eval::kDefaultSequenceThresholds + ")");
  add_output_options(cmd, o.out_dir, o.overwrite);
  cmd->add_option("--map-solver", args->map_solver,
                  "experience map back end of the full runs: relax or ceres (overrides every "
                  "config's [ratslam] map_solver)");
  cmd->add_option("--recall-at", args->recall_at,
                  "the N of Recall@N, comma separated (each query's N best-ranked earlier "
                  "frames; docs/results.md defines the ranking)")
      ->capture_default_str();
  cmd->add_flag("--no-runs", args->no_runs,
                "skip the full RatSLAM run at each best threshold (no experience maps)");
  cmd->callback([args] { execute(*args); });
}

}  // namespace ratslam::cli
