#include "pipeline/localise_runner.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/frame_source.hpp"
#include "io/output_folder.hpp"
#include "pipeline/frame_loop.hpp"
#include "pipeline/localisation_csv_sink.hpp"
#include "pipeline/motion_source.hpp"
#include "store/map_store.hpp"

namespace ratslam {
namespace {

// What localisation_summary.json counts frame by frame.
class LocaliseTally final : public FrameSink {
 public:
  LocaliseTally(LocaliseSummary& summary, bool keep_results)
      : summary_(summary), keep_(keep_results) {}
  void add(const FrameEvent& event) override {
    const LocalisationResult& r = *event.localised;
    if (r.view.id >= 0) ++summary_.recognised_frames;
    if (r.experience_id >= 0) ++summary_.localised_frames;
    if (keep_) summary_.results.push_back(r);
    ++summary_.frames;
  }

 private:
  LocaliseSummary& summary_;
  bool keep_;
};

}  // namespace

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
  LocalisationCsvSink csv((out / "localisation.csv").string());
  LocaliseTally tally(summary, options.keep_results);
  const std::unique_ptr<FrameSink> live_view =
      options.make_live_view ? options.make_live_view() : nullptr;
  const std::unique_ptr<FrameSink> topics =
      options.make_topic_publisher ? options.make_topic_publisher() : nullptr;
  std::vector<FrameSink*> sinks = {&tally};
  if (live_view) sinks.push_back(live_view.get());
  if (topics) sinks.push_back(topics.get());
  sinks.push_back(&csv);
  FrameLoopOptions loop;
  loop.mode = FrameLoopMode::kLocalise;
  loop.progress = options.progress;
  summary.seconds = run_frame_loop(*source, motion, system, config, sinks, loop).seconds;
  summary.live_input = source->live_counts();
  if (const std::string report = source->report(); !report.empty())
    spdlog::info("{} frames; {}", summary.frames, report);
  if (summary.frames == 0) throw InputError("the input holds no frames");
  motion.check_consumed(summary.frames);

  for (FrameSink* sink : sinks) sink->finish(system, out);
  nlohmann::json json = {{"map_store", options.map_store},
                         {"front_end", map.front_end()},
                         {"map_view_cells", summary.map_view_cells},
                         {"map_experiences", summary.map_experiences},
                         {"frames", summary.frames},
                         {"recognised_frames", summary.recognised_frames},
                         {"localised_frames", summary.localised_frames},
                         {"seconds", summary.seconds}};
  if (!summary.live_input.empty()) json["live_input"] = summary.live_input;
  write_file_atomically((out / "localisation_summary.json").string(), json.dump(1) + "\n");
  folder.commit();
  return summary;
}

}  // namespace ratslam
