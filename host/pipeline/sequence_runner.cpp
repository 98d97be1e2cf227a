#include "pipeline/sequence_runner.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "eval/trajectory_csv.hpp"
#include "io/atomic_file.hpp"
#include "io/experience_map_io.hpp"
#include "io/frame_source.hpp"
#include "io/frames_csv.hpp"
#include "io/odometry_csv.hpp"
#include "io/openratslam_export.hpp"
#include "io/output_folder.hpp"
#include "io/plots.hpp"
#include "io/progress_bar.hpp"
#include "io/rosbag2_source.hpp"
#include "io/rosbag_source.hpp"
#include "pipeline/motion_source.hpp"
#include "slam/system.hpp"
#include "slam/visual_odometry.hpp"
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

// The metric errors only with --trajectory-gt, so that other runs' summaries stay as they were.
nlohmann::json summary_json_with_accuracy(const RunSummary& s) {
  nlohmann::json j = summary_json(s);
  if (s.accuracy) {
    j["ate_rmse_m"] = s.accuracy->final_map.rmse_m;
    j["ate_rmse_online_m"] = s.accuracy->online.rmse_m;
    j["ate_rmse_dead_reckoning_m"] = s.accuracy->dead_reckoning.rmse_m;
    j["ate_points"] = s.accuracy->final_map.points;
    // The final map's alignment, so that a reader of trajectory.csv can draw it in the map frame.
    const eval::RigidAlignment& a = s.accuracy->final_map.alignment;
    j["ate_alignment"] = {{"rotation_rad", a.rotation_rad}, {"tx_m", a.tx}, {"ty_m", a.ty}};
  }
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
  if (!input.bag.empty() && !input.bag_visual_odometry)
    return MotionSource(dynamic_cast<const BagSequence&>(source));
  if (!input.odometry_samples.empty())
    return MotionSource(input.odometry_samples, input.odometry_samples_source, source.size());
  return MotionSource(config, input.odometry_csv, source.size());
}

