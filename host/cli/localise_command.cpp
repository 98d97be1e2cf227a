// `ratslam localise`: a new sequence matched against a saved map (--map F.db) without learning.
#include <spdlog/spdlog.h>

#include <memory>
#include <string>
#include <vector>

#include "cli/backend_option.hpp"
#include "cli/commands.hpp"
#include "cli/config_options.hpp"
#include "cli/frontend_option.hpp"
#include "cli/live_view_option.hpp"
#include "cli/output_option.hpp"
#include "cli/ros2_option.hpp"
#include "cli/semantic_run_options.hpp"
#include "cli/sequence_input_options.hpp"
#include "config/ini_config.hpp"
#include "pipeline/localise_runner.hpp"
#include "store/map_store.hpp"

namespace ratslam::cli {
namespace {

struct LocaliseArguments {
  BackendChoice backend;
  std::string map_store;
  ConfigChoice config;
  SequenceInput input;
  std::string out_dir;
  bool overwrite = false;
  bool no_progress = false;
  //! The front ends' own options (a semantic map's detector: kind the map's if empty).
  FrontEndOptions front_end_options;
  bool view = false;       //!< --view: the live view window
  Ros2Arguments ros2;      //!< --ros2: live topics in and out
  std::string topic_root;  //!< --topic-root (else the map's configuration's)
  bool topic_root_given = false;
  bool visual_odometry = false;
  std::string ground_truth;  //!< --ground-truth: map-level scores
  std::vector<std::string> map_image_folders;
  long long tolerance = -1;
};

void execute(const LocaliseArguments& args) {
  LocaliseOptions options;
  options.map_store = args.map_store;
  options.out_dir = args.out_dir;
  options.overwrite = args.overwrite;
  options.progress = !args.no_progress;
  options.make_live_view = live_view_factory(args.view, "ratslam localise");
  options.config = args.config.resolve_given();
  options.ground_truth = args.ground_truth;
  options.map_image_folders = args.map_image_folders;
  options.tolerance = args.tolerance;
  RunOptions run_options;
  args.backend.apply(run_options);
  options.backend = run_options.backend;
  options.backend_options = run_options.backend_options;
  options.make_view_cells = [kind = options.backend, backend_options = options.backend_options,
                             fe_options = args.front_end_options](
                                const std::string& name, const SystemConfig& config,
                                const std::string& settings) -> std::unique_ptr<ViewCells> {
    const FrontEndEntry* entry = find_front_end(name);
    // (The names listed are those the pipeline's make_view_cells lists, as before the registry.)
    auto config_only = [](const FrontEndEntry& e) { return e.config_only && e.make_view_cells; };
    if (!entry || !entry->make_view_cells)
      throw std::invalid_argument("unknown front end '" + name + "' (valid: " +
                                  join_front_end_names(front_end_names(config_only)) + ")");
    return make_front_end_view_cells(*entry, config, fe_options, kind, backend_options, &settings);
  };
  SequenceInput input = args.input;
  if (args.ros2.enabled) {
    const std::string root = args.topic_root_given
                                 ? args.topic_root
                                 : store::MapStore::open(args.map_store, false).config().topic_root;
    options.make_topic_publisher = use_ros2(args.ros2, root, args.visual_odometry, input);
  }
  const LocaliseSummary s = localise_sequence(input, options);
  spdlog::info(
      "{} frames: {} recognised a view cell of the map ({} view cells, {} experiences), {} of "
      "them an experience; outputs in {}",
      s.frames, s.recognised_frames, s.map_view_cells, s.map_experiences, s.localised_frames,
      args.out_dir);
}

}  // namespace

void add_localise_command(CLI::App& app) {
  auto args = std::make_shared<LocaliseArguments>();
  CLI::App* cmd = app.add_subcommand(
      "localise", "Match a sequence against a saved map (ratslam run --map) without learning");
  cmd->add_option("--map", args->map_store, "the map store to localise in")
      ->required()
      ->check(CLI::ExistingFile);
  add_config_options(cmd, args->config, ConfigCount::kOne,
                     "must equal the map's configuration; default: the map's own");
  const SequenceInputOptions inputs = add_sequence_input_options(cmd, args->input);
  CLI::Option* ros2 = add_ros2_options(cmd, args->ros2);
  inputs.exclude(ros2);
  cmd->add_option("--topic-root", args->topic_root,
                  "with --ros2: topic root of the live topics (default: the map's [general] "
                  "topic_root)")
      ->needs(ros2)
      ->each([args](const std::string&) { args->topic_root_given = true; });
  cmd->add_flag("--visual-odometry", args->visual_odometry,
                "with --ros2: no odometry topic; visual odometry on the images")
      ->needs(ros2);
  cmd->add_option("--odometry", args->input.odometry_csv,
                  "odometry CSV (time,vtrans,vrot per frame); default: visual odometry")
      ->excludes(ros2);
  add_output_options(cmd, args->out_dir, args->overwrite);
  cmd->add_flag("--no-progress", args->no_progress, "do not draw the progress line");
  add_live_view_option(cmd, args->view);
  add_backend_option(cmd, args->backend);
  cmd->add_option("--ground-truth", args->ground_truth,
                  "ground truth as eval reads it: map-level scores of the localised frames in "
                  "localisation_summary.json (needs --map-images and --images)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--map-images", args->map_image_folders,
                  "with --ground-truth: the folders the map was made from, in order")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--tolerance", args->tolerance,
                  "with --ground-truth: places either side that still count as the true place "
                  "(default 3 for traversals, 0 for a single sequence)")
      ->check(CLI::Range(0LL, 100000LL));
  frontends::add_semantic_localise_options(cmd, args->front_end_options.semantic_localise_detector);
  cmd->callback([args] { execute(*args); });
}

}  // namespace ratslam::cli
