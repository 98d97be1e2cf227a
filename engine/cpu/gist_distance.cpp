// CPU batch Gist distance: squared L2 in float, in kLanes independent partial sums so the loop
// vectorises without reassociation flags; oneTBB over vectors; ties keep the lowest index.
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "cpu/cpu_kernels.hpp"

namespace ratslam::engine::cpu {
namespace {

constexpr std::size_t kLanes = 8;

float squared_distance(const float* a, const float* b, std::size_t n) {
  float lane[kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (std::size_t k = 0; k < kLanes; ++k) {
      const float d = a[i + k] - b[i + k];
      lane[k] += d * d;
    }
  float sum = 0.0f;
  for (; i < n; ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  for (std::size_t k = 0; k < kLanes; ++k) sum += lane[k];
  return sum;
}

GistMatch better(const GistMatch& a, const GistMatch& b) {
  if (a.index < 0) return b;
  if (b.index < 0) return a;
  if (a.distance != b.distance) return a.distance < b.distance ? a : b;
  return a.index < b.index ? a : b;
}

class GistVectors final : public GistStore {
 public:
  explicit GistVectors(std::size_t dimension) : GistStore(dimension) {
    if (dimension == 0) throw std::invalid_argument("GistStore: dimension must be >= 1");
  }

  void append(const float* vectors, std::size_t count) override {
    values_.insert(values_.end(), vectors, vectors + count * dimension_);
  }

  void update(std::size_t index, const float* vector) override {
    if (index >= size())
      throw std::out_of_range("GistStore::update: index " + std::to_string(index) + " >= size " +
                              std::to_string(size()));
    std::copy(vector, vector + dimension_, values_.begin() + index * dimension_);
  }

  std::size_t size() const override { return values_.size() / dimension_; }

  GistMatch match(const float* query, std::vector<float>* distances) override {
    if (distances) distances->assign(size(), 0.0f);
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, size(), 64), GistMatch{},
        [&](const tbb::blocked_range<std::size_t>& range, GistMatch best) {
          for (std::size_t i = range.begin(); i != range.end(); ++i) {
            const float d = squared_distance(query, values_.data() + i * dimension_, dimension_);
            if (distances) (*distances)[i] = d;
            if (best.index < 0 || d < best.distance) best = {static_cast<std::int64_t>(i), d};
          }
          return best;
        },
        better);
  }

 private:
  std::vector<float> values_;  // size() vectors of dimension_ floats, back to back
};

}  // namespace

std::unique_ptr<GistStore> make_gist_store(std::size_t dimension) {
  return std::make_unique<GistVectors>(dimension);
}

}  // namespace ratslam::engine::cpu
