#include "frontends/semantic_descriptor.hpp"

#include <cstdlib>
#include <stdexcept>

namespace ratslam::frontends {

Quadrant quadrant_of(double x, double y, cv::Size size) {
  const bool left = x < size.width / 2.0;
  const bool upper = y < size.height / 2.0;
  if (left) return upper ? kLeftUpper : kLeftDown;
  return upper ? kRightUpper : kRightDown;
}

int LabelVocabulary::id(const std::string& label) {
  const auto [it, added] = ids_.emplace(label, static_cast<int>(names_.size()));
  if (added) names_.push_back(label);
  return it->second;
}

int SemanticDescriptor::total() const {
  int n = 0;
  for (const auto& q : counts) n += q[0] + q[1] + q[2] + q[3];
  return n;
}

SemanticDescriptor make_semantic_descriptor(const std::vector<detection::Detection>& boxes,
                                            cv::Size image_size, LabelVocabulary& vocabulary) {
  SemanticDescriptor d;
  for (const detection::Detection& box : boxes) {
    const std::size_t type = static_cast<std::size_t>(vocabulary.id(box.label));
    if (d.counts.size() <= type) d.counts.resize(type + 1, {0, 0, 0, 0});
    ++d.counts[type][quadrant_of(box.x, box.y, image_size)];
  }
  return d;
}

std::vector<double> label_weights(const std::vector<long long>& totals, long long min_label_count) {
  long long sum = 0;
  for (long long c : totals) {
    if (c < 0) throw std::invalid_argument("label_weights: negative label count");
    sum += c;
  }
  std::vector<double> w(totals.size(), 0.0);
  for (std::size_t j = 0; j < totals.size(); ++j)
    if (totals[j] > 0 && totals[j] >= min_label_count)
      w[j] = 1.0 - static_cast<double>(totals[j]) / static_cast<double>(sum);
  return w;
}

double quadrant_dissimilarity(const SemanticDescriptor& a, const SemanticDescriptor& b,
                              Quadrant quadrant, const std::vector<double>& weights) {
  double num = 0.0, den = 0.0;
  for (std::size_t j = 0; j < weights.size(); ++j) {
    if (weights[j] == 0.0) continue;
    const int za = j < a.counts.size() ? a.counts[j][quadrant] : 0;
    const int zb = j < b.counts.size() ? b.counts[j][quadrant] : 0;
    num += weights[j] * std::abs(za - zb);
    den += weights[j] * (za + zb);
  }
  return den > 0.0 ? num / den : 0.0;
}

double semantic_dissimilarity(const SemanticDescriptor& a, const SemanticDescriptor& b,
                              const std::vector<double>& weights) {
  double sum = 0.0;
  for (int q = 0; q < 4; ++q)
    sum += quadrant_dissimilarity(a, b, static_cast<Quadrant>(q), weights);
  return sum;
}

}  // namespace ratslam::frontends
