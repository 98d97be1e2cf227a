// `ratslam eval`: loop-closure precision/recall of front ends and configurations over a
// threshold sweep against ground truth (host/eval/evaluation.hpp).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "config/ini_config.hpp"
#include "eval/sequence_eval_frontend.hpp"
#include "eval/threshold_sweep.hpp"
#include "pipeline/evaluation.hpp"
#include "registry/frontend_registry.hpp"

namespace ratslam::cli {
namespace {

struct EvalArguments {
  eval::EvalOptions options;
  std::vector<std::string> config_files;
  std::vector<std::string> presets;
  std::string thresholds;
  bool no_crop = false;
  bool no_runs = false;
  long long min_gap = 10;
};

//! Drops the image crop and the visual-odometry regions (full image), for datasets whose image
//! size differs from the one a config's pixel regions were written for. True if anything changed.
bool remove_crop(SystemConfig& c) {
  const ViewTemplateParams v = c.view;
  const VisualOdometryParams vo = c.visual_odometry;
  c.view.image_crop_x_min = 0;
  c.view.image_crop_x_max = -1;
  c.view.image_crop_y_min = 0;
  c.view.image_crop_y_max = -1;
  const VisualOdometryParams full;
  c.visual_odometry.vtrans_image_x_min = full.vtrans_image_x_min;
  c.visual_odometry.vtrans_image_x_max = full.vtrans_image_x_max;
  c.visual_odometry.vtrans_image_y_min = full.vtrans_image_y_min;
  c.visual_odometry.vtrans_image_y_max = full.vtrans_image_y_max;
  c.visual_odometry.vrot_image_x_min = full.vrot_image_x_min;
  c.visual_odometry.vrot_image_x_max = full.vrot_image_x_max;
  c.visual_odometry.vrot_image_y_min = full.vrot_image_y_min;
  c.visual_odometry.vrot_image_y_max = full.vrot_image_y_max;
  return v.image_crop_x_min != 0 || v.image_crop_x_max != -1 || v.image_crop_y_min != 0 ||
         v.image_crop_y_max != -1 || vo.vtrans_image_x_min != full.vtrans_image_x_min ||
         vo.vtrans_image_x_max != full.vtrans_image_x_max ||
         vo.vtrans_image_y_min != full.vtrans_image_y_min ||
         vo.vtrans_image_y_max != full.vtrans_image_y_max ||
         vo.vrot_image_x_min != full.vrot_image_x_min ||
         vo.vrot_image_x_max != full.vrot_image_x_max ||
         vo.vrot_image_y_min != full.vrot_image_y_min ||
         vo.vrot_image_y_max != full.vrot_image_y_max;
}

void execute(EvalArguments& args) {
  eval::EvalOptions& o = args.options;
  o.configs.clear();
  for (const std::string& f : args.config_files)
    o.configs.push_back({std::filesystem::path(f).stem().string(), load_ini_config(f)});
  for (const std::string& p : args.presets) o.configs.push_back({p, preset_config(p)});
  if (o.configs.empty()) {
    spdlog::info("no --config or --preset given: using the 'stlucia' preset");
    o.configs.push_back({"stlucia", preset_config("stlucia")});
  }
  if (args.no_crop)
    for (eval::EvalConfiguration& c : o.configs)
      if (remove_crop(c.config)) c.label += "_nocrop";
  if (!args.thresholds.empty()) o.thresholds = eval::parse_thresholds(args.thresholds);
  o.full_runs = !args.no_runs;
  o.min_gap = static_cast<std::size_t>(args.min_gap);
  const eval::EvalResult r = eval::run_evaluation(o);
  spdlog::info("{} configuration(s), {} thresholds, {:.1f} s; outputs in {}", r.configs.size(),
               r.configs.empty() ? 0 : r.configs[0].curve.size(), r.seconds, o.out_dir);
  // One table on stdout, side by side; the name column as wide as the longest name.
  int width = 32;
  for (const eval::EvalConfigResult& c : r.configs)
    width = std::max(width, static_cast<int>(c.name.size()));
  std::printf("%-*s %8s %8s %8s %8s %8s %8s %10s\n", width, "name", "best_f1", "P@bestF1",
              "R@bestF1", "R@P100", "AUC", "thresh", "view_cells");
  for (const eval::EvalConfigResult& c : r.configs)
    std::printf("%-*s %8.3f %8.3f %8.3f %8.3f %8.3f %8.4f %10zu\n", width, c.name.c_str(),
                c.summary.best_f1, c.summary.precision_at_best_f1, c.summary.recall_at_best_f1,
                c.summary.recall_at_100_precision, c.summary.auc, c.summary.threshold_at_best_f1,
                c.summary.view_cells);
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto args = std::make_shared<EvalArguments>();
  eval::EvalOptions& o = args->options;
  CLI::App* cmd = app.add_subcommand(
      "eval", "Loop-closure precision/recall over a threshold sweep against ground truth");
  cmd->add_option("--images", o.image_folders,
                  "image folder (repeat: traversals in order, one stream; natural name order)")
      ->required();
  cmd->add_option("--ground-truth", o.ground_truth,
                  "ground truth: correspondence CSV (index,<folder>,...), pair CSV "
                  "(query_image,matching_image) or N x N matrix image")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--tolerance", o.tolerance,
                  "places (frames) either side that still count as the true place "
                  "(default 3 for traversals, 0 for a single sequence)")
      ->check(CLI::Range(0LL, 100000LL));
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
             "none)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--config", args->config_files,
                  "OpenRatSLAM INI config (repeat: configurations side by side)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--preset", args->presets,
                  "built-in parameter set (repeat): stlucia, irat, oxford, demo, gardens_point");
  cmd->add_flag("--no-crop", args->no_crop,
                "drop every config's image crop and odometry regions (use the full image); "
                "adds _nocrop to the names of the configs it changes");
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
  cmd->add_option("--out", o.out_dir, "output folder")->required();
  cmd->add_flag("--no-runs", args->no_runs,
                "skip the full RatSLAM run at each best threshold (no experience maps)");
  cmd->callback([args] { execute(*args); });
}

}  // namespace ratslam::cli
