// One trial on the calibration set: encode (shared), match each part alone, sweep, score.
#include "tune/calibration.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "config/ini_config.hpp"
#include "eval/batch_match_scoring.hpp"
#include "io/frame_source.hpp"
#include "registry/frontend_registry.hpp"
#include "sequence_matching/batch_sequence_matcher.hpp"
#include "tune/sequence_calibration.hpp"

namespace ratslam::tune {
namespace {

namespace sm = sequence_matching;
using Clock = std::chrono::steady_clock;

// Both folders, images in parallel, one encoder per thread (an encoder keeps scratch buffers).
std::shared_ptr<const EncodedSet> encode_set(const CalibrationSet& set, const std::string& frontend,
                                             const SystemConfig& config) {
  auto encoded = std::make_shared<EncodedSet>();
  encoded->layout = sm::make_frame_descriptor_encoder(frontend, config)->layout();
  tbb::enumerable_thread_specific<std::unique_ptr<sm::FrameDescriptorEncoder>> encoders(
      [&] { return sm::make_frame_descriptor_encoder(frontend, config); });
  auto encode_all = [&](const std::vector<std::string>& images,
                        std::vector<sm::FrameDescriptor>& out) {
    out.resize(images.size());
    tbb::parallel_for(std::size_t{0}, images.size(), [&](std::size_t i) {
      const cv::Mat image = read_image(images[i]);
      try {
        out[i] = encoders.local()->encode(image, ChannelOrder::kBGR);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("cannot encode '" + images[i] + "': " + e.what());
      }
    });
  };
  encode_all(set.reference_images, encoded->references);
  encode_all(set.query_images, encoded->queries);
  return encoded;
}

}  // namespace

std::size_t CalibrationSet::choose_queries() const {
  if (one_sequence()) {
    if (choose_frames == 0 || choose_frames >= query_images.size())
      throw std::invalid_argument("tune: the one-sequence split (" + std::to_string(choose_frames) +
                                  " of " + std::to_string(query_images.size()) +
                                  " frames choose) leaves one part empty");
    return choose_frames;
  }
  if (!(split > 0.0 && split < 1.0))
    throw std::invalid_argument("tune: the split must lie strictly between 0 and 1, not " +
                                std::to_string(split));
  const auto m =
      static_cast<std::size_t>(std::floor(split * static_cast<double>(query_images.size())));
  if (m == 0 || m >= query_images.size())
    throw std::invalid_argument("tune: a split of " + std::to_string(split) + " of " +
                                std::to_string(query_images.size()) +
                                " queries leaves one part empty");
  return m;
}

std::string encoding_key(const std::string& frontend, const SystemConfig& config) {
  std::string key = frontend;
  for (const ConfigEntry& e : config_entries(config)) {
    // What a frame's descriptor cannot depend on: the sequence search, visual odometry, the pose
    // cells, the experience map and its solver (a map-key axis of --objective map then shares
    // one encoding).
    const bool map_only =
        e.section == "ratslam" &&
        (e.key.rfind("pc_", 0) == 0 || e.key.rfind("exp_", 0) == 0 || e.key.rfind("map_", 0) == 0);
    if (e.section != "sequence" && e.section != "visual_odometry" && !map_only)
      key += "|" + e.section + "." + e.key + "=" + e.value;
  }
  return key;
}

std::shared_ptr<const EncodedSet> EncodingCache::get(const CalibrationSet& set,
                                                     const std::string& frontend,
                                                     const SystemConfig& config) {
  const std::string key = encoding_key(frontend, config);
  std::shared_ptr<std::once_flag> once;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    auto& slot = once_[key];
    if (!slot) slot = std::make_shared<std::once_flag>();
    once = slot;
  }
  // The first trial with this key encodes; the others wait for it (an exception lets the next
  // caller try again, as call_once does).
  std::call_once(*once, [&] {
    // Isolated: while its images are encoded this thread runs none of the caller's other tasks
    // (one of which could be a trial waiting on this very once_flag).
    std::shared_ptr<const EncodedSet> encoded;
    tbb::this_task_arena::isolate([&] { encoded = encode_set(set, frontend, config); });
    const std::lock_guard<std::mutex> lock(mutex_);
    done_[key] = std::move(encoded);
  });
  const std::lock_guard<std::mutex> lock(mutex_);
  return done_.at(key);
}

