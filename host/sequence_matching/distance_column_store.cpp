// The distance columns of sequence matching, on the backend's SAD or Gist store.
#include "sequence_matching/distance_column_store.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace ratslam::sequence_matching {

DistanceColumnStore::DistanceColumnStore(const DescriptorLayout& layout,
                                         std::shared_ptr<engine::ComputeBackend> backend)
    : layout_(layout), backend_(std::move(backend)) {
  if (!backend_) throw std::invalid_argument("DistanceColumnStore: no backend");
  if (layout_.bytes)
    sad_ = backend_->create_sad_store(layout_.sad_shape);
  else
    gist_ = backend_->create_gist_store(layout_.dimension);
}

std::size_t DistanceColumnStore::size() const { return sad_ ? sad_->size() : gist_->size(); }

std::size_t DistanceColumnStore::descriptor_bytes() const {
  return layout_.bytes ? layout_.size() : layout_.size() * sizeof(float);
}

void DistanceColumnStore::read(std::size_t first, std::size_t count, std::uint8_t* out) const {
  if (sad_) {
    sad_->read(first, count, out);
    return;
  }
  std::vector<float> values(count * layout_.dimension);
  gist_->read(first, count, values.data());
  if (!values.empty()) std::memcpy(out, values.data(), values.size() * sizeof(float));
}

void DistanceColumnStore::append(const FrameDescriptor& d) {
  const std::size_t have = layout_.bytes ? d.bytes.size() : d.values.size();
  if (have != layout_.size())
    throw std::invalid_argument("DistanceColumnStore: a descriptor of " + std::to_string(have) +
                                " values, expected " + std::to_string(layout_.size()));
  if (layout_.bytes)
    append_bytes(d.bytes.data(), 1);
  else
    append_values(d.values.data(), 1);
}

void DistanceColumnStore::append_bytes(const std::uint8_t* bytes, std::size_t count) {
  if (!sad_) throw std::invalid_argument("DistanceColumnStore: float descriptors expected");
  sad_->append(bytes, count);
}

void DistanceColumnStore::append_values(const float* values, std::size_t count) {
  if (!gist_) throw std::invalid_argument("DistanceColumnStore: 8-bit descriptors expected");
  gist_->append(values, count);
}

void DistanceColumnStore::column(const FrameDescriptor& query, float* out) {
  const std::size_t have = layout_.bytes ? query.bytes.size() : query.values.size();
  if (have != layout_.size())
    throw std::invalid_argument("DistanceColumnStore: a query of " + std::to_string(have) +
                                " values, expected " + std::to_string(layout_.size()));
  columns(layout_.bytes ? static_cast<const void*>(query.bytes.data()) : query.values.data(), 1,
          out);
}

void DistanceColumnStore::columns(const void* queries, std::size_t count, float* out) {
  const std::size_t n = size();
  if (n == 0 || count == 0) return;
  if (sad_) {
    sad_scratch_.resize(count * n);
    sad_->similarity(static_cast<const std::uint8_t*>(queries), count, sad_scratch_.data());
    const double scale = 1.0 / (255.0 * layout_.sad_shape.compared_pixels());
    for (std::size_t i = 0; i < count * n; ++i)
      out[i] = static_cast<float>(sad_scratch_[i] * scale);
    return;
  }
  const float* vectors = static_cast<const float*>(queries);
  for (std::size_t q = 0; q < count; ++q) {
    gist_->match(vectors + q * layout_.dimension, &gist_scratch_);
    for (std::size_t i = 0; i < n; ++i)
      out[q * n + i] = std::sqrt(std::max(0.0f, gist_scratch_[i]));
  }
}

}  // namespace ratslam::sequence_matching
