// Batch matches scored with eval's ground truth and precision-recall points.
#include "eval/batch_match_scoring.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace ratslam::sequence_matching {
namespace {

void add_origins(const std::vector<std::string>& images, std::size_t segment,
                 std::vector<eval::FrameOrigin>* out) {
  for (const std::string& image : images) {
    const std::filesystem::path p(image);
    out->push_back({segment, p.parent_path().filename().string(), p.filename().string()});
  }
}

}  // namespace

eval::LoopGroundTruth load_batch_ground_truth(const std::string& path,
                                              const std::vector<std::string>& reference_images,
                                              const std::vector<std::string>& query_images,
                                              long long tolerance, double positive_radius) {
  std::vector<eval::FrameOrigin> origins;
  add_origins(reference_images, 0, &origins);
  add_origins(query_images, 1, &origins);
  eval::LoopGroundTruth truth =
      eval::LoopGroundTruth::load(path, origins, tolerance, 0, positive_radius);
  if (truth.kind() == eval::LoopGroundTruth::Kind::kSequence)
    throw eval::GroundTruthError("ground truth '" + path +
                                 "' is a single-sequence pair list or matrix; `ratslam match` "
                                 "needs a correspondence table (index,<reference>,<query>), a "
                                 "per-query list (query_index,query_file,ref_indices) or a UTM "
                                 "folder (database/, queries/)");
  return truth;
}

bool batch_match_correct(const eval::LoopGroundTruth& truth, std::size_t references,
                         std::size_t query, std::size_t reference) {
  return truth.correct(references + query, reference);
}

eval::MatchCounts score_batch_matches(const std::vector<SequenceMatch>& matches,
                                      const eval::LoopGroundTruth& truth, std::size_t references,
                                      double threshold) {
  eval::MatchCounts counts;
  counts.positives = truth.positives();
  counts.view_cells = references;
  for (std::size_t q = 0; q < matches.size(); ++q) {
    const SequenceMatch& m = matches[q];
    if (!m.declared(threshold)) continue;
    const std::size_t frame = references + q, reference = static_cast<std::size_t>(m.reference);
    // A query without a known place (a gap in the table) is not scored, as in eval.
    if (!truth.counts(frame, reference)) continue;
    if (truth.correct(frame, reference))
      ++counts.true_matches;
    else
      ++counts.false_matches;
  }
  return counts;
}

std::vector<double> exact_uniqueness_thresholds(const std::vector<SequenceMatch>& matches,
                                                std::size_t max_points) {
  std::vector<double> values;
  for (const SequenceMatch& m : matches)
    if (m.decided() && m.has_second()) values.push_back(m.uniqueness);
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  if (values.size() <= max_points || max_points < 2) return values;
  std::vector<double> thinned;
  for (std::size_t i = 0; i < max_points; ++i)
    thinned.push_back(values[i * (values.size() - 1) / (max_points - 1)]);
  thinned.erase(std::unique(thinned.begin(), thinned.end()), thinned.end());
  return thinned;
}

std::vector<eval::PrPoint> sweep_uniqueness(const std::vector<SequenceMatch>& matches,
                                            const eval::LoopGroundTruth& truth,
                                            std::size_t references,
                                            const std::vector<double>& thresholds) {
  std::vector<eval::PrPoint> curve;
  curve.reserve(thresholds.size());
  for (double t : thresholds)
    curve.push_back(eval::make_pr_point(t, score_batch_matches(matches, truth, references, t)));
  return curve;
}

}  // namespace ratslam::sequence_matching
