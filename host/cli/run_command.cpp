// `ratslam run`: the system on a user's sequence (image folders, a video or an image list).
#include <spdlog/spdlog.h>

#include <memory>
#include <string>
#include <vector>

#include "cli/backend_option.hpp"
#include "cli/commands.hpp"
#include "cli/semantic_run_options.hpp"
#include "frontends/gsom_view_cells.hpp"
#include "frontends/preprocessed_view_cells.hpp"
#include "io/ini_config.hpp"
#include "pipeline/sequence_runner.hpp"

namespace ratslam::cli {
namespace {

struct RunArguments {
  BackendChoice backend;
  std::string config_file;
  std::string preset;
  SequenceInput input;
  std::string out_dir;
  bool no_progress = false;
  bool no_plots = false;
  bool openratslam_export = false;
  double openratslam_map_period_s = 30.0;
  std::string frontend = "raw";
  frontends::SemanticRunOptions semantic;
};

void execute(const RunArguments& args) {
  SystemConfig config;
  if (!args.config_file.empty()) {
    config = load_ini_config(args.config_file);
  } else {
    const std::string preset = args.preset.empty() ? "stlucia" : args.preset;
    if (args.preset.empty())
      spdlog::info("no --config or --preset given: using the '{}' preset", preset);
    config = preset_config(preset);
  }
  RunOptions options;
  options.out_dir = args.out_dir;
  options.progress = !args.no_progress;
  options.plots = !args.no_plots;
  options.openratslam_export = args.openratslam_export;
  options.openratslam_map_period_s = args.openratslam_map_period_s;
  args.backend.apply(options);
  if (args.frontend == "gist") {
    // The GSOM weights live in the run's backend (--backend), like the SAD templates.
    const engine::BackendKind kind = options.backend;
    const engine::BackendOptions backend_options = options.backend_options;
    options.make_view_cells = [kind,
                               backend_options](const SystemConfig&) -> std::unique_ptr<ViewCells> {
      return std::make_unique<frontends::GsomViewCells>(
          frontends::GsomParams{},
          std::shared_ptr<engine::ComputeBackend>(engine::create_backend(kind, backend_options)));
    };
  } else if (args.frontend == "semantic") {
    options.make_view_cells = frontends::semantic_view_cells_factory(args.semantic, options);
  } else if (args.frontend != "raw") {
    const std::string name = args.frontend;
    options.make_view_cells = [name](const SystemConfig& c) -> std::unique_ptr<ViewCells> {
      return std::make_unique<frontends::PreprocessedViewCells>(frontends::make_preprocessor(name),
                                                                c.view);
    };
  }
  const RunSummary s = run_sequence(config, args.input, options);
  spdlog::info(
      "{} frames, {} templates ({} frames recognised), {} experiences, {} links, "
      "{} loop closures, {:.1f} frames/s, {:.1f}% of stored templates read; outputs in {}",
      s.frames, s.templates, s.recognised_frames, s.experiences, s.links, s.loop_closures,
      s.frames_per_second, 100.0 * s.templates_read_fraction, args.out_dir);
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArguments>();
  CLI::App* run = app.add_subcommand("run", "Run RatSLAM on an image sequence or video");
  auto* config = run->add_option("--config", args->config_file,
                                 "OpenRatSLAM INI config file (e.g. config_stlucia.txt)")
                     ->check(CLI::ExistingFile);
  auto* preset =
      run->add_option("--preset", args->preset,
                      "built-in parameter set: stlucia, irat, oxford, demo or gardens_point "
                      "(default stlucia)");
  config->excludes(preset);
  auto* images = run->add_option("--images", args->input.image_folders,
                                 "image folder (repeat: several folders are one stream, in order)");
  auto* video = run->add_option("--video", args->input.video, "video file");
  auto* list = run->add_option("--image-list", args->input.image_list,
                               "text file with one image path per line");
  images->excludes(video)->excludes(list);
  video->excludes(list);
  run->add_option("--odometry", args->input.odometry_csv,
                  "odometry CSV (time,vtrans,vrot per frame); default: visual odometry");
  run->add_option("--out", args->out_dir, "output folder")->required();
  run->add_option(
         "--frontend", args->frontend,
         "image front end before the SAD templates: raw, hsi (Wu et al. 2022) or ft "
         "(frequency-tuned saliency); gist: Gist + GSOM view cells instead of the templates; "
         "semantic: semantic-pixel templates (Deng et al. 2023) and objects on the map")
      ->check(CLI::IsMember({"raw", "hsi", "ft", "gist", "semantic"}))
      ->capture_default_str();
  frontends::add_semantic_run_options(run, args->semantic);
  run->add_flag("--no-progress", args->no_progress, "do not draw the progress line");
  add_backend_option(run, args->backend);
  run->add_flag("--no-plots", args->no_plots, "skip map.png and templates.png");
  auto* export_flag = run->add_flag(
      "--openratslam-export", args->openratslam_export,
      "also write OpenRatSLAM's vt_id.dat, em_id.dat, pose.dat and map.dat (export_bagfile.sh "
      "layout)");
  run->add_option("--openratslam-map-period", args->openratslam_map_period_s,
                  "seconds between map.dat snapshots (0: final map only)")
      ->check(CLI::NonNegativeNumber)
      ->needs(export_flag)
      ->capture_default_str();
  run->callback([args] { execute(*args); });
}

}  // namespace ratslam::cli
