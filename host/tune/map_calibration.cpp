// A trial's map: the full RatSLAM run of each part, scored per frame.
#include "tune/map_calibration.hpp"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "config/ini_config.hpp"
#include "eval/batch_match_scoring.hpp"
#include "eval/eval_frames.hpp"
#include "eval/map_localisation.hpp"
#include "pipeline/evaluation.hpp"
#include "registry/frontend_registry.hpp"
#include "tune/sequence_calibration.hpp"

namespace ratslam::tune {
namespace {

namespace fs = std::filesystem;

// run_sequence writes its outputs into a folder; a trial keeps none of them.
class ScratchFolder {
 public:
  ScratchFolder() {
    static std::atomic<unsigned long long> next{0};
    path_ = fs::temp_directory_path() /
            ("ratslam-tune-map-" + std::to_string(::getpid()) + "-" + std::to_string(next++));
  }
  ~ScratchFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::vector<eval::EvalFrame> frames_of(const std::vector<std::string>& images, std::size_t segment,
                                       std::vector<eval::EvalFrame> frames = {}) {
  for (const std::string& image : images) {
    const fs::path p(image);
    frames.push_back(
        {image, {segment, p.parent_path().filename().string(), p.filename().string()}});
  }
  return frames;
}

// The experience each frame sits on after eval's full run over `frames` (without its outputs):
// the trial's front end as sequence view cells at `threshold`.
std::vector<int> run_map(const SystemConfig& config, const std::string& frontend,
                         const std::vector<eval::EvalFrame>& frames, double threshold) {
  const std::unique_ptr<eval::EvalFrontEnd> fe =
      eval::make_sequence_eval_frontend(frontend, config);
  const ScratchFolder scratch;
  RunOptions run;
  run.out_dir = scratch.path().string();
  run.progress = false;
  run.quiet = true;  // one line per run would bury the trials' own
  run.plots = false;
  run.front_end = frontend;
  const RunSummary rs = eval::run_full_system(config, *fe, threshold, true, frames, run);
  std::vector<int> experiences;
  experiences.reserve(rs.results.size());
  for (const FrameResult& r : rs.results) experiences.push_back(r.experience_id);
  return experiences;
}

// Pairs: the references, then queries first .. first+queries-1 as the next traversal; scored from
// the part's skip_queries-th query on (CalibrationSet::skip_queries).
MapCounts pair_part_map(const CalibrationSet& set, const SystemConfig& config,
                        const std::string& frontend, double threshold, std::size_t first,
                        std::size_t queries) {
  const std::vector<std::string> part(
      set.query_images.begin() + static_cast<std::ptrdiff_t>(first),
      set.query_images.begin() + static_cast<std::ptrdiff_t>(first + queries));
  const eval::LoopGroundTruth truth = sequence_matching::load_batch_ground_truth(
      set.ground_truth, set.reference_images, part, set.tolerance);
  const std::vector<int> experiences =
      run_map(config, frontend, frames_of(part, 1, frames_of(set.reference_images, 0)), threshold);
  const std::size_t refs = set.reference_images.size();
  return eval::score_map_localisation(experiences, truth)
      .counts_of(refs + std::min(set.skip_queries, queries), refs + queries);
}

}  // namespace

void TuneObjective::validate() const {
  if (!(min_map_precision >= 0.0 && min_map_precision <= 1.0))
    throw std::invalid_argument("tune: the map precision to reach must lie in [0, 1], not " +
                                std::to_string(min_map_precision));
  if (map && worst_set)
    throw std::invalid_argument(
        "tune: the worst-set pick reads the view cells' F1; it does not combine with the map "
        "objective");
}

TuneObjective make_tune_objective(const std::string& objective, double min_map_precision,
                                  const std::string& pick) {
  if (objective != "view" && objective != "map")
    throw std::invalid_argument("tune: the objective is 'view' or 'map', not '" + objective + "'");
  if (pick != "pooled" && pick != "worst-set")
    throw std::invalid_argument("tune: the pick is 'pooled' or 'worst-set', not '" + pick + "'");
  TuneObjective o;
  o.map = objective == "map";
  o.min_map_precision = min_map_precision;
  o.worst_set = pick == "worst-set";
  o.validate();
  return o;
}

void score_trial_map(const CalibrationSet& set, const SystemConfig& config, double threshold,
                     TrialResult& r) {
  try {
    if (set.one_sequence()) {
      const eval::LoopGroundTruth truth = sequence_ground_truth(set);
      const eval::MapLocalisationScores s = eval::score_map_localisation(
          run_map(config, r.frontend, frames_of(set.query_images, 0), threshold), truth);
      const std::size_t c = set.choose_queries();
      r.choose_map = s.counts_of(0, c);
      r.report_map = s.counts_of(c, set.query_images.size());
    } else {
      const std::size_t m = set.choose_queries();
      r.choose_map = pair_part_map(set, config, r.frontend, threshold, 0, m);
      r.report_map =
          pair_part_map(set, config, r.frontend, threshold, m, set.query_images.size() - m);
    }
  } catch (const ConfigError& e) {
    r.error = std::string("map run: ") + e.what();
  } catch (const std::invalid_argument& e) {
    r.error = std::string("map run: ") + e.what();
  }
  if (!r.error.empty()) {
    r.choose_map.reset();
    r.report_map.reset();
  }
}

}  // namespace ratslam::tune
