// Recall@N from ranked candidates, with eval's ground-truth rule.
#include "eval/recall_at_n.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "common/text_fields.hpp"

namespace ratslam::eval {

std::vector<std::size_t> parse_recall_at(const std::string& spec) {
  std::vector<std::size_t> ns;
  for (const std::string& field : split_trimmed(spec, ',')) {
    std::size_t n = 0;
    const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), n);
    if (field.empty() || ec != std::errc() || ptr != field.data() + field.size() || n == 0 ||
        n > 100000)
      throw std::invalid_argument("--recall-at '" + spec + "': '" + field +
                                  "' is not an integer from 1 to 100000");
    ns.push_back(n);
  }
  std::sort(ns.begin(), ns.end());
  if (std::adjacent_find(ns.begin(), ns.end()) != ns.end())
    throw std::invalid_argument("--recall-at '" + spec + "' names a value twice");
  return ns;
}

std::size_t first_correct_rank(const std::vector<float>& distances, std::size_t query,
                               const LoopGroundTruth& truth, std::size_t offset) {
  // The best-ranked correct candidate: lowest distance, then lowest index.
  std::size_t best = kNoCorrectCandidate;
  for (std::size_t j = 0; j < distances.size(); ++j) {
    const float d = distances[j];
    if (!std::isfinite(d) || !truth.counts(query, j + offset) || !truth.correct(query, j + offset))
      continue;
    if (best == kNoCorrectCandidate || d < distances[best]) best = j;
  }
  if (best == kNoCorrectCandidate) return kNoCorrectCandidate;
  // Candidates ranked before it: strictly closer, or as close with a lower index.
  std::size_t rank = 0;
  for (std::size_t j = 0; j < distances.size(); ++j) {
    const float d = distances[j];
    if (!std::isfinite(d) || !truth.counts(query, j + offset)) continue;
    if (d < distances[best] || (d == distances[best] && j < best)) ++rank;
  }
  return rank;
}

std::vector<RecallAtN> RecallAtNCounter::result() const {
  std::vector<RecallAtN> out;
  for (std::size_t n : ns_) {
    RecallAtN r;
    r.n = n;
    r.queries = ranks_.size();
    r.hits = static_cast<std::size_t>(
        std::count_if(ranks_.begin(), ranks_.end(), [n](std::size_t rank) { return rank < n; }));
    out.push_back(r);
  }
  return out;
}

}  // namespace ratslam::eval
