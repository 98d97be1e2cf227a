// Batch Gist distance: squared L2 distance of one float vector (a 512-float Gist descriptor, or
// any dimension) against every stored vector, and the nearest one. Used by the Gist/GSOM view
// cells; the store stays resident in the backend.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace ratslam::engine {

struct GistMatch {
  std::int64_t index = -1;  //!< nearest stored vector; -1 if the store is empty
  float distance = std::numeric_limits<float>::infinity();  //!< its squared L2 distance
};

class GistStore {
 public:
  virtual ~GistStore() = default;
  std::size_t dimension() const { return dimension_; }

  //! Appends `count` vectors of dimension() floats each, contiguous.
  virtual void append(const float* vectors, std::size_t count) = 0;
  //! Overwrites vector `index` (GSOM weight adaptation). Throws std::out_of_range.
  virtual void update(std::size_t index, const float* vector) = 0;
  virtual std::size_t size() const = 0;

  //! Nearest vector to `query`; ties go to the lowest index. distances, if not null, receives
  //! every squared distance (resized to size()). Float arithmetic: backends agree within a
  //! relative 1e-5 on distances (sums are accumulated in different orders).
  virtual GistMatch match(const float* query, std::vector<float>* distances = nullptr) = 0;
  //! Copies vectors first, ..., first + count - 1 into `out` (count * dimension() floats), so a
  //! caller that saves them needs no copy of its own. Throws std::out_of_range beyond size().
  //! Vulkan reads them back from the device.
  virtual void read(std::size_t first, std::size_t count, float* out) = 0;

 protected:
  explicit GistStore(std::size_t dimension) : dimension_(dimension) {}
  std::size_t dimension_;
};

}  // namespace ratslam::engine
