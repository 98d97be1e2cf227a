#include "pipeline/sequence_runner.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/experience_map_io.hpp"
#include "io/frame_source.hpp"
#include "io/frames_csv.hpp"
#include "io/odometry_csv.hpp"
#include "io/openratslam_export.hpp"
#include "io/plots.hpp"
#include "io/progress_bar.hpp"
#include "slam/system.hpp"
#include "slam/visual_odometry.hpp"

namespace ratslam {
namespace {

std::unique_ptr<FrameSource> open_source(const SequenceInput& input) {
  const int given = (input.image_folders.empty() ? 0 : 1) + (input.video.empty() ? 0 : 1) +
                    (input.image_list.empty() ? 0 : 1) + (input.frame_source ? 1 : 0);
  if (given != 1)
    throw InputError("give exactly one input: image folders, a video, or an image list");
  if (input.frame_source) {
    std::unique_ptr<FrameSource> source = input.frame_source();
    if (!source) throw InputError("the frame source factory returned no source");
    return source;
  }
  if (!input.image_folders.empty()) return open_image_folders(input.image_folders);
  if (!input.video.empty()) return open_video(input.video);
  return open_image_list(input.image_list);
}

// Motion for frame i: from the CSV rows, or from visual odometry on the image.
class MotionSource {
 public:
  MotionSource(const SystemConfig& config, const SequenceInput& input, long long frame_count) {
    if (input.odometry_csv.empty()) {
      visual_.emplace(config.visual_odometry);
      return;
    }
    rows_ = load_odometry_csv(input.odometry_csv);
    if (frame_count >= 0 && static_cast<long long>(rows_.size()) != frame_count)
      throw InputError("odometry '" + input.odometry_csv + "' has " + std::to_string(rows_.size()) +
                       " rows but the input has " + std::to_string(frame_count) + " frames");
    source_ = input.odometry_csv;
  }

  //! Visual odometry compares consecutive frames; a new traversal of another image size
  //! starts it afresh (zero speed on that frame).
  void restart_visual_odometry(const SystemConfig& config) {
    if (visual_) visual_.emplace(config.visual_odometry);
  }

  Motion next(std::size_t frame, const cv::Mat& image) {
    if (visual_) {
      Motion m = visual_->process(image, ChannelOrder::kBGR);
      if (frame == 0) m.dt = 0.0;
      return m;
    }
    if (frame >= rows_.size())
      throw InputError("odometry '" + source_ + "' has " + std::to_string(rows_.size()) +
                       " rows but the input has more frames");
    Motion m;
    m.vtrans = rows_[frame].vtrans;
    m.vrot = rows_[frame].vrot;
    m.dt = frame == 0 ? 0.0 : rows_[frame].time - rows_[frame - 1].time;
    return m;
  }

  void check_consumed(std::size_t frames) const {
    if (!visual_ && frames != rows_.size())
      throw InputError("odometry '" + source_ + "' has " + std::to_string(rows_.size()) +
                       " rows but the input has " + std::to_string(frames) + " frames");
  }

 private:
  std::optional<VisualOdometry> visual_;
  std::vector<OdometrySample> rows_;
  std::string source_;
};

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

}  // namespace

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
  std::unique_ptr<FrameSource> source = open_source(input);
  MotionSource motion(config, input, source->size());

  fs::create_directories(options.out_dir);
  const fs::path out(options.out_dir);
  FramesCsvWriter frames_csv((out / "frames.csv").string());
  std::vector<TemplatePoint> template_points;
  std::optional<OpenRatSlamExporter> openratslam;
  if (options.openratslam_export)
    openratslam.emplace(out.string(), options.openratslam_map_period_s);

  RunSummary summary;
  ProgressBar progress(options.progress ? source->size() : 0, stderr);
  const auto start = std::chrono::steady_clock::now();
  Frame frame;
  cv::Size size;
  std::size_t segment = 0;
  while (source->next(frame)) {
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
    frames_csv.write(result);
    if (openratslam) openratslam->add_frame(result, system.experience_map());
    template_points.push_back({result.frame, result.view.id, result.view.is_new});
    if (result.action.type == ExperienceActionType::kCreateEdge) ++summary.loop_closures;
    if (!result.view.is_new) ++summary.recognised_frames;
    if (options.keep_results) summary.results.push_back(result);
    ++summary.frames;
    if (options.progress) progress.update(static_cast<long long>(summary.frames));
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (options.progress) progress.finish(static_cast<long long>(summary.frames));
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
  summary.frames_per_second = summary.seconds > 0 ? summary.frames / summary.seconds : 0.0;

  write_experience_map_json(map, (out / "experience_map.json").string());
  write_experience_map_csv(map, (out / "experiences.csv").string(), (out / "links.csv").string());
  if (options.plots) {
    write_experience_map_png(map.experiences(), map.links(), (out / "map.png").string(), 800,
                             plotted_objects(map));
    write_template_plot_png(template_points, (out / "templates.png").string());
  }
  if (openratslam) openratslam->commit(map);
  // frames.csv and summary.json last: their presence marks a run that completed.
  frames_csv.commit();
  write_file_atomically((out / "summary.json").string(), summary_json(summary).dump(1) + "\n");
  return summary;
}

}  // namespace ratslam
