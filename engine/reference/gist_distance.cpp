// Reference batch Gist distance: squared L2 accumulated in double, reported as float; the
// strictly smaller distance wins, so ties keep the lowest index.
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "reference/reference_kernels.hpp"

namespace ratslam::engine::reference {
namespace {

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

 private:
  std::vector<float> values_;  // size() vectors of dimension_ floats, back to back
};

}  // namespace

std::unique_ptr<GistStore> make_gist_store(std::size_t dimension) {
  return std::make_unique<GistVectors>(dimension);
}

}  // namespace ratslam::engine::reference
