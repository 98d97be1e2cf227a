// `ratslam match`: batch sequence matching (SeqSLAM-style) of a query traversal against a
// reference traversal (host/sequence_matching/batch_sequence_matcher.hpp), with precision-recall
// over a uniqueness sweep when ground truth is given (the same summary.json and pr_NAME.csv as
// `ratslam eval`, so `ratslam report` renders it).
//
// Outputs in --out, all written at the end and atomically, so a failed match leaves none:
//   matches.csv            query,reference,score,uniqueness,matched,second_reference
//                          (reference -1: no decision, the first L-1 queries)
//   difference_matrix.png  the distance matrix, queries down, references across, declared
//                          matches as dots (green true, red false with ground truth)
//   summary.json           counts, the [sequence] settings, stage timings; with --ground-truth
//                          eval's "configs" entry (best F1, recall at 100 % precision, AUC, curve)
//   pr_NAME.csv            with --ground-truth: the uniqueness sweep, eval's format
//   recall_at_n_NAME.csv   with --ground-truth: Recall@N, each query's references ranked by
//                          sequence score (eval's format)
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/backend_option.hpp"
#include "cli/commands.hpp"
#include "cli/config_options.hpp"
#include "cli/output_option.hpp"
#include "cli/recall_at_columns.hpp"
#include "config/ini_config.hpp"
#include "eval/batch_match_scoring.hpp"
#include "eval/recall_at_n.hpp"
#include "eval/threshold_sweep.hpp"
#include "io/atomic_file.hpp"
#include "io/frame_source.hpp"
#include "io/output_folder.hpp"
#include "io/progress_bar.hpp"
#include "pipeline/evaluation.hpp"
#include "registry/frontend_registry.hpp"
#include "sequence_matching/batch_difference_image.hpp"
#include "sequence_matching/batch_sequence_matcher.hpp"
#include "sequence_matching/frame_descriptor_encoder.hpp"

