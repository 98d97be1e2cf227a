// `ratslam demo`: generate the built-in synthetic route (two laps of one loop), run the system on
// it, and report how many second-lap frames recognised the first lap's places.
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "cli/backend_option.hpp"
#include "cli/commands.hpp"
#include "config/ini_config.hpp"
#include "pipeline/place_recognition_check.hpp"
#include "pipeline/sequence_runner.hpp"
#include "synth/demo_route.hpp"

namespace ratslam::cli {
namespace {

struct DemoArguments {
  BackendChoice backend;
  std::string out_dir = "ratslam-demo";
  DemoRouteParams route;
  int tolerance_frames = 3;
  bool no_progress = false;
};

void execute(const DemoArguments& args) {
  namespace fs = std::filesystem;
  const fs::path out(args.out_dir);
  spdlog::info("generating the demo route ({} laps x {} frames) in {}", args.route.laps,
               args.route.frames_per_lap, (out / "route").string());
  const DemoRoute route = generate_demo_route(args.route, (out / "route").string());

  SequenceInput input;
  input.image_folders = {route.image_dir};
  input.odometry_csv = route.odometry_csv;
  RunOptions options;
  options.out_dir = args.out_dir;
  options.overwrite =
      true;  // the demo's folder holds only its own outputs: rerunning replaces them
  options.progress = !args.no_progress;
  options.keep_results = true;
  args.backend.apply(options);
  const RunSummary s = run_sequence(preset_config("demo"), input, options);

  const PlaceRecognitionCount check =
      count_lap_recognitions(s.results, args.route.frames_per_lap, args.tolerance_frames);
  spdlog::info(
      "{} frames at {:.1f} frames/s: {} templates, {} experiences, {} links, "
      "{} loop-closure links",
      s.frames, s.frames_per_second, s.templates, s.experiences, s.links, s.loop_closures);
  spdlog::info(
      "later laps: {} of {} frames recognised a first-lap template, {} of them at the "
      "right place (+-{} frames)",
      check.recognised, check.frames, check.correct, args.tolerance_frames);
  spdlog::info("outputs in {}: frames.csv, experience_map.json, map.png, templates.png",
               args.out_dir);
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto args = std::make_shared<DemoArguments>();
  CLI::App* demo = app.add_subcommand(
      "demo", "Generate a synthetic two-lap route and run RatSLAM on it (needs no data)");
  demo->add_option("--out", args->out_dir, "output folder")->capture_default_str();
  demo->add_option("--laps", args->route.laps, "laps of the loop")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  demo->add_option("--frames-per-lap", args->route.frames_per_lap, "frames per lap")
      ->check(CLI::Range(20, 100000))
      ->capture_default_str();
  demo->add_option("--seed", args->route.seed, "seed of the scene and noise")
      ->capture_default_str();
  demo->add_option("--tolerance", args->tolerance_frames,
                   "frames either side that count as the same place")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  demo->add_flag("--no-progress", args->no_progress, "do not draw the progress line");
  add_backend_option(demo, args->backend);
  demo->callback([args] { execute(*args); });
}

}  // namespace ratslam::cli
