// `ratslam run`: the system on a user's sequence (image folders, a video, an image list or a
// ROS 1 or ROS 2 bag).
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
#include "eval/result_warnings.hpp"
#include "io/tuc_dataset.hpp"
#include "pipeline/sequence_runner.hpp"
#include "pipeline/tuc_input.hpp"
#include "registry/frontend_registry.hpp"
#include "store/map_store.hpp"

namespace ratslam::cli {
namespace {

struct RunArguments {
  BackendChoice backend;
  ConfigChoice config;
  SequenceInput input;
  std::string out_dir;
  bool overwrite = false;
  bool no_progress = false;
  bool no_plots = false;
  bool openratslam_export = false;
  double openratslam_map_period_s = 30.0;
  std::string frontend = "raw";
  int sequence_length = 0;        //!< --sequence L (0: the config's [sequence] length)
  bool topic_root_given = false;  //!< --topic-root given (else the config's topic_root)
  std::string map_store;
  std::size_t map_save_interval = 100;
  bool resume = false;
  bool extend = false;
  bool frontend_given = false;        //!< --frontend given (else raw; --extend: the map's)
  FrontEndOptions front_end_options;  //!< the front ends' own options (--detector, ...)
  std::string tuc;                    //!< --tuc: a TUC map-only input (odom2 + loop lines)
  frontends::LoopCandidateParams loop_candidates;
  std::string trajectory_gt;
  std::string map_solver;  //!< --map-solver (empty: the config's map_solver)
  bool view = false;       //!< --view: the live view window
  Ros2Arguments ros2;      //!< --ros2: live topics in and out
};

// --extend without --config/--preset or --frontend: the map's own (the store is only read here).
void use_the_maps_own(const RunArguments& args, SystemConfig& config, std::string& frontend) {
  const store::MapStore map = store::MapStore::open(args.map_store, false);
  if (args.config.empty()) {
    if (!args.config.overrides.empty() || args.config.no_crop)
      throw std::invalid_argument(
          "--set and --no-crop change a configuration: give --config or --preset with them");
    config = map.config();
    spdlog::info("the configuration of {}", args.map_store);
  }
  if (!args.frontend_given) frontend = map.front_end();
}

// The run's configuration and front end: the options', or with --extend the map's own.
SystemConfig resolve_run_config(const RunArguments& args, std::string& frontend) {
  SystemConfig config;
  frontend = args.frontend;
  if (args.extend && (args.config.empty() || !args.frontend_given)) {
    if (!args.config.empty()) config = args.config.resolve_one("").config;
    use_the_maps_own(args, config, frontend);
  } else {
    // Map-only TUC input has its own preset (metre-scale pose cells for indoor runs).
    config = args.config.resolve_one(args.tuc.empty() ? "general" : "tuc").config;
  }
  if (args.sequence_length > 0) config.sequence.length = args.sequence_length;
  if (!args.map_solver.empty()) config.experience_map.map_solver = args.map_solver;
  config.validate();
  return config;
}

// RunOptions from the command line, the front end's view cells and store settings included.
RunOptions run_options(const RunArguments& args, const FrontEndEntry& front_end,
                       const SystemConfig& config, const std::string& frontend) {
  RunOptions options;
  options.out_dir = args.out_dir;
  options.overwrite = args.overwrite;
  options.progress = !args.no_progress;
  options.plots = !args.no_plots;
  options.openratslam_export = args.openratslam_export;
  options.openratslam_map_period_s = args.openratslam_map_period_s;
  args.backend.apply(options);
  if (needs_own_view_cells(front_end, config)) {
    const engine::BackendKind kind = options.backend;
    const engine::BackendOptions backend_options = options.backend_options;
    options.make_view_cells = [&front_end, fe_options = args.front_end_options, kind,
                               backend_options](const SystemConfig& c) {
      return make_front_end_view_cells(front_end, c, fe_options, kind, backend_options);
    };
  }
  if (front_end.store_settings)
    options.front_end_settings = front_end.store_settings(args.front_end_options);
  options.front_end = frontend;
  options.map_store = args.map_store;
  options.map_save_interval = args.map_save_interval;
  options.resume = args.resume;
  options.extend = args.extend;
  options.trajectory_gt = args.trajectory_gt;
  options.make_live_view = live_view_factory(args.view, "ratslam run");
  return options;
}

void execute(const RunArguments& args) {
  std::string frontend;
  const SystemConfig config = resolve_run_config(args, frontend);
  const FrontEndEntry* entry = find_front_end(frontend);  // --frontend checks the name
  if (!entry || !entry->make_view_cells)
    throw std::invalid_argument(args.map_store + ": made with front end '" + frontend +
                                "', which `ratslam run` does not offer");
  const FrontEndEntry& front_end = *entry;
  if (config.sequence.enabled() && !front_end.make_frame_descriptor_encoder)
    throw std::invalid_argument(
        "--sequence works with --frontend " +
        join_front_end_names(sequence_matching::sequence_frontend_names(), " or ") + ", not " +
        frontend);
  SequenceInput input = args.input;
  if (!args.tuc.empty() && !input.odometry_csv.empty())
    throw InputError("--tuc brings its own odometry: give no --odometry with it");
  if (input.bag.empty() && !args.ros2.enabled &&
      (args.topic_root_given || input.bag_visual_odometry))
    throw std::invalid_argument("--topic-root and --visual-odometry need --bag or --ros2");
  if ((!input.bag.empty() || args.ros2.enabled) && !args.topic_root_given) {
    input.bag_topic_root = config.topic_root;
    spdlog::info("{} topics under the config's topic_root '{}'",
                 args.ros2.enabled ? "ROS 2" : "bag", config.topic_root);
  }
  RunOptions options = run_options(args, front_end, config, frontend);
  if (args.ros2.enabled)
    options.make_topic_publisher =
        use_ros2(args.ros2, input.bag_topic_root, input.bag_visual_odometry, input);
  if (!args.tuc.empty())
    use_tuc_dataset(load_tuc_dataset(args.tuc), args.tuc, args.loop_candidates, input, options);
  const RunSummary s = run_sequence(config, input, options);
  spdlog::info(
      "{} frames, {} templates ({} frames recognised), {} experiences, {} links, "
      "{} loop-closure links, {:.1f} frames/s, {:.1f}% of stored templates read; outputs in {}",
      s.frames, s.templates, s.recognised_frames, s.experiences, s.links, s.loop_closures,
      s.frames_per_second, 100.0 * s.templates_read_fraction, args.out_dir);
  // As `ratslam eval` warns for a collapsed store (eval/result_warnings.hpp).
  const std::string collapse = eval::template_collapse_warning(s.templates, s.frames);
  if (!collapse.empty()) spdlog::warn("{}", collapse);
  if (s.accuracy)
    spdlog::info(
        "ATE (RMSE after rigid alignment): final map {:.3f} m, online {:.3f} m, dead "
        "reckoning {:.3f} m over {} ground-truth times",
        s.accuracy->final_map.rmse_m, s.accuracy->online.rmse_m, s.accuracy->dead_reckoning.rmse_m,
        s.accuracy->final_map.points);
}

}  // namespace

// long: the table of `run`'s options, read top to bottom as `ratslam run --help` lists them.
void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArguments>();
  CLI::App* run = app.add_subcommand(
      "run", "Run RatSLAM on an image sequence, a video or a ROS 1 or ROS 2 bag");
  add_config_options(run, args->config, ConfigCount::kOne, "default general; tuc with --tuc");
  const SequenceInputOptions inputs = add_sequence_input_options(run, args->input);
  auto* bag = run->add_option("--bag", args->input.bag,
                              "ROS 1 bag (.bag, OpenRatSLAM's datasets) or ROS 2 bag (rosbag2 "
                              "sqlite3: a .db3 or its folder): images from "
                              "<topic root>/camera/image[/compressed], odometry from "
                              "<topic root>/odom");
  run->add_option("--topic-root", args->input.bag_topic_root,
                  "topic root of the bag's or the live ROS 2 topics (default: the config's "
                  "[general] topic_root)")
      ->each([args](const std::string&) { args->topic_root_given = true; });
  run->add_flag("--visual-odometry", args->input.bag_visual_odometry,
                "with --bag or --ros2: no odometry topic; visual odometry on the images "
                "(camera-only bags such as St Lucia)");
  inputs.exclude(bag);
  CLI::Option* ros2 = add_ros2_options(run, args->ros2);
  inputs.exclude(ros2);
  ros2->excludes(bag);
  run->add_option("--odometry", args->input.odometry_csv,
                  "odometry CSV (time,vtrans,vrot per frame); default: visual odometry (a bag "
                  "brings its own)")
      ->excludes(bag)
      ->excludes(ros2);
  add_output_options(run, args->out_dir, args->overwrite);
  run->add_option("--frontend", args->frontend,
                  front_end_option_help() +
                      "; A+B (e.g. raw+gist, with --sequence): the fused sequence descriptors "
                      "of A and B, A's view cells")
      ->check(CLI::Validator(
          [](std::string& name) -> std::string {
            const FrontEndEntry* e = find_front_end(name);
            if (e && e->make_view_cells) return "";
            return "unknown front end '" + name +
                   "' (valid: " + join_front_end_names(front_end_names([](const FrontEndEntry& f) {
                     return bool(f.make_view_cells);
                   })) +
                   ", or sequence front ends joined by '+')";
          },
          "FRONTEND"))
      ->capture_default_str()
      ->each([args](const std::string&) { args->frontend_given = true; });
  auto* map = run->add_option("--map", args->map_store,
                              "SQLite map store to save the run into as it goes (must not exist "
                              "unless --resume; docs/map-store.md)");
  run->add_option("--map-save-interval", args->map_save_interval,
                  "frames per map-store save (one transaction each)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1000000}))
      ->needs(map)
      ->capture_default_str();
  auto* resume =
      run->add_flag("--resume", args->resume,
                    "continue the run saved in --map (same input, configuration and front end)");
  resume->needs(map);
  run->add_flag("--extend", args->extend,
                "add this input to the map saved in --map as a new session, which localises "
                "against the map and keeps learning (same configuration, front end and image "
                "size; without --config/--preset and --frontend, the map's own; "
                "docs/map-store.md)")
      ->needs(map)
      ->excludes(resume);
  run->add_option("--sequence", args->sequence_length,
                  "sequence view cells of this length (SeqSLAM-style sequence matching over the "
                  "front end's descriptors; overrides [sequence] length)")
      ->check(CLI::Range(1, 1000));
  frontends::add_semantic_run_options(run, args->front_end_options.semantic);
  auto* tuc = run->add_option("--tuc", args->tuc,
                              "TUC SLAM dataset input file (odom2 + loop lines; no images): one "
                              "frame per odom2 line, loop candidates as view matches")
                  ->check(CLI::ExistingFile)
                  ->excludes(bag);
  inputs.exclude(tuc);
  run->add_option("--loop-threshold", args->loop_candidates.threshold,
                  "with --tuc: loop candidates with similarity >= this act as view matches")
      ->check(CLI::Range(0.0, 1.0))
      ->needs(tuc)
      ->capture_default_str();
  run->add_option("--view-period", args->loop_candidates.view_period_s,
                  "with --tuc: seconds a frame without a loop match keeps the previous view cell "
                  "(0: a new view cell, so a new place, on every odometry line)")
      ->check(CLI::NonNegativeNumber)
      ->needs(tuc)
      ->capture_default_str();
  run->add_option("--trajectory-gt", args->trajectory_gt,
                  "metric ground truth (time,x,y[,th] CSV or TUC point2 lines): summary.json "
                  "gets the ATE of the final map, the online pose and dead reckoning")
      ->check(CLI::ExistingFile);
  run->add_option("--map-solver", args->map_solver,
                  "experience map back end: relax (OpenRatSLAM's relaxation) or ceres (robust "
                  "pose graph after each loop link); overrides [ratslam] map_solver");
  run->add_flag("--no-progress", args->no_progress, "do not draw the progress line");
  add_live_view_option(run, args->view);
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
