// CPU batch Gist distance: squared L2 in float, in kLanes independent partial sums so the loop
// vectorises without reassociation flags; oneTBB over vectors; ties keep the lowest index.
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "cpu/cpu_kernels.hpp"
#include "host_gist_store.hpp"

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

class GistVectors final : public HostGistStore {
 public:
  using HostGistStore::HostGistStore;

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
};

}  // namespace

std::unique_ptr<GistStore> make_gist_store(std::size_t dimension) {
  return std::make_unique<GistVectors>(dimension);
}

}  // namespace ratslam::engine::cpu
