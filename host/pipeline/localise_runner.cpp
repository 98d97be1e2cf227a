#include "pipeline/localise_runner.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "eval/eval_frames.hpp"
#include "eval/ground_truth.hpp"
#include "eval/map_localisation.hpp"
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

// The ground truth over the map's frames followed by the localised ones (a later traversal),
// and the experience each of the map's frames was on; checked before any frame is localised.
struct LocaliseGroundTruth {
  eval::LoopGroundTruth truth;
  std::vector<int> map_experiences;  // per stored frame
};

std::optional<LocaliseGroundTruth> load_localise_ground_truth(const store::MapStore& map,
                                                              const SequenceInput& input,
                                                              const LocaliseOptions& options) {
  if (options.ground_truth.empty()) return std::nullopt;
  if (options.map_image_folders.empty())
    throw std::invalid_argument(
        "--ground-truth needs --map-images: the folders the map was made from, in order");
  if (input.image_folders.empty())
    throw std::invalid_argument("--ground-truth needs the localised frames as --images folders");
  const std::vector<store::StoredFrame> stored = map.load_frames();
  const std::vector<eval::EvalFrame> made = eval::list_eval_frames(options.map_image_folders);
  if (made.size() != stored.size())
    throw std::invalid_argument("--map-images list " + std::to_string(made.size()) +
                                " frames, the map store holds " + std::to_string(stored.size()));
  std::vector<eval::FrameOrigin> origins;
  std::vector<int> map_experiences;
  for (std::size_t f = 0; f < made.size(); ++f) {
    if (made[f].origin.file != stored[f].name)
      throw std::invalid_argument("--map-images frame " + std::to_string(f) + " is " +
                                  made[f].origin.file + ", the map store's " + stored[f].name);
    origins.push_back(made[f].origin);
    map_experiences.push_back(stored[f].result.experience_id);
  }
  for (const eval::EvalFrame& f : eval::list_eval_frames(input.image_folders)) {
    eval::FrameOrigin o = f.origin;
    o.segment += options.map_image_folders.size();  // after the map's traversals
    origins.push_back(o);
  }
  return LocaliseGroundTruth{eval::LoopGroundTruth::load(options.ground_truth, origins,
                                                         options.tolerance, options.min_gap),
                             std::move(map_experiences)};
}

// The localised frames' map-level scores (the map's own frames are not scored).
void score_localisation(const LocaliseGroundTruth& g, LocaliseSummary& summary) {
  std::vector<int> experiences = g.map_experiences;
  for (const LocalisationResult& r : summary.results) experiences.push_back(r.experience_id);
  if (experiences.size() != g.truth.frames())
    throw std::invalid_argument("the ground truth covers " + std::to_string(g.truth.frames()) +
                                " frames, the map and the localised sequence " +
                                std::to_string(experiences.size()));
  const eval::MapLocalisationScores s = eval::score_map_localisation(experiences, g.truth);
  for (std::size_t f = g.map_experiences.size(); f < experiences.size(); ++f) {
    if (s.placement[f] == eval::MapPlacement::kNotScored) continue;
    ++summary.map_scored;
    summary.map_localised += s.placement[f] == eval::MapPlacement::kLocalised;
    summary.map_wrong += s.placement[f] == eval::MapPlacement::kWrong;
  }
}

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

  const std::optional<LocaliseGroundTruth> truth = load_localise_ground_truth(map, input, options);
  std::unique_ptr<FrameSource> source = open_frame_source(input);
  MotionSource motion = open_motion_source(config, input, *source);

  OutputFolder folder(options.out_dir, {"localisation.csv", "localisation_summary.json"},
                      options.overwrite);
  const fs::path out = folder.path();
  LocalisationCsvSink csv((out / "localisation.csv").string());
  LocaliseTally tally(summary, options.keep_results || truth);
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
  if (truth) score_localisation(*truth, summary);
  nlohmann::json json = {{"map_store", options.map_store},
                         {"front_end", map.front_end()},
                         {"map_view_cells", summary.map_view_cells},
                         {"map_experiences", summary.map_experiences},
                         {"frames", summary.frames},
                         {"recognised_frames", summary.recognised_frames},
                         {"localised_frames", summary.localised_frames},
                         {"seconds", summary.seconds}};
  if (truth) {
    const std::size_t n = summary.map_scored;
    auto fraction = [n](std::size_t k) { return n ? static_cast<double>(k) / n : 0.0; };
    const std::size_t placed = summary.map_localised + summary.map_wrong;
    json["map_localised"] = fraction(summary.map_localised);
    json["map_wrong"] = fraction(summary.map_wrong);
    json["map_new"] = fraction(n - placed);
    json["map_precision"] = placed ? static_cast<double>(summary.map_localised) / placed : 1.0;
    json["map_frames"] = {
        {"scored", n}, {"localised", summary.map_localised}, {"wrong", summary.map_wrong}};
    spdlog::info(
        "of {} frames with a true place, {:.3f} on the map at the true place, {:.3f} at "
        "a wrong place, {:.3f} on none",
        n, fraction(summary.map_localised), fraction(summary.map_wrong), fraction(n - placed));
  }
  if (!options.keep_results) summary.results.clear();
  if (!summary.live_input.empty()) json["live_input"] = summary.live_input;
  write_file_atomically((out / "localisation_summary.json").string(), json.dump(1) + "\n");
  folder.commit();
  return summary;
}

}  // namespace ratslam