namespace ratslam::cli {
namespace {

namespace fs = std::filesystem;
namespace sm = sequence_matching;
using Clock = std::chrono::steady_clock;

//! The sequence length when neither --sequence nor the config's [sequence] length sets one.
constexpr int kDefaultSequenceLength = 10;
//! The preset used without --config or --preset: it has no pixel crop, so any image size works.
constexpr const char* kDefaultPreset = "general";

struct MatchArguments {
  std::string reference_dir, query_dir, out_dir, ground_truth;
  long long tolerance = -1;
  std::string frontend = "raw";
  int sequence_length = 0;  // 0: the config's [sequence] length, else kDefaultSequenceLength
  std::string thresholds;
  ConfigChoice config;
  bool overwrite = false;
  BackendChoice backend;
  bool no_progress = false;
  std::string recall_at = eval::kDefaultRecallAt;
  double positive_radius = eval::kDefaultPositiveRadius;
};

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream out;
  out << std::setprecision(9) << v;
  return out.str();
}

std::string size_text(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

bool full_image_crop(const ViewTemplateParams& v) {
  return v.image_crop_x_min == 0 && v.image_crop_x_max == -1 && v.image_crop_y_min == 0 &&
         v.image_crop_y_max == -1;
}

// Reference and query images must give comparable descriptors: the same size, or (with no
// pixel crop, so the block averages cover the same field of view) the same aspect ratio, as
// Gardens Point's 960x540 days and 640x360 night.
void check_compatible_sizes(const std::string& reference_image, const cv::Mat& reference,
                            const std::string& query_image, const cv::Mat& query,
                            const SystemConfig& config) {
  if (reference.size() == query.size()) return;
  const double a = static_cast<double>(reference.cols) / reference.rows;
  const double b = static_cast<double>(query.cols) / query.rows;
  if (full_image_crop(config.view) && std::abs(a - b) <= 0.01 * a) {
    spdlog::info(
        "reference images {} and query images {} differ in size but not in shape: both "
        "are block-averaged to the same template",
        size_text(reference), size_text(query));
    return;
  }
  throw InputError("reference and query images differ in size: " + size_text(reference) + " ('" +
                   reference_image + "') against " + size_text(query) + " ('" + query_image + "')" +
                   (full_image_crop(config.view)
                        ? std::string(" and in aspect ratio")
                        : std::string(" and the config crops pixels ([ratslam] image_crop_*)")));
}

// Every image of one folder decoded and encoded in order; all must have the first one's size.
std::vector<sm::FrameDescriptor> encode_folder(const std::vector<std::string>& images,
                                               const sm::FrameDescriptorEncoder& encoder,
                                               ProgressBar* bar, long long* done) {
  std::vector<sm::FrameDescriptor> out;
  out.reserve(images.size());
  cv::Size size;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const cv::Mat image = read_image(images[i]);
    if (i == 0) size = image.size();
    if (image.size() != size)
      throw InputError("image '" + images[i] + "' is " + size_text(image) + ", but '" + images[0] +
                       "' in the same folder is " + std::to_string(size.width) + "x" +
                       std::to_string(size.height));
    try {
      out.push_back(encoder.encode(image, ChannelOrder::kBGR));
    } catch (const std::invalid_argument& e) {
      throw InputError("cannot encode '" + images[i] + "': " + e.what());
    }
    if (bar) bar->update(++*done);
  }
  return out;
}

SystemConfig resolve_config(const MatchArguments& args, std::string* label) {
  LabelledConfig chosen = args.config.resolve_one(kDefaultPreset);
  *label = chosen.label;
  SystemConfig& config = chosen.config;
  sm::SequenceParams& s = config.sequence;
  if (args.sequence_length > 0) s.length = args.sequence_length;
  if (s.length == 0) s.length = kDefaultSequenceLength;
  // exclude_recent is for online matching within one traversal; batch matching has two.
  s.exclude_recent = std::max(s.exclude_recent, s.length);
  s.validate();  // ParameterError names the key
  return config;
}

std::string safe_name(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  return s;
}

std::string matches_csv(const std::vector<sm::SequenceMatch>& matches, double threshold) {
  std::ostringstream out;
  out << "query,reference,score,uniqueness,matched,second_reference\n";
  for (std::size_t q = 0; q < matches.size(); ++q) {
    const sm::SequenceMatch& m = matches[q];
    out << q << "," << m.reference << "," << number(m.score) << "," << number(m.uniqueness) << ","
        << (m.declared(threshold) ? 1 : 0) << "," << m.second_end << "\n";
  }
  return out.str();
}

struct MatchInputs {
  std::vector<std::string> reference_images, query_images;
  std::unique_ptr<eval::LoopGroundTruth> truth;  //!< none without --ground-truth
  std::vector<double> thresholds;                //!< --thresholds; empty: none given
  std::vector<std::size_t> recall_at;            //!< --recall-at
};

// The two folders' images, the ground truth and the thresholds, checked before the work (sizes,
// the search's fit, the truth file, the list), so a wrong input fails at once.
MatchInputs read_match_inputs(const MatchArguments& args, const SystemConfig& config) {
  MatchInputs in;
  if (!args.thresholds.empty()) in.thresholds = eval::parse_thresholds(args.thresholds);
  in.recall_at = eval::parse_recall_at(args.recall_at);
  in.reference_images = list_image_folder(args.reference_dir);
  in.query_images = list_image_folder(args.query_dir);
  sm::BatchSequenceMatcher::check_fits(config.sequence.search_params(), in.reference_images.size(),
                                       in.query_images.size());
  check_compatible_sizes(in.reference_images[0], read_image(in.reference_images[0]),
                         in.query_images[0], read_image(in.query_images[0]), config);
  if (!args.ground_truth.empty())
    in.truth = std::make_unique<eval::LoopGroundTruth>(
        sm::load_batch_ground_truth(args.ground_truth, in.reference_images, in.query_images,
                                    args.tolerance, args.positive_radius));
  return in;
}

struct EncodedFolders {
  std::vector<sm::FrameDescriptor> references, queries;
  double seconds = 0.0;
};

// Decodes and encodes every image of both folders, behind one progress bar when asked for.
EncodedFolders encode_folders(const std::vector<std::string>& reference_images,
                              const std::vector<std::string>& query_images,
                              const sm::FrameDescriptorEncoder& encoder, bool progress) {
  const auto start = Clock::now();
  std::unique_ptr<ProgressBar> bar;
  long long done = 0;
  if (progress)
    bar = std::make_unique<ProgressBar>(
        static_cast<long long>(reference_images.size() + query_images.size()));
  EncodedFolders encoded;
  encoded.references = encode_folder(reference_images, encoder, bar.get(), &done);
  encoded.queries = encode_folder(query_images, encoder, bar.get(), &done);
  if (bar) bar->finish(done);
  encoded.seconds = seconds_since(start);
  return encoded;
}

struct MatchedQueries {
  std::vector<sm::SequenceMatch> matches;
  //! With ground truth: first_correct_rank of every query (kNoCorrectCandidate: not searched).
  std::vector<std::size_t> ranks;
  double seconds = 0.0;  //!< matching in all
  sm::BatchMatchTimings timings;
};

// The difference matrix in tiles (its rows drawn into `image`) and every query's sequence
// search (with ground truth, its references ranked by score), behind a progress bar when asked.
MatchedQueries match_queries(const sm::DescriptorLayout& layout,
                             std::shared_ptr<engine::ComputeBackend> backend,
                             const sm::SequenceParams& sequence, const EncodedFolders& encoded,
                             sm::BatchDifferenceImage& image, const eval::LoopGroundTruth* truth,
                             bool progress) {
  const auto start = Clock::now();
  sm::BatchSequenceMatcher matcher(layout, std::move(backend), sequence.search_params());
  matcher.set_start_length(sequence.start_length);
  matcher.add_references(encoded.references);
  std::unique_ptr<ProgressBar> bar;
  if (progress) bar = std::make_unique<ProgressBar>(static_cast<long long>(encoded.queries.size()));
  MatchedQueries matched;
  const std::size_t references = encoded.references.size();
  matched.ranks.assign(encoded.queries.size(), eval::kNoCorrectCandidate);
  sm::EndScoresSink rank;
  if (truth)
    rank = [&](std::size_t q, const std::vector<float>& scores) {
      if (truth->has_true_place(references + q))
        matched.ranks[q] = eval::first_correct_rank(scores, references + q, *truth);
    };
  matched.matches = matcher.match(
      encoded.queries,
      [&image](std::size_t first, const float* rows, std::size_t count) {
        image.add_rows(first, rows, count);
      },
      [&bar](std::size_t n) {
        if (bar) bar->update(static_cast<long long>(n));
      },
      rank);
  if (bar) bar->finish(static_cast<long long>(encoded.queries.size()));
  matched.seconds = seconds_since(start);
  matched.timings = matcher.timings();
  return matched;
}

// The uniqueness sweep of `matches` against `truth` (none: a result without configurations) as
// configuration `c` (its name, front end and config given); no thresholds given: the exact ones
// of the matches, else the configured one.
eval::EvalResult sweep_against_truth(const std::vector<sm::SequenceMatch>& matches,
                                     const std::vector<std::size_t>& ranks,
                                     const std::vector<std::size_t>& recall_at,
                                     const eval::LoopGroundTruth* truth, std::size_t references,
                                     std::vector<double> thresholds, const sm::SequenceParams& seq,
                                     eval::EvalConfigResult c) {
  eval::EvalResult result;
  if (!truth) return result;
  if (thresholds.empty()) thresholds = sm::exact_uniqueness_thresholds(matches);
  if (thresholds.empty()) thresholds = {seq.uniqueness_threshold};
  c.configured_threshold = seq.uniqueness_threshold;
  c.curve = sm::sweep_uniqueness(matches, *truth, references, thresholds);
  c.summary = eval::summarise_curve(c.curve);
  eval::RecallAtNCounter counter(recall_at);
  for (std::size_t q = 0; q < ranks.size(); ++q)
    if (truth->has_true_place(references + q)) counter.add(ranks[q]);
  c.recall_at_n = counter.result();
  result.positives = truth->positives();
  result.ground_truth_kind = truth->kind_name();
  result.tolerance = truth->tolerance();
  result.configs.push_back(std::move(c));
  return result;
}

// The difference image's dots: one per declared match, true or false when there is ground truth.
std::vector<sm::BatchDifferenceImage::Dot> declared_dots(
    const std::vector<sm::SequenceMatch>& matches, const eval::LoopGroundTruth* truth,
    std::size_t references, double threshold) {
  std::vector<sm::BatchDifferenceImage::Dot> dots;
  for (std::size_t q = 0; q < matches.size(); ++q) {
    if (!matches[q].declared(threshold)) continue;
    sm::BatchDifferenceImage::Dot d;
    d.query = q;
    d.reference = static_cast<std::size_t>(matches[q].reference);
    if (truth)
      d.kind = sm::batch_match_correct(*truth, references, q, d.reference)
                   ? sm::BatchDifferenceImage::Dot::Kind::kTrue
                   : sm::BatchDifferenceImage::Dot::Kind::kFalse;
    dots.push_back(d);
  }
  return dots;
}

struct Decisions {
  std::size_t decided = 0;   //!< queries the search decided
  std::size_t declared = 0;  //!< of those, matches at uniqueness >= the threshold
};

Decisions count_decisions(const std::vector<sm::SequenceMatch>& matches, double threshold) {
  Decisions d;
  for (const sm::SequenceMatch& m : matches) {
    d.decided += m.decided() ? 1 : 0;
    d.declared += m.declared(threshold) ? 1 : 0;
  }
  return d;
}

// What summary.json says of the match beyond eval's keys: inputs, counts, backend, [sequence],
// the stages' times.
void add_match_summary(nlohmann::json& summary, const MatchArguments& args,
                       const sm::SequenceParams& seq, const std::string& backend,
                       const EncodedFolders& encoded, const MatchedQueries& matched,
                       const Decisions& d) {
  summary["command"] = "match";
  summary["reference"] = args.reference_dir;
  summary["query"] = args.query_dir;
  summary["references"] = encoded.references.size();
  summary["queries"] = encoded.queries.size();
  summary["decided"] = d.decided;
  summary["declared"] = d.declared;
  summary["backend"] = backend;
  summary["sequence"] = {{"length", seq.length},
                         {"speeds", seq.speeds()},
                         {"enhancement_radius", seq.enhancement_radius},
                         {"uniqueness_radius", seq.uniqueness_radius},
                         {"uniqueness_threshold", seq.uniqueness_threshold}};
  summary["timings"] = {{"load_encode_s", encoded.seconds},
                        {"difference_matrix_s", matched.timings.difference_matrix_s},
                        {"sequence_search_s", matched.timings.sequence_search_s},
                        {"matching_s", matched.seconds}};
}

// The table row `ratslam eval` prints for a configuration, on stdout.
void print_summary_row(const eval::EvalConfigResult& c) {
  const int width = std::max(32, static_cast<int>(c.name.size()));
  std::printf("%-*s %8s %8s %8s %8s %8s %10s", width, "name", "best_f1", "P@bestF1", "R@bestF1",
              "R@P100", "AUC", "uniq@F1");
  for (const eval::RecallAtN& r : c.recall_at_n)
    std::printf(" %7s", ("R@" + std::to_string(r.n)).c_str());
  std::printf("\n%-*s %8.3f %8.3f %8.3f %8.3f %8.3f %10.4f", width, c.name.c_str(),
              c.summary.best_f1, c.summary.precision_at_best_f1, c.summary.recall_at_best_f1,
              c.summary.recall_at_100_precision, c.summary.auc, c.summary.threshold_at_best_f1);
  print_recall_at_n(c.recall_at_n, c.recall_at_n.size());
  std::printf("\n");
}

// Writes difference_matrix.png (declared matches as dots), pr_<name>.csv (with ground truth),
// matches.csv and summary.json into `out`.
void write_match_outputs(const fs::path& out, const sm::BatchDifferenceImage& image,
                         const std::vector<sm::SequenceMatch>& matches,
                         const eval::LoopGroundTruth* truth, std::size_t references,
                         const sm::SequenceParams& seq, const eval::EvalResult& result,
                         const nlohmann::json& summary) {
  const std::vector<sm::BatchDifferenceImage::Dot> dots =
      declared_dots(matches, truth, references, seq.uniqueness_threshold);
  image.write_png(dots,
                  std::to_string(matches.size()) + " queries x " + std::to_string(references) +
                      " references, L=" + std::to_string(seq.length) + ", " +
                      std::to_string(dots.size()) + " matches",
                  (out / "difference_matrix.png").string());
  if (truth) {
    eval::write_pr_csv(result.configs[0].curve,
                       (out / ("pr_" + result.configs[0].name + ".csv")).string());
    eval::write_recall_at_n_csv(
        result.configs[0].recall_at_n,
        (out / ("recall_at_n_" + result.configs[0].name + ".csv")).string());
  }
  write_file_atomically((out / "matches.csv").string(),
                        matches_csv(matches, seq.uniqueness_threshold));
  write_file_atomically((out / "summary.json").string(), summary.dump(1) + "\n");
}

void execute(const MatchArguments& args) {
  const auto start = Clock::now();
  std::string label;
  const SystemConfig config = resolve_config(args, &label);
  // Checked before the work; removed again if anything below fails.
  OutputFolder folder(
      args.out_dir,
      {"matches.csv", "difference_matrix.png", "summary.json", "pr_*.csv", "recall_at_n_*.csv"},
      args.overwrite);
  const sm::SequenceParams& seq = config.sequence;
  const std::unique_ptr<sm::FrameDescriptorEncoder> encoder =
      sm::make_frame_descriptor_encoder(args.frontend, config);
  MatchInputs inputs = read_match_inputs(args, config);

  const std::shared_ptr<engine::ComputeBackend> backend = args.backend.create();
  spdlog::info(
      "match: {} reference and {} query images, front end {}, config {}, L = {}, "
      "backend {}",
      inputs.reference_images.size(), inputs.query_images.size(), args.frontend, label, seq.length,
      backend->name());

  // Stage 1: decode and encode every image.
  const EncodedFolders encoded =
      encode_folders(inputs.reference_images, inputs.query_images, *encoder, !args.no_progress);

  // Stage 2: the difference matrix in tiles and the sequence search of every query.
  sm::BatchDifferenceImage image(encoded.queries.size(), encoded.references.size());
  const MatchedQueries matched = match_queries(encoder->layout(), backend, seq, encoded, image,
                                               inputs.truth.get(), !args.no_progress);
  const std::vector<sm::SequenceMatch>& matches = matched.matches;
  const sm::BatchMatchTimings& t = matched.timings;
  const Decisions decisions = count_decisions(matches, seq.uniqueness_threshold);
  spdlog::info(
      "stages: load + encode {:.3f} s, difference matrix {:.3f} s, sequence search "
      "{:.3f} s (matching {:.3f} s in all); {} decided, {} declared at uniqueness >= {}",
      encoded.seconds, t.difference_matrix_s, t.sequence_search_s, matched.seconds,
      decisions.decided, decisions.declared, seq.uniqueness_threshold);

  // Stage 3: the sweep against ground truth.
  eval::EvalConfigResult identity;
  identity.name = safe_name(args.frontend + "_" + label + "_L" + std::to_string(seq.length));
  identity.frontend = args.frontend;
  identity.config = label;
  eval::EvalResult result = sweep_against_truth(
      matches, matched.ranks, inputs.recall_at, inputs.truth.get(), encoded.references.size(),
      std::move(inputs.thresholds), seq, std::move(identity));
  result.frames = encoded.queries.size();
  result.seconds = seconds_since(start);

  // Outputs, only now that everything has succeeded.
  nlohmann::json summary = eval::eval_summary_json(result);
  if (!inputs.truth) summary.erase("ground_truth");
  add_match_summary(summary, args, seq, backend->name(), encoded, matched, decisions);
  write_match_outputs(folder.path(), image, matches, inputs.truth.get(), encoded.references.size(),
                      seq, result, summary);
  folder.commit();

  if (inputs.truth) print_summary_row(result.configs[0]);
  spdlog::info("outputs in {} ({:.1f} s)", args.out_dir, seconds_since(start));
}

}  // namespace

