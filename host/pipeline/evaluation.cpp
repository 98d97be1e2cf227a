#include "pipeline/evaluation.hpp"

#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include "eval/eval_frames.hpp"
#include "eval/eval_frontend.hpp"
#include "eval/experience_loop_closures.hpp"
#include "eval/image_quality.hpp"
#include "eval/map_localisation.hpp"
#include "eval/perturbation.hpp"
#include "eval/result_warnings.hpp"
#include "eval/sequence_eval_frontend.hpp"
#include "eval/threshold_sweep.hpp"
#include "io/atomic_file.hpp"
#include "io/frame_source.hpp"
#include "io/output_folder.hpp"
#include "io/progress_bar.hpp"
#include "pipeline/sequence_runner.hpp"
#include "registry/frontend_registry.hpp"

namespace ratslam::eval {
namespace {

namespace fs = std::filesystem;

std::string safe_name(const std::string& s) {
  std::string out;
  for (char c : s)
    out +=
        (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  return out.empty() ? "config" : out;
}

std::string number(double v) {
  std::ostringstream out;
  out << std::setprecision(10) << v;
  return out.str();
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

void write_frames_csv(const std::vector<EvalFrame>& frames, const std::vector<ViewMatch>& matches,
                      const std::vector<FrameScore>& scores, const LoopGroundTruth& truth,
                      const std::string& path) {
  std::ostringstream out;
  out << "frame,segment,image,template_id,template_new,match_error,reference_frame,outcome,"
         "has_true_place\n";
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const ViewMatch& m = matches[f];
    out << f << "," << frames[f].origin.segment << ","
        << csv_field(frames[f].origin.folder + "/" + frames[f].origin.file) << "," << m.id << ","
        << (m.is_new ? 1 : 0) << "," << (std::isfinite(m.error) ? number(m.error) : "inf") << ","
        << scores[f].reference << "," << outcome_name(scores[f].outcome) << ","
        << (truth.has_true_place(f) ? 1 : 0) << "\n";
  }
  write_file_atomically(path, out.str());
}

void write_map_frames_csv(const std::vector<EvalFrame>& frames,
                          const std::vector<FrameResult>& results,
                          const MapLocalisationScores& scores, const std::string& path) {
  std::ostringstream out;
  out << "frame,segment,experience_id,maker_frame,placement\n";
  for (std::size_t f = 0; f < results.size(); ++f)
    out << f << "," << frames[f].origin.segment << "," << results[f].experience_id << ","
        << scores.maker[f] << "," << map_placement_name(scores.placement[f]) << "\n";
  write_file_atomically(path, out.str());
}

}  // namespace

void write_pr_csv(const std::vector<PrPoint>& curve, const std::string& path) {
  std::ostringstream out;
  out << "threshold,precision,recall,f1,true_matches,false_matches,positives,view_cells\n";
  for (const PrPoint& p : curve)
    out << number(p.threshold) << "," << number(p.precision) << "," << number(p.recall) << ","
        << number(p.f1) << "," << p.counts.true_matches << "," << p.counts.false_matches << ","
        << p.counts.positives << "," << p.counts.view_cells << "\n";
  write_file_atomically(path, out.str());
}

void write_recall_at_n_csv(const std::vector<RecallAtN>& recall, const std::string& path) {
  std::ostringstream out;
  out << "n,recall,hits,queries\n";
  for (const RecallAtN& r : recall)
    out << r.n << "," << number(r.recall()) << "," << r.hits << "," << r.queries << "\n";
  write_file_atomically(path, out.str());
}

namespace {

// One (front end, configuration) pair under evaluation; its front end encodes every frame once.
struct EvalEntry {
  EvalConfigResult result;
  SystemConfig config;
  std::unique_ptr<EvalFrontEnd> frontend;
  std::vector<std::size_t> ranks;  //!< first_correct_rank of each frame with a true place
};

// Every (front end, config) pair, each with a unique file-name stem.
std::vector<EvalEntry> make_entries(const EvalOptions& options) {
  const bool sequences = options.sequence_length > 0;
  std::vector<EvalEntry> entries;
  std::set<std::string> names;
  for (const std::string& fe : options.frontends) {
    for (const EvalConfiguration& c : options.configs) {
      EvalEntry e;
      e.config = c.config;
      if (sequences) {
        e.config.sequence.length = options.sequence_length;
        e.config.validate();
        e.frontend = make_sequence_eval_frontend(fe, e.config);
      } else {
        e.frontend = make_eval_frontend(fe, c.config);
      }
      e.result.frontend = fe;
      e.result.config = c.label;
      e.result.sequence_length = sequences ? options.sequence_length : 0;
      e.result.configured_threshold = e.frontend->configured_threshold();
      const std::string stem = safe_name((sequences ? e.frontend->name() : fe) + "_" + c.label);
      std::string name = stem;
      for (int k = 2; names.count(name); ++k) name = stem + "_" + std::to_string(k);
      names.insert(name);
      e.result.name = name;
      entries.push_back(std::move(e));
    }
  }
  return entries;
}

// Reads every frame once (perturbed from perturb_from_segment on), hands it to every front end
// (and, for a frame with a true place, ranks the earlier frames: Recall@N) and returns the
// frames' mean image quality.
ImageQualitySummary encode_frames(const std::vector<EvalFrame>& frames,
                                  const Perturbation& perturbation, const EvalOptions& options,
                                  const LoopGroundTruth& truth, std::vector<EvalEntry>& entries) {
  ImageQualitySummary quality;
  std::unique_ptr<FrameSource> source = open_eval_frames(frames);
  Frame frame;
  double cosine = 0.0;
  ProgressBar progress(options.progress ? static_cast<long long>(frames.size()) : 0, stderr);
  std::size_t encoded = 0;
  std::size_t segment = 0;
  while (source->next(frame)) {
    ++encoded;
    if (frame.segment != segment)  // as the full run's frame loop does
      for (EvalEntry& e : entries) e.frontend->begin_traversal();
    segment = frame.segment;
    if (options.progress) progress.update(static_cast<long long>(encoded));
    cv::Mat image = frame.image;
    if (!perturbation.empty() && frame.segment >= options.perturb_from_segment) {
      image = perturbation.apply(frame.image, frame.index);
      cosine += cosine_similarity(frame.image, image);
    } else {
      cosine += 1.0;
    }
    quality.entropy += image_entropy(image);
    quality.mean += pixel_mean(image);
    quality.variance += pixel_variance(image);
    for (EvalEntry& e : entries) {
      e.frontend->add_frame(image);
      const std::size_t f = encoded - 1;
      if (e.frontend->ranks() && truth.has_true_place(f))
        e.ranks.push_back(first_correct_rank(e.frontend->last_frame_distances(), f, truth));
    }
  }
  if (options.progress) progress.finish(static_cast<long long>(encoded));
  const double n = static_cast<double>(frames.size());
  quality.entropy /= n;
  quality.mean /= n;
  quality.variance /= n;
  quality.cosine_to_original = cosine / n;
  return quality;
}

// The threshold sweep of one entry: its curve, summary, Recall@N and warnings, pr_NAME.csv,
// recall_at_n_NAME.csv and frames_NAME.csv; returns the matches at the best threshold.
std::vector<ViewMatch> sweep_thresholds(EvalEntry& e, const std::vector<double>& thresholds,
                                        const std::vector<std::size_t>& recall_at,
                                        const std::vector<EvalFrame>& frames,
                                        const LoopGroundTruth& truth, const fs::path& out) {
  std::vector<PrPoint> curve(thresholds.size());
  tbb::parallel_for(std::size_t{0}, thresholds.size(), [&](std::size_t i) {
    curve[i] =
        make_pr_point(thresholds[i], score_matches(e.frontend->replay(thresholds[i]), truth));
  });
  e.result.curve = curve;
  e.result.summary = summarise_curve(curve);
  if (e.frontend->ranks()) {
    RecallAtNCounter counter(recall_at);
    for (std::size_t rank : e.ranks) counter.add(rank);
    e.result.recall_at_n = counter.result();
    std::string line;
    for (const RecallAtN& r : e.result.recall_at_n)
      line += fmt::format("{}R@{} {:.3f}", line.empty() ? "" : ", ", r.n, r.recall());
    spdlog::info("{}: {} ({} queries with a true place)", e.result.name, line,
                 e.result.recall_at_n.front().queries);
  }
  const PrSummary& s = e.result.summary;
  spdlog::info(
      "{}: best F1 {:.3f} (P {:.3f}, R {:.3f}) at threshold {:.4g}, recall at 100% precision "
      "{:.3f}, AUC {:.3f}, {} view cells",
      e.result.name, s.best_f1, s.precision_at_best_f1, s.recall_at_best_f1, s.threshold_at_best_f1,
      s.recall_at_100_precision, s.auc, s.view_cells);
  e.result.warnings = result_warnings(curve, s, frames.size());
  for (const std::string& w : e.result.warnings) spdlog::warn("{}: {}", e.result.name, w);
  write_pr_csv(curve, (out / ("pr_" + e.result.name + ".csv")).string());
  if (!e.result.recall_at_n.empty())
    write_recall_at_n_csv(e.result.recall_at_n,
                          (out / ("recall_at_n_" + e.result.name + ".csv")).string());

  std::vector<ViewMatch> best = e.frontend->replay(s.threshold_at_best_f1);
  std::vector<FrameScore> scores;
  score_matches(best, truth, &scores);
  write_frames_csv(frames, best, scores, truth,
                   (out / ("frames_" + e.result.name + ".csv")).string());
  return best;
}

// The full RatSLAM run of one entry at its best threshold (runs/NAME/): its experience-level
// loop closures. A run that fails leaves the view-cell figures standing, with the reason.
void run_full_map(EvalEntry& e, const std::vector<ViewMatch>& best,
                  const std::vector<EvalFrame>& frames, const Perturbation& perturbation,
                  const LoopGroundTruth& truth, const EvalOptions& options, const fs::path& out) {
  const double t = e.result.summary.threshold_at_best_f1;
  RunOptions run;
  run.out_dir = (out / "runs" / e.result.name).string();
  run.progress = false;
  run.backend = options.backend;
  run.backend_options = options.backend_options;
  // A recognised match less unique than the map's threshold for it ([sequence]
  // map_uniqueness_threshold*) is left to the front end: the run's views are those handed on,
  // the replay at t itself when neither map threshold lies above t.
  const sequence_matching::SequenceParams& sp = e.config.sequence;
  const bool map_asks_more = std::max(sp.map_threshold(false), sp.map_threshold(true)) > t;
  const std::vector<ViewMatch> expected =
      options.sequence_length > 0 && map_asks_more ? e.frontend->replay_handed_over(t) : best;
  try {
    const RunSummary rs = run_full_system(e.config, *e.frontend, t, options.sequence_length > 0,
                                          frames, run, perturbation, options.perturb_from_segment);
    for (std::size_t f = 0; f < rs.results.size(); ++f)
      if (rs.results[f].view.id != expected[f].id ||
          rs.results[f].view.is_new != expected[f].is_new)
        throw std::logic_error("the full run's view cells differ from the replay at frame " +
                               std::to_string(f));
    e.result.run_dir = "runs/" + e.result.name;
    e.result.experience_loops = score_experience_loop_closures(rs.results, truth);
    spdlog::info("{}: experience map closed {} true and {} false loops (P {:.3f}, R {:.3f})",
                 e.result.name, e.result.experience_loops->true_matches,
                 e.result.experience_loops->false_matches, e.result.experience_loops->precision(),
                 e.result.experience_loops->recall());
    std::vector<int> experience_of_frame;
    for (const FrameResult& r : rs.results) experience_of_frame.push_back(r.experience_id);
    e.result.map_localisation = score_map_localisation(experience_of_frame, truth);
    const MapLocalisationScores& m = *e.result.map_localisation;
    spdlog::info(
        "{}: of {} frames with a true place, {:.3f} on the map at the true place, {:.3f} at a "
        "wrong place, {:.3f} on a new experience (map precision {:.3f})",
        e.result.name, m.frames, m.localised_fraction(), m.wrong_fraction(), m.new_fraction(),
        m.precision());
    write_map_frames_csv(frames, rs.results, m,
                         (out / ("map_frames_" + e.result.name + ".csv")).string());
  } catch (const std::logic_error&) {
    throw;
  } catch (const std::exception& ex) {
    e.result.run_error = ex.what();
    spdlog::warn("{}: full run failed, no experience map: {}", e.result.name, ex.what());
  }
}

}  // namespace

EvalResult run_evaluation(const EvalOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (options.out_dir.empty()) throw std::invalid_argument("no output folder given");
  if (options.frontends.empty()) throw std::invalid_argument("no front end given");
  if (options.configs.empty()) throw std::invalid_argument("no configuration given");
  const std::vector<double> thresholds =
      !options.thresholds.empty()
          ? options.thresholds
          : parse_thresholds(options.sequence_length > 0 ? kDefaultSequenceThresholds
                                                         : kDefaultThresholds);
  const Perturbation perturbation = parse_perturbation(options.perturb);
  const std::vector<EvalFrame> frames = list_eval_frames(options.image_folders);
  std::vector<FrameOrigin> origins;
  origins.reserve(frames.size());
  for (const EvalFrame& f : frames) origins.push_back(f.origin);
  const LoopGroundTruth truth = LoopGroundTruth::load(
      options.ground_truth, origins, options.tolerance, options.min_gap, options.positive_radius);

  EvalResult result;
  result.frames = frames.size();
  result.positives = truth.positives();
  result.ground_truth_kind = truth.kind_name();
  result.tolerance = truth.tolerance();
  result.min_gap = truth.min_gap();
  result.perturbation = perturbation.describe();
  spdlog::info("{} frames, {} with a true place to close a loop onto ({} ground truth)",
               frames.size(), result.positives, result.ground_truth_kind);
  std::vector<EvalEntry> entries = make_entries(options);

  // After the front ends and configurations are checked, so that those errors come first.
  if (result.positives == 0)  // every figure would be 0 or 1 and mean nothing
    throw InputError(
        "no frame of the " + std::to_string(frames.size()) + " has a true place in " +
        options.ground_truth + " (" + result.ground_truth_kind + " ground truth, tolerance " +
        std::to_string(result.tolerance) + ")" +
        (truth.kind() == LoopGroundTruth::Kind::kTraversals && options.image_folders.size() < 2
             ? ": a traversal ground truth needs two or more --images traversals, the later "
               "ones closing onto the earlier"
             : ": nothing to evaluate"));
  if (options.recall_at.empty()) throw std::invalid_argument("no --recall-at value given");
  OutputFolder folder(
      options.out_dir,
      {"summary.json", "pr_*.csv", "recall_at_n_*.csv", "frames_*.csv", "map_frames_*.csv", "runs"},
      options.overwrite);
  const fs::path out = folder.path();
  result.image_quality = encode_frames(frames, perturbation, options, truth, entries);
  for (EvalEntry& e : entries) {
    const std::vector<ViewMatch> best =
        sweep_thresholds(e, thresholds, options.recall_at, frames, truth, out);
    if (options.full_runs) run_full_map(e, best, frames, perturbation, truth, options, out);
  }
  for (EvalEntry& e : entries) result.configs.push_back(std::move(e.result));
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_file_atomically((out / "summary.json").string(), eval_summary_json(result).dump(1) + "\n");
  folder.commit();
  return result;
}

RunSummary run_full_system(SystemConfig config, const EvalFrontEnd& fe, double t, bool sequences,
                           const std::vector<EvalFrame>& frames, RunOptions run,
                           const Perturbation& perturbation, std::size_t perturb_from_segment) {
  if (sequences)  // the sweep was over uniqueness; the front end keeps its own threshold
    config.sequence.uniqueness_threshold = t;
  else
    config.view.vt_match_threshold = t;
  SequenceInput input;
  input.frame_source = [&frames, &perturbation, perturb_from_segment] {
    return open_eval_frames(frames, perturbation, perturb_from_segment);
  };
  run.keep_results = true;
  run.make_view_cells = [&fe, t](const SystemConfig& c) { return fe.make_view_cells(c, t); };
  return run_sequence(config, input, run);
}

nlohmann::json eval_summary_json(const EvalResult& r) {
  nlohmann::json configs = nlohmann::json::array();
  for (const EvalConfigResult& c : r.configs) {
    nlohmann::json curve = nlohmann::json::array();
    for (const PrPoint& p : c.curve)
      curve.push_back({{"threshold", p.threshold},
                       {"precision", p.precision},
                       {"recall", p.recall},
                       {"f1", p.f1}});
    const PrSummary& s = c.summary;
    nlohmann::json j = {{"name", c.name},
                        {"best_f1", s.best_f1},
                        {"precision_at_best_f1", s.precision_at_best_f1},
                        {"recall_at_best_f1", s.recall_at_best_f1},
                        {"recall_at_100_precision", s.recall_at_100_precision},
                        {"auc", s.auc},
                        {"view_cells", s.view_cells},
                        {"curve", curve},
                        {"frontend", c.frontend},
                        {"config", c.config},
                        {"sequence_length", c.sequence_length},
                        {"threshold_at_best_f1", s.threshold_at_best_f1},
                        {"configured_threshold", c.configured_threshold},
                        {"run_dir", c.run_dir}};
    if (!c.recall_at_n.empty()) {
      nlohmann::json recall = nlohmann::json::array();
      for (const RecallAtN& at : c.recall_at_n)
        recall.push_back(
            {{"n", at.n}, {"recall", at.recall()}, {"hits", at.hits}, {"queries", at.queries}});
      j["recall_at_n"] = recall;
    }
    if (!c.run_error.empty()) j["run_error"] = c.run_error;
    if (!c.warnings.empty()) j["warnings"] = c.warnings;
    if (c.experience_loops) {  // beside the view-cell figures, from the full run's map
      const MatchCounts& x = *c.experience_loops;
      j["experience_precision"] = x.precision();
      j["experience_recall"] = x.recall();
      j["experience_loop_closures"] = {{"true", x.true_matches},
                                       {"false", x.false_matches},
                                       {"positives", x.positives},
                                       {"experiences", x.view_cells}};
    }
    if (c.map_localisation) {  // per frame with a true place: which experience it sits on
      const MapLocalisationScores& m = *c.map_localisation;
      j["map_localised"] = m.localised_fraction();
      j["map_wrong"] = m.wrong_fraction();
      j["map_new"] = m.new_fraction();
      j["map_precision"] = m.precision();
      j["map_frames"] = {{"scored", m.frames},
                         {"localised", m.localised},
                         {"wrong", m.wrong},
                         {"new", m.made_new}};
    }
    configs.push_back(j);
  }
  return {{"configs", configs},
          {"frames", r.frames},
          {"positives", r.positives},
          {"ground_truth",
           {{"kind", r.ground_truth_kind}, {"tolerance", r.tolerance}, {"min_gap", r.min_gap}}},
          {"perturbation", r.perturbation},
          {"image_quality",
           {{"entropy", r.image_quality.entropy},
            {"mean", r.image_quality.mean},
            {"variance", r.image_quality.variance},
            {"cosine_to_original", r.image_quality.cosine_to_original}}},
          {"seconds", r.seconds}};
}

}  // namespace ratslam::eval
