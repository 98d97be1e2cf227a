#include "pipeline/sequence_runner.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/frame_source.hpp"
#include "io/output_folder.hpp"
#include "io/rosbag2_source.hpp"
#include "io/rosbag_source.hpp"
#include "pipeline/experience_map_sink.hpp"
#include "pipeline/first_frame_check.hpp"
#include "pipeline/frame_loop.hpp"
#include "pipeline/frames_csv_sink.hpp"
#include "pipeline/input_description.hpp"
#include "pipeline/map_plot_sink.hpp"
#include "pipeline/map_store_sink.hpp"
#include "pipeline/motion_source.hpp"
#include "pipeline/openratslam_export_sink.hpp"
#include "pipeline/trajectory_sink.hpp"
#include "slam/system.hpp"
#include "store/map_store.hpp"

namespace ratslam {
namespace {

nlohmann::json summary_json(const RunSummary& s) {
  return {{"frames", s.frames},
          {"templates", s.templates},
          {"experiences", s.experiences},
          {"links", s.links},
          {"loop_closures", s.loop_closures},
          {"recognised_frames", s.recognised_frames},
          {"templates_read_fraction", s.templates_read_fraction},
          {"seconds", s.seconds},
          {"frames_per_second", s.frames_per_second}};
}

// The solve counts only with map_solver ceres, so that other runs' summaries stay as they were.
void add_map_solves(const RunSummary& s, nlohmann::json& j) {
  if (!s.map_solves) return;
  const MapSolveCounts& c = *s.map_solves;
  j["map_solves"] = {{"local", c.local},
                     {"whole", c.whole},
                     {"not_converged", c.not_converged},
                     {"failed", c.failed}};
}

// The metric errors only with --trajectory-gt, so that other runs' summaries stay as they were.
nlohmann::json summary_json_with_accuracy(const RunSummary& s) {
  nlohmann::json j = summary_json(s);
  add_map_solves(s, j);
  if (s.accuracy) {
    j["ate_rmse_m"] = s.accuracy->final_map.rmse_m;
    j["ate_rmse_online_m"] = s.accuracy->online.rmse_m;
    j["ate_rmse_dead_reckoning_m"] = s.accuracy->dead_reckoning.rmse_m;
    j["ate_points"] = s.accuracy->final_map.points;
    // The final map's alignment, so that a reader of trajectory.csv can draw it in the map frame.
    const eval::RigidAlignment& a = s.accuracy->final_map.alignment;
    j["ate_alignment"] = {{"rotation_rad", a.rotation_rad}, {"tx_m", a.tx}, {"ty_m", a.ty}};
  }
  if (!s.live_input.empty()) j["live_input"] = s.live_input;
  return j;
}

}  // namespace

std::unique_ptr<FrameSource> open_frame_source(const SequenceInput& input) {
  const int given = (input.image_folders.empty() ? 0 : 1) + (input.video.empty() ? 0 : 1) +
                    (input.image_list.empty() ? 0 : 1) + (input.frame_source ? 1 : 0) +
                    (input.bag.empty() ? 0 : 1);
  if (given != 1)
    throw InputError("give exactly one input: image folders, a video, an image list or a bag");
  if (!input.bag.empty()) {
    if (!input.odometry_csv.empty())
      throw InputError("a bag brings its own odometry: give no odometry CSV with it");
    const OdometryTopic odometry =
        input.bag_visual_odometry ? OdometryTopic::kIgnore : OdometryTopic::kRequired;
    if (is_rosbag2(input.bag))
      return std::make_unique<Rosbag2Sequence>(input.bag, input.bag_topic_root, odometry);
    return std::make_unique<RosbagSequence>(input.bag, input.bag_topic_root, odometry);
  }
  if (input.frame_source) {
    std::unique_ptr<FrameSource> source = input.frame_source();
    if (!source) throw InputError("the frame source factory returned no source");
    return source;
  }
  if (!input.image_folders.empty()) return open_image_folders(input.image_folders);
  if (!input.video.empty()) return open_video(input.video);
  return open_image_list(input.image_list);
}

MotionSource open_motion_source(const SystemConfig& config, const SequenceInput& input,
                                const FrameSource& source) {
  if (const FrameOdometry* odometry = source.odometry()) return MotionSource(*odometry);
  if (!input.odometry_samples.empty())
    return MotionSource(input.odometry_samples, input.odometry_samples_source, source.size());
  return MotionSource(config, input.odometry_csv, source.size());
}

namespace {

// What summary.json counts frame by frame (restored frames included).
class RunTally final : public FrameSink {
 public:
  RunTally(RunSummary& summary, bool keep_results) : summary_(summary), keep_(keep_results) {}
  void add(const FrameEvent& event) override { replay(*event.mapped); }
  void replay(const FrameResult& result) override {
    if (!result.view.is_new) ++summary_.recognised_frames;
    if (keep_) summary_.results.push_back(result);
    ++summary_.frames;
  }

