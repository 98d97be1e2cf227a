// Reference batch Gist distance: squared L2 accumulated in double, reported as float; the
// strictly smaller distance wins, so ties keep the lowest index.
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "host_gist_store.hpp"
#include "reference/reference_kernels.hpp"

namespace ratslam::engine::reference {
namespace {

class GistVectors final : public HostGistStore {
 public:
  using HostGistStore::HostGistStore;

  GistMatch match(const float* query, std::vector<float>* distances) override {
    if (distances) distances->assign(size(), 0.0f);
    GistMatch best;
    for (std::size_t i = 0; i < size(); ++i) {
      const float* v = values_.data() + i * dimension_;
      double sum = 0.0;
      for (std::size_t k = 0; k < dimension_; ++k) {
        const double d = static_cast<double>(query[k]) - static_cast<double>(v[k]);
        sum += d * d;
      }
      const float distance = static_cast<float>(sum);
      if (distances) (*distances)[i] = distance;
      if (distance < best.distance) {
        best.distance = distance;
        best.index = static_cast<std::int64_t>(i);
      }
    }
    return best;
  }
};

}  // namespace

std::unique_ptr<GistStore> make_gist_store(std::size_t dimension) {
  return std::make_unique<GistVectors>(dimension);
}

}  // namespace ratslam::engine::reference