void add_match_command(CLI::App& app) {
  auto args = std::make_shared<MatchArguments>();
  CLI::App* cmd = app.add_subcommand(
      "match",
      "Batch sequence matching (SeqSLAM-style) of a query traversal against a reference "
      "traversal, with precision-recall against ground truth");
  cmd->add_option("--reference", args->reference_dir, "reference image folder (natural order)")
      ->required();
  cmd->add_option("--query", args->query_dir, "query image folder (natural order)")->required();
  add_output_options(cmd, args->out_dir, args->overwrite);
  cmd->add_option("--ground-truth", args->ground_truth,
                  "correspondence CSV (index,<reference folder>,<query folder>,...), per-query "
                  "list CSV (query_index,query_file,ref_indices) or a folder with database/ and "
                  "queries/ (UTM in the file names)")
      ->check(CLI::ExistingPath);
  cmd->add_option("--positive-radius", args->positive_radius,
                  "UTM ground truth: metres within which a database image is a true place")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--tolerance", args->tolerance,
                  "places either side that still count as the true place (default 3)")
      ->check(CLI::Range(0LL, 100000LL));
  cmd->add_option("--frontend", args->frontend,
                  "front end whose descriptor is matched: " +
                      join_front_end_names(sm::sequence_frontend_names()) +
                      ", or several joined by '+' (raw+gist: their distances fused, each column "
                      "z-scored, then averaged)")
      ->capture_default_str();
  cmd->add_option("--sequence", args->sequence_length,
                  "sequence length L (overrides [sequence] length; default " +
                      std::to_string(kDefaultSequenceLength) + ")")
      ->check(CLI::Range(1, 1000));
  add_config_options(cmd, args->config, ConfigCount::kOne,
                     std::string("default ") + kDefaultPreset +
                         "; [ratslam] template settings, [sequence] settings");
  add_backend_option(cmd, args->backend);
  cmd->add_flag("--no-progress", args->no_progress, "no progress bar");
  cmd->add_option("--thresholds", args->thresholds,
                  "uniqueness thresholds a:b:n or t1,t2,... (default: every distinct uniqueness, "
                  "the exact curve)");
  cmd->add_option("--recall-at", args->recall_at,
                  "the N of Recall@N, comma separated (each query's references ranked by sequence "
                  "score)")
      ->capture_default_str();
  cmd->callback([args] { execute(*args); });
}

}  // namespace ratslam::cli
