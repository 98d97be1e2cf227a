// Reference sequence search (sequence_search.hpp): the resident columns are host vectors (the
// newest first); every candidate end and every speed walks its line on its own.
#include <cmath>
#include <deque>
#include <stdexcept>
#include <string>

#include "column_check.hpp"
#include "reference/reference_kernels.hpp"

namespace ratslam::engine::reference {
namespace {

class Columns final : public SequenceSearch {
 public:
  explicit Columns(const SequenceSearchParams& params)
      : SequenceSearch(params), offsets_(params.line_offsets()) {}

  void push_column(const float* distances, std::size_t n) override {
    check_column(distances, n);
    std::vector<float> enhanced(n);
    contrast_enhancement(distances, n, params_.enhancement_radius, enhanced.data());
    columns_.push_front(std::move(enhanced));
    if (columns_.size() > static_cast<std::size_t>(params_.length)) columns_.pop_back();
    distances_.assign(distances, distances + n);
  }

  void newest_distances(const std::size_t* entries, std::size_t count, float* out) const override {
    check_distance_entries(entries, count, columns_.size(), distances_.size());
    for (std::size_t k = 0; k < count; ++k) out[k] = distances_[entries[k]];
  }

  std::size_t columns() const override { return columns_.size(); }

  SequenceResult search(std::size_t end_begin, std::size_t end_end,
                        std::vector<float>* scores) override {
    check_search_ready(columns_.size(), static_cast<std::size_t>(params_.length));
    const std::size_t n = columns_.front().size();
    end_end = std::min(end_end, n);
    std::vector<float> all(n, SequenceResult::kNoScore);
    for (std::size_t j = end_begin; j < end_end; ++j) all[j] = score(j);
    SequenceResult result =
        best_and_second(all.data(), end_begin, end_end, params_.uniqueness_radius);
    if (scores) *scores = std::move(all);
    return result;
  }

  std::vector<float> enhanced_column() const override {
    return columns_.empty() ? std::vector<float>{} : columns_.front();
  }
  void clear() override {
    columns_.clear();
    distances_.clear();
  }

 private:
  float score(std::size_t j) const {
    const std::size_t length = columns_.size();
    float best = SequenceResult::kNoScore;
    for (std::size_t s = 0; s < params_.speeds.size(); ++s) {
      float sum = 0.0f;
      bool valid = true;
      for (std::size_t k = 0; k < length && valid; ++k) {
        const long long entry = static_cast<long long>(j) - offsets_[s * length + k];
        valid = entry >= 0 && entry < static_cast<long long>(columns_[k].size());
        if (valid) sum += columns_[k][static_cast<std::size_t>(entry)];
      }
      if (valid && sum < best) best = sum;
    }
    return best;
  }

  std::vector<std::int32_t> offsets_;
  std::deque<std::vector<float>> columns_;  // newest first
  std::vector<float> distances_;            // the newest column as pushed
};

}  // namespace

SequenceResult best_and_second(const float* scores, std::size_t begin, std::size_t end,
                               int uniqueness_radius) {
  SequenceResult result;
  for (std::size_t j = begin; j < end; ++j)
    if (scores[j] < result.score) {
      result.score = scores[j];
      result.end = static_cast<std::int64_t>(j);
    }
  if (result.end < 0) return result;
  for (std::size_t j = begin; j < end; ++j) {
    const long long gap = static_cast<long long>(j) - result.end;
    if ((gap > uniqueness_radius || -gap > uniqueness_radius) && scores[j] < result.second_score) {
      result.second_score = scores[j];
      result.second_end = static_cast<std::int64_t>(j);
    }
  }
  return result;
}

std::unique_ptr<SequenceSearch> make_sequence_search(const SequenceSearchParams& params) {
  params.validate();
  return std::make_unique<Columns>(params);
}

}  // namespace ratslam::engine::reference