PartScores score_part(const EncodedSet& encoded, std::size_t first_query, std::size_t queries,
                      const SystemConfig& config, const CalibrationSet& set,
                      const double* fixed_threshold, const std::vector<double>* grid) {
  const std::size_t n = encoded.references.size();
  std::shared_ptr<engine::ComputeBackend> backend(
      engine::create_backend(engine::BackendKind::kCpu));
  sm::BatchSequenceMatcher matcher(encoded.layout, backend, config.sequence.search_params());
  matcher.set_start_length(config.sequence.start_length);
  matcher.add_references(encoded.references);
  const std::vector<sm::FrameDescriptor> part(
      encoded.queries.begin() + static_cast<std::ptrdiff_t>(first_query),
      encoded.queries.begin() + static_cast<std::ptrdiff_t>(first_query + queries));
  std::vector<sm::SequenceMatch> matches = matcher.match(part, nullptr);
  // The first skip_queries are the sequences' history only (CalibrationSet::skip_queries).
  const std::size_t skip = std::min(set.skip_queries, queries);
  matches.erase(matches.begin(), matches.begin() + static_cast<std::ptrdiff_t>(skip));
  const std::vector<std::string> images(
      set.query_images.begin() + static_cast<std::ptrdiff_t>(first_query + skip),
      set.query_images.begin() + static_cast<std::ptrdiff_t>(first_query + queries));
  const eval::LoopGroundTruth truth =
      sm::load_batch_ground_truth(set.ground_truth, set.reference_images, images, set.tolerance);
  std::vector<double> thresholds = grid ? *grid : sm::exact_uniqueness_thresholds(matches);
  if (thresholds.empty()) thresholds = {config.sequence.uniqueness_threshold};
  PartScores s;
  s.queries = queries - skip;
  s.curve = sm::sweep_uniqueness(matches, truth, n, thresholds);
  s.summary = eval::summarise_curve(s.curve);
  if (fixed_threshold)
    s.at_fixed_threshold = eval::make_pr_point(
        *fixed_threshold, sm::score_batch_matches(matches, truth, n, *fixed_threshold));
  return s;
}

Trial trial_on(const Trial& trial, const CalibrationSet& set) {
  Trial t = trial;
  t.settings.insert(t.settings.end(), set.fixed.begin(), set.fixed.end());
  return t;
}

TrialSetup set_up_trial(const Trial& trial, const CalibrationSet& set, const SystemConfig& base,
                        const std::string& default_frontend) {
  const Trial t = trial_on(trial, set);
  TrialSetup s;
  s.result.index = trial.index;
  s.result.label = trial.label();
  s.result.frontend = t.frontend(default_frontend);
  s.config = t.config(base);  // validated, exclude_recent already at least L
  return s;
}

TrialResult run_trial(const CalibrationSet& set, const Trial& trial, const SystemConfig& base,
                      const std::string& default_frontend, EncodingCache* cache,
                      const std::vector<double>* thresholds) {
  if (set.one_sequence()) return run_sequence_trial(set, trial, base, default_frontend);
  const auto start = Clock::now();
  auto [r, config] = set_up_trial(trial, set, base, default_frontend);
  const std::size_t m = set.choose_queries();
  try {
    // Each part must hold a whole sequence, and the window must fit the references.
    sm::BatchSequenceMatcher::check_fits(config.sequence.search_params(),
                                         set.reference_images.size(), m);
    sm::BatchSequenceMatcher::check_fits(config.sequence.search_params(),
                                         set.reference_images.size(), set.query_images.size() - m);
  } catch (const std::invalid_argument& e) {
    r.error = e.what();
    return r;
  }
  EncodingCache own;
  const std::shared_ptr<const EncodedSet> encoded =
      (cache ? *cache : own).get(set, r.frontend, config);
  r.choose = score_part(*encoded, 0, m, config, set, nullptr, thresholds);
  // The report part also at the threshold the choose part picked: the honest figure.
  const double chosen = r.choose.summary.threshold_at_best_f1;
  r.report = score_part(*encoded, m, set.query_images.size() - m, config, set, &chosen, thresholds);
  r.report_at_chosen_threshold = r.report.at_fixed_threshold;
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

std::vector<TrialResult> run_trials(const CalibrationSet& set, const std::vector<Trial>& trials,
                                    const SystemConfig& base, const std::string& default_frontend,
                                    const std::vector<double>* thresholds) {
  EncodingCache cache;
  // Every distinct encoding first (pairs only: a one-sequence trial runs the online view cells,
  // which encode as they go), one after another (each on all cores): a trial task that
  // waited inside another's encoding would hold its thread idle, or, stolen by the encoding
  // thread itself, wait on its own call_once.
  if (!set.one_sequence())
    for (const Trial& t : trials) {
      try {
        const TrialSetup setup = set_up_trial(t, set, base, default_frontend);
        cache.get(set, setup.result.frontend, setup.config);
      } catch (const ConfigError&) {
        // run_trial reports it for that trial
      }
    }
  std::vector<TrialResult> results(trials.size());
  tbb::parallel_for(std::size_t{0}, trials.size(), [&](std::size_t i) {
    results[i] = run_trial(set, trials[i], base, default_frontend, &cache, thresholds);
  });
  return results;
}

}  // namespace ratslam::tune