RunSummary run_sequence(const SystemConfig& config, const SequenceInput& input,
                        const RunOptions& options) {
  namespace fs = std::filesystem;
  if (options.out_dir.empty()) throw std::invalid_argument("no output folder given");
  std::shared_ptr<engine::ComputeBackend> backend =
      engine::create_backend(options.backend, options.backend_options);
  spdlog::info("compute backend: {}", backend->name());
  RatSlamSystem system = options.make_view_cells
                             ? RatSlamSystem(config, options.make_view_cells(config), backend)
                             : RatSlamSystem(config, backend);
  std::unique_ptr<FrameSource> source = open_frame_source(input);
  MotionSource motion = open_motion_source(config, input, *source);

  // Ground truth read before anything is written, so a bad file leaves no outputs behind.
  std::vector<eval::TimedPosition> trajectory_truth;
  std::optional<TrajectoryRecorder> trajectory;
  if (!options.trajectory_gt.empty()) {
    if (options.resume)
      throw std::invalid_argument("--trajectory-gt cannot be combined with --resume");
    options.trajectory_error.validate();
    trajectory_truth = eval::load_trajectory_ground_truth(options.trajectory_gt);
    trajectory.emplace(motion.start_time());
  }

  OutputFolder folder(options.out_dir,
                      {"frames.csv", "summary.json", "experience_map.json", "experiences.csv",
                       "links.csv", "map.png", "templates.png", "vt_id.dat", "em_id.dat",
                       "pose.dat", "map.dat", "trajectory.csv"},
                      options.overwrite || options.resume);
  const fs::path out = folder.path();
  FramesCsvWriter frames_csv((out / "frames.csv").string());
  std::vector<TemplatePoint> template_points;
  std::optional<OpenRatSlamExporter> openratslam;
  if (options.openratslam_export)
    openratslam.emplace(out.string(), options.openratslam_map_period_s);

  RunSummary summary;
  Frame frame;
  cv::Size size;
  std::size_t segment = 0;
  // The map store: a new one, or the saved run to continue (its frames are skipped below).
  std::optional<store::MapStore> map_store;
  std::vector<store::StoredFrame> saved_frames, unsaved_frames;
  if (!options.map_store.empty()) {
    if (options.map_save_interval == 0)
      throw std::invalid_argument("the map store save interval must be at least 1 frame");
    if (options.resume && options.openratslam_export)
      throw std::invalid_argument("--openratslam-export cannot be combined with --resume");
    if (options.resume && fs::exists(options.map_store)) {
      map_store.emplace(store::MapStore::open(options.map_store, true));
      map_store->check_same_run(config, options.front_end);
      map_store->check_same_front_end_settings(options.front_end_settings);
      map_store->restore(system);
      const store::SequenceProgress saved = map_store->load_progress();
      if (saved.visual_odometry != motion.visual())
        throw InputError(options.map_store + ": the saved run took its motion from " +
                         (saved.visual_odometry ? "visual odometry" : "an odometry CSV") +
                         ", this one from " + (motion.visual() ? "visual odometry" : "a CSV"));
      try {
        motion.restore_visual_state(saved.odometry);
      } catch (const std::invalid_argument& e) {
        throw store::MapStoreError(options.map_store + ": saved visual odometry: " + e.what());
      }
      size = cv::Size(saved.image_width, saved.image_height);
      segment = saved.segment;
      saved_frames = map_store->load_frames();
      spdlog::info("resuming {} after its {} saved frames", options.map_store, saved_frames.size());
    } else {
      if (options.resume)
        spdlog::info("{} does not exist: nothing to resume, starting a new map", options.map_store);
      map_store.emplace(store::MapStore::create(options.map_store, config, options.front_end,
                                                options.front_end_settings));
    }
  }
  auto record = [&](const FrameResult& result) {
    frames_csv.write(result);
    template_points.push_back({result.frame, result.view.id, result.view.is_new});
    if (!result.view.is_new) ++summary.recognised_frames;
    if (options.keep_results) summary.results.push_back(result);
    ++summary.frames;
  };
  for (const store::StoredFrame& saved : saved_frames) record(saved.result);
  auto save = [&]() {
    map_store->save(system, unsaved_frames,
                    {size.width, size.height, segment, motion.visual(), motion.visual_state()});
    unsaved_frames.clear();
  };

  ProgressBar progress(options.progress ? source->size() : 0, stderr);
  const auto start = std::chrono::steady_clock::now();
  std::size_t input_frames = 0;
  while (source->next(frame)) {
    ++input_frames;
    const std::string file_name = fs::path(frame.name).filename().string();
    if (frame.index < saved_frames.size()) {
      // Already in the store: only check that the input is the one it was made from.
      if (file_name != saved_frames[frame.index].name)
        throw InputError("frame " + std::to_string(frame.index) + " is '" + file_name +
                         "' but the map store's frame " + std::to_string(frame.index) + " was '" +
                         saved_frames[frame.index].name + "': --resume needs the same input");
      continue;
    }
    // Within a traversal the image size must stay fixed; a new folder (e.g. Gardens Point's
    // 960x540 day run followed by its 640x360 night run) may bring another size.
    if (frame.index > 0 && frame.image.size() != size) {
      if (frame.segment == segment)
        throw InputError("image '" + frame.name + "' is " + std::to_string(frame.image.cols) + "x" +
                         std::to_string(frame.image.rows) + " but earlier frames are " +
                         std::to_string(size.width) + "x" + std::to_string(size.height));
      motion.restart_visual_odometry(config);
    }
    size = frame.image.size();
    segment = frame.segment;
    const Motion m = motion.next(frame.index, frame.image);
    const FrameResult result = system.step(frame.image, ChannelOrder::kBGR, m);
    record(result);
    if (trajectory) trajectory->add(m, result, system.experience_map());
    if (openratslam) openratslam->add_frame(result, system.experience_map());
    if (map_store) {
      unsaved_frames.push_back({result, file_name});
      if (unsaved_frames.size() >= options.map_save_interval) save();
    }
    if (options.progress) progress.update(static_cast<long long>(summary.frames));
  }
  if (map_store && !unsaved_frames.empty()) save();
  if (input_frames < saved_frames.size())
    throw InputError("the input has " + std::to_string(input_frames) +
                     " frames but the map store already holds " +
                     std::to_string(saved_frames.size()) + ": --resume needs the same input");
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (options.progress) progress.finish(static_cast<long long>(summary.frames));
  if (const auto* bag = dynamic_cast<const BagSequence*>(source.get()))
    spdlog::info(
        "bag: {} frames from {} ({} odometry messages); {} frames outside the odometry's "
        "time span skipped",
        summary.frames, bag->image_topic(), bag->odometry_messages(), bag->skipped_frames());
  if (summary.frames == 0) throw InputError("the input holds no frames");
  motion.check_consumed(summary.frames);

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
  if (trajectory)
    summary.accuracy = trajectory->evaluate(map, trajectory_truth, options.trajectory_gt,
                                            options.trajectory_error);

  write_experience_map_json(map, (out / "experience_map.json").string());
  write_experience_map_csv(map, (out / "experiences.csv").string(), (out / "links.csv").string());
  std::vector<PlottedPoint> truth_in_map;  // the ground truth where the final map put it
  if (summary.accuracy) {
    eval::write_trajectory_csv(summary.accuracy->final_map, (out / "trajectory.csv").string());
    const eval::RigidAlignment to_map =
        eval::inverse_alignment(summary.accuracy->final_map.alignment);
    for (const eval::ComparedPosition& p : summary.accuracy->final_map.compared) {
      const eval::TimedPosition q = eval::apply_alignment(to_map, {p.time, p.truth_x, p.truth_y});
      truth_in_map.push_back({q.x, q.y});
    }
  }
  if (options.plots) {
    write_experience_map_png(map.experiences(), map.links(), (out / "map.png").string(), 800,
                             plotted_objects(map), truth_in_map);
    write_template_plot_png(template_points, (out / "templates.png").string());
  }
  if (openratslam) openratslam->commit(map);
  // frames.csv and summary.json last: their presence marks a run that completed.
  frames_csv.commit();
  write_file_atomically((out / "summary.json").string(),
                        summary_json_with_accuracy(summary).dump(1) + "\n");
  folder.commit();
  return summary;
}

}  // namespace ratslam
