// HostGistStore: the Gist vectors of the reference and cpu backends, kept contiguously in host
// memory; each backend adds only its own match().
#pragma once

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "ratslam/engine/gist_distance.hpp"
#include "read_range_check.hpp"

namespace ratslam::engine {

class HostGistStore : public GistStore {
 public:
  explicit HostGistStore(std::size_t dimension) : GistStore(dimension) {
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

  void read(std::size_t first, std::size_t count, float* out) override {
    check_read_range("GistStore", first, count, size());
    std::copy_n(values_.begin() + first * dimension_, count * dimension_, out);
  }

 protected:
  std::vector<float> values_;  // size() * dimension() floats, vector by vector
};

}  // namespace ratslam::engine