 private:
  RunSummary& summary_;
  bool keep_;
};

// The map store of a run: a new one, the saved map to add a session to (`--extend`: restored
// into `system`, which begins the session), or the saved run to continue (`--resume`), restored
// into `system` and `motion`; `resumed` then receives its progress and the frames of its last
// session (the one being continued).
store::MapStore open_run_store(const SystemConfig& config, const RunOptions& options,
                               RatSlamSystem& system, MotionSource& motion,
                               store::SequenceProgress& resumed,
                               std::vector<store::StoredFrame>& saved_frames) {
  if (options.extend) {
    // Opened for writing, but nothing is written before the first save: a refusal below (or
    // the first frame's size check) leaves the store as it was.
    store::MapStore map_store = store::MapStore::open(options.map_store, true);
    map_store.check_same_run(config, options.front_end);
    map_store.check_same_front_end_settings(options.front_end_settings);
    map_store.restore(system);
    system.begin_session();
    const std::size_t sessions = map_store.sessions().size();
    spdlog::info("extending {} ({} frames in {} session{}, {} view cells, {} experiences)",
                 options.map_store, map_store.frames(), sessions, sessions == 1 ? "" : "s",
                 system.view_cells().size(), system.experience_map().experiences().size());
    return map_store;
  }
  if (!options.resume || !std::filesystem::exists(options.map_store)) {
    if (options.resume)
      spdlog::info("{} does not exist: nothing to resume, starting a new map", options.map_store);
    return store::MapStore::create(options.map_store, config, options.front_end,
                                   options.front_end_settings);
  }
  store::MapStore map_store = store::MapStore::open(options.map_store, true);
  map_store.check_same_run(config, options.front_end);
  map_store.check_same_front_end_settings(options.front_end_settings);
  if (map_store.frames() == 0) {
    // Killed before its first save: the store holds the configuration and nothing else, so the
    // run starts again from frame 0 (the progress it would compare is not there).
    spdlog::info(
        "{} holds no saved frame yet (the run stopped before its first save): resuming "
        "from frame 0",
        options.map_store);
    return map_store;
  }
  map_store.restore(system);
  resumed = map_store.load_progress();
  if (resumed.visual_odometry != motion.visual())
    throw InputError(options.map_store + ": the saved run took its motion from " +
                     (resumed.visual_odometry ? "visual odometry" : "an odometry CSV") +
                     ", this one from " + (motion.visual() ? "visual odometry" : "a CSV"));
  try {
    motion.restore_visual_state(resumed.odometry);
  } catch (const std::invalid_argument& e) {
    throw store::MapStoreError(options.map_store + ": saved visual odometry: " + e.what());
  }
  saved_frames = map_store.load_frames();
  // An extended map continues its last session: the frames of that session's input.
  if (!map_store.sessions().empty()) {
    const store::MapSession& last = map_store.sessions().back();
    saved_frames.erase(saved_frames.begin(),
                       saved_frames.begin() + static_cast<std::ptrdiff_t>(last.first_frame));
    if (map_store.sessions().size() > 1)
      spdlog::info("resuming session {} of {} after its {} saved frames", last.number,
                   options.map_store, saved_frames.size());
    else
      spdlog::info("resuming {} after its {} saved frames", options.map_store, saved_frames.size());
  }
  return map_store;
}

void check_run_options(const RunOptions& options) {
  if (options.out_dir.empty()) throw std::invalid_argument("no output folder given");
  if (!options.trajectory_gt.empty() && options.resume)
    throw std::invalid_argument("--trajectory-gt cannot be combined with --resume");
  if (!options.map_store.empty() && options.map_save_interval == 0)
    throw std::invalid_argument("the map store save interval must be at least 1 frame");
  if (!options.map_store.empty() && options.resume && options.openratslam_export)
    throw std::invalid_argument("--openratslam-export cannot be combined with --resume");
  if (options.extend && options.map_store.empty())
    throw std::invalid_argument("--extend adds a session to a map store: give --map");
  if (options.extend && options.resume)
    throw std::invalid_argument(
        "--extend and --resume: give --resume alone to continue an interrupted --extend run");
}

// The counts of the finished map (the frame counts are RunTally's).
void summarise_map(const RatSlamSystem& system, RunSummary& summary) {
  const ExperienceMap& map = system.experience_map();
  summary.templates = system.view_cells().size();
  const ViewScanStatistics scans = system.view_cells().scan_statistics();
  if (scans.templates_scanned > 0)
    summary.templates_read_fraction =
        static_cast<double>(scans.templates_read) / static_cast<double>(scans.templates_scanned);
  summary.experiences = map.experiences().size();
  summary.links = map.links().size();
  // Every experience after the first arrives with the one link that created it; the other links
  // are the loop closures. Counting kCreateEdge actions instead would also count the frames that
  // only switch to an experience already linked (the demo: 172 actions, 2 new links).
  summary.loop_closures =
      summary.experiences > 0 ? summary.links - (summary.experiences - 1) : summary.links;
  summary.frames_per_second = summary.seconds > 0 ? summary.frames / summary.seconds : 0.0;
  if (system.config().experience_map.solver_kind() == MapSolverKind::kCeres) {
    const MapSolveCounts& c = map.solve_counts();
    summary.map_solves = c;
    if (c.not_converged + c.failed > 0)
      spdlog::warn(
          "experience map: {} of {} pose-graph solves did not converge and {} failed "
          "(map_solver_iterations {}; summary.json map_solves)",
          c.not_converged, c.local + c.whole, c.failed,
          system.config().experience_map.map_solver_iterations);
  }
}

// Every file a run may write (OutputFolder: what --overwrite removes).
const std::vector<std::string> kRunOutputs = {
    "frames.csv", "summary.json",  "experience_map.json", "experiences.csv", "links.csv",
    "map.png",    "templates.png", "vt_id.dat",           "em_id.dat",       "pose.dat",
    "map.dat",    "trajectory.csv"};

// A run's map store and its sink; not movable once the sink refers to the store.
struct RunStore {
  std::optional<store::MapStore> store;
  store::SequenceProgress resumed;               //!< the saved progress (--resume)
  std::vector<store::StoredFrame> saved_frames;  //!< the frames to skip (--resume)
  std::optional<MapStoreSink> sink;
};

// Opens (or makes) the run's store into `run_store` and makes its sink; with --extend, `source`
// is wrapped so that the first frame's size is checked against the map before the system sees
// it.
void open_run_store_sink(const SystemConfig& config, const SequenceInput& input,
                         const RunOptions& options, RatSlamSystem& system, MotionSource& motion,
                         std::unique_ptr<FrameSource>& source, RunStore& run_store) {
  run_store.store.emplace(
      open_run_store(config, options, system, motion, run_store.resumed, run_store.saved_frames));
  std::optional<MapStoreSink::NewSession> session;
  if (options.extend || run_store.store->frames() == 0)
    session = MapStoreSink::NewSession{describe_input(input), store::utc_timestamp_now()};
  const store::SequenceProgress& resumed = run_store.resumed;
  run_store.sink.emplace(*run_store.store, motion, options.map_save_interval,
                         cv::Size(resumed.image_width, resumed.image_height), resumed.segment,
                         session);
  if (options.extend) {
    MapStoreSink& sink = *run_store.sink;
    source = std::make_unique<FirstFrameCheck>(
        std::move(source), [&sink](const Frame& frame) { sink.check_first_frame(frame); });
  }
}

// The loop's options; a resumed run skips the frames already in the store, checking only that
// the input is the one they were made from. A live input cannot give them again: its frames are
// numbered on from the store's instead.
FrameLoopOptions loop_options(const RunOptions& options, const RunStore& run_store,
                              FrameSource& source) {
  FrameLoopOptions loop;
  loop.progress = options.progress;
  loop.last_size = cv::Size(run_store.resumed.image_width, run_store.resumed.image_height);
  loop.last_segment = run_store.resumed.segment;
  if (source.live()) {
    source.number_from(run_store.saved_frames.size());
    return loop;
  }
  loop.skip = run_store.saved_frames.size();
  const std::vector<store::StoredFrame>& saved = run_store.saved_frames;
  loop.check_skipped = [&saved](const Frame& frame) {
    const std::string file_name = std::filesystem::path(frame.name).filename().string();
    if (file_name != saved[frame.index].name)
      throw InputError("frame " + std::to_string(frame.index) + " is '" + file_name +
                       "' but the map store's frame " + std::to_string(frame.index) + " was '" +
                       saved[frame.index].name + "': --resume needs the same input");
  };
  return loop;
}

}  // namespace

// long: a run's steps in order (input, outputs, store, sinks, loop, checks, summary), a few lines
// each.
RunSummary run_sequence(const SystemConfig& config, const SequenceInput& input,
                        const RunOptions& options) {
  namespace fs = std::filesystem;
  check_run_options(options);
  std::shared_ptr<engine::ComputeBackend> backend =
      engine::create_backend(options.backend, options.backend_options);
  if (!options.quiet) spdlog::info("compute backend: {}", backend->name());
  RatSlamSystem system = options.make_view_cells
                             ? RatSlamSystem(config, options.make_view_cells(config), backend)
                             : RatSlamSystem(config, backend);
  std::unique_ptr<FrameSource> source = open_frame_source(input);
  MotionSource motion = open_motion_source(config, input, *source);

  // Ground truth read before anything is written, so a bad file leaves no outputs behind.
  std::optional<TrajectorySink> trajectory;
  if (!options.trajectory_gt.empty())
    trajectory.emplace(options.trajectory_gt, options.trajectory_error, motion.start_time());

  OutputFolder folder(options.out_dir, kRunOutputs, options.overwrite || options.resume);
  const fs::path out = folder.path();
  FramesCsvSink frames_csv((out / "frames.csv").string());
  std::optional<OpenRatSlamExportSink> openratslam;
  if (options.openratslam_export)
    openratslam.emplace(out.string(), options.openratslam_map_period_s);

  RunStore run_store;
  if (!options.map_store.empty())
    open_run_store_sink(config, input, options, system, motion, source, run_store);
  const std::vector<store::StoredFrame>& saved_frames = run_store.saved_frames;

  RunSummary summary;
  RunTally tally(summary, options.keep_results);
  ExperienceMapSink experience_map;
  MapPlotSink plots(trajectory ? &*trajectory : nullptr);
  const std::unique_ptr<FrameSink> live_view =
      options.make_live_view ? options.make_live_view() : nullptr;
  const std::unique_ptr<FrameSink> topics =
      options.make_topic_publisher ? options.make_topic_publisher() : nullptr;
  // Finishing order: the store first (as a save during the run), the ground truth before the
  // plot that draws it, frames.csv last (its presence marks a completed run).
  std::vector<FrameSink*> sinks;
  if (run_store.sink) sinks.push_back(&*run_store.sink);
  sinks.push_back(&tally);
  if (trajectory) sinks.push_back(&*trajectory);
  sinks.push_back(&experience_map);
  if (options.plots) sinks.push_back(&plots);
  if (openratslam) sinks.push_back(&*openratslam);
  if (live_view) sinks.push_back(live_view.get());
  if (topics) sinks.push_back(topics.get());
  sinks.push_back(&frames_csv);
  for (const store::StoredFrame& saved : saved_frames)
    for (FrameSink* sink : sinks) sink->replay(saved.result);

  const FrameLoopResult ran = run_frame_loop(*source, motion, system, config, sinks,
                                             loop_options(options, run_store, *source));
  if (!source->live() && ran.input_frames < saved_frames.size())
    throw InputError("the input has " + std::to_string(ran.input_frames) +
                     " frames but the map store already holds " +
                     std::to_string(saved_frames.size()) + ": --resume needs the same input");
  summary.seconds = ran.seconds;
  summary.live_input = source->live_counts();
  if (const std::string report = source->report(); !report.empty())
    spdlog::info("{} frames; {}", summary.frames, report);
  if (summary.frames == 0) throw InputError("the input holds no frames");
  motion.check_consumed(summary.frames);

  system.finish_run();  // before anything reads the final map
  summarise_map(system, summary);
  for (FrameSink* sink : sinks) sink->finish(system, out);
  if (trajectory) summary.accuracy = trajectory->accuracy();
  write_file_atomically((out / "summary.json").string(),
                        summary_json_with_accuracy(summary).dump(1) + "\n");
  folder.commit();
  return summary;
}

}  // namespace ratslam
