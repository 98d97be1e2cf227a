#include "pipeline/localise_runner.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/frame_source.hpp"
#include "io/output_folder.hpp"
#include "io/progress_bar.hpp"
#include "pipeline/motion_source.hpp"
#include "store/map_store.hpp"

namespace ratslam {

LocaliseSummary localise_sequence(const SequenceInput& input, const LocaliseOptions& options) {
  namespace fs = std::filesystem;
  if (options.out_dir.empty()) throw std::invalid_argument("no output folder given");
  if (options.map_store.empty()) throw std::invalid_argument("no map store given");
  const store::MapStore map = store::MapStore::open(options.map_store, false);
  if (options.config) map.check_same_run(*options.config, map.front_end());
  const SystemConfig& config = map.config();

  std::shared_ptr<engine::ComputeBackend> backend =
      engine::create_backend(options.backend, options.backend_options);
  spdlog::info("compute backend: {}", backend->name());
  std::unique_ptr<ViewCells> cells;
  if (options.make_view_cells) {
    cells = options.make_view_cells(map.front_end(), config, map.front_end_settings());
  } else if (map.front_end() != "raw") {
    throw std::invalid_argument(options.map_store + ": made with front end '" + map.front_end() +
                                "', which this caller cannot build");
  }
  RatSlamSystem system =
      cells ? RatSlamSystem(config, std::move(cells), backend) : RatSlamSystem(config, backend);
  map.restore(system);
  LocaliseSummary summary;
  summary.map_view_cells = system.view_cells().size();
  summary.map_experiences = system.experience_map().experiences().size();
  if (summary.map_view_cells == 0) throw store::MapStoreError(options.map_store + ": holds no map");
  spdlog::info("localising against {}: {} view cells, {} experiences", options.map_store,
               summary.map_view_cells, summary.map_experiences);

  std::unique_ptr<FrameSource> source = open_frame_source(input);
  MotionSource motion = open_motion_source(config, input, *source);

  OutputFolder folder(options.out_dir, {"localisation.csv", "localisation_summary.json"},
                      options.overwrite);
  const fs::path out = folder.path();
  AtomicFile csv((out / "localisation.csv").string());
  csv.stream() << "frame,time,template_id,match_error,experience_id,pose_cell_distance,pc_x,pc_y,"
                  "pc_th,map_x,map_y,map_th\n"
               << std::setprecision(std::numeric_limits<double>::max_digits10);
  auto number = [&](double v) -> std::ostream& {
    return std::isfinite(v) ? (csv.stream() << v) : (csv.stream() << "inf");
  };

  ProgressBar progress(options.progress ? source->size() : 0, stderr);
  const auto start = std::chrono::steady_clock::now();
  Frame frame;
  cv::Size size;
  std::size_t segment = 0;
  double time = 0.0;
  while (source->next(frame)) {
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
    LocalisationResult r = system.localise(frame.image, ChannelOrder::kBGR, m, frame.index);
    time += m.dt;
    r.time = time;
    csv.stream() << r.frame << ',' << r.time << ',' << r.view.id << ',';
    number(r.view.error) << ',' << r.experience_id << ',';
    number(r.pose_cell_distance) << ',' << r.pose_cells.x << ',' << r.pose_cells.y << ','
                                 << r.pose_cells.th << ',' << r.map_x << ',' << r.map_y << ','
                                 << r.map_th << '\n';
    if (r.view.id >= 0) ++summary.recognised_frames;
    if (r.experience_id >= 0) ++summary.localised_frames;
    if (options.keep_results) summary.results.push_back(r);
    ++summary.frames;
    if (options.progress) progress.update(static_cast<long long>(summary.frames));
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (options.progress) progress.finish(static_cast<long long>(summary.frames));
  if (summary.frames == 0) throw InputError("the input holds no frames");
  motion.check_consumed(summary.frames);

  csv.commit();
  const nlohmann::json json = {{"map_store", options.map_store},
                               {"front_end", map.front_end()},
                               {"map_view_cells", summary.map_view_cells},
                               {"map_experiences", summary.map_experiences},
                               {"frames", summary.frames},
                               {"recognised_frames", summary.recognised_frames},
                               {"localised_frames", summary.localised_frames},
                               {"seconds", summary.seconds}};
  write_file_atomically((out / "localisation_summary.json").string(), json.dump(1) + "\n");
  folder.commit();
  return summary;
}

}  // namespace ratslam
