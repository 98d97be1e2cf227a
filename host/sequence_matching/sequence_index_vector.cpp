// Index vectors: cell averages, running z-scores, unit norm (sequence_index_vector.hpp).
#include "sequence_matching/sequence_index_vector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ratslam::sequence_matching {
namespace {

std::size_t cells(const DescriptorLayout& part, std::size_t cell) {
  if (!part.bytes) return part.dimension;
  const auto w = static_cast<std::size_t>(part.sad_shape.width);
  const auto h = static_cast<std::size_t>(part.sad_shape.height);
  return ((w + cell - 1) / cell) * ((h + cell - 1) / cell);
}

std::vector<DescriptorLayout> parts_of(const DescriptorLayout& layout) {
  return layout.fused() ? layout.parts : std::vector<DescriptorLayout>{layout};
}

}  // namespace

IndexVectorMaker::IndexVectorMaker(const DescriptorLayout& layout, const IndexVectorParams& params)
    : layout_(layout), params_(params) {
  if (params_.cell < 1 || params_.zscore_frames < 0)
    throw std::invalid_argument("IndexVectorMaker: cell must be >= 1 and zscore_frames >= 0");
  for (const DescriptorLayout& p : parts_of(layout_))
    dimension_ += cells(p, static_cast<std::size_t>(params_.cell));
  reset();
}

void IndexVectorMaker::reset() {
  recent_.clear();
  sum_.assign(dimension_, 0.0);
  squares_.assign(dimension_, 0.0);
}

std::vector<float> IndexVectorMaker::reduce(const std::uint8_t* bytes, const float* values) const {
  std::vector<float> out;
  out.reserve(dimension_);
  const auto cell = static_cast<std::size_t>(params_.cell);
  for (const DescriptorLayout& p : parts_of(layout_)) {
    if (!p.bytes) {
      out.insert(out.end(), values, values + p.dimension);
      values += p.dimension;
      continue;
    }
    const auto w = static_cast<std::size_t>(p.sad_shape.width);
    const auto h = static_cast<std::size_t>(p.sad_shape.height);
    for (std::size_t y0 = 0; y0 < h; y0 += cell)
      for (std::size_t x0 = 0; x0 < w; x0 += cell) {
        std::uint32_t sum = 0, count = 0;
        for (std::size_t y = y0; y < std::min(h, y0 + cell); ++y)
          for (std::size_t x = x0; x < std::min(w, x0 + cell); ++x) {
            sum += bytes[y * w + x];
            ++count;
          }
        out.push_back(static_cast<float>(sum) / (255.0f * static_cast<float>(count)));
      }
    bytes += w * h;
  }
  return out;
}

std::vector<float> IndexVectorMaker::next(const FrameDescriptor& descriptor) {
  return next(descriptor.bytes.data(), descriptor.values.data());
}

std::vector<float> IndexVectorMaker::next(const std::uint8_t* bytes, const float* values) {
  std::vector<float> v = reduce(bytes, values);
  if (params_.zscore_frames > 0) {
    // Running sums over the newest M frames (added and removed in frame order, so a replay of
    // the same frames gives the same sums).
    if (recent_.size() == static_cast<std::size_t>(params_.zscore_frames)) {
      for (std::size_t i = 0; i < dimension_; ++i) {
        const double old = recent_.front()[i];
        sum_[i] -= old;
        squares_[i] -= old * old;
      }
      recent_.pop_front();
    }
    for (std::size_t i = 0; i < dimension_; ++i) {
      sum_[i] += v[i];
      squares_[i] += static_cast<double>(v[i]) * v[i];
    }
    recent_.push_back(v);
    const auto count = static_cast<double>(recent_.size());
    for (std::size_t i = 0; i < dimension_; ++i) {
      const double mean = sum_[i] / count;
      const double spread = std::sqrt(std::max(0.0, squares_[i] / count - mean * mean));
      v[i] = static_cast<float>((v[i] - mean) / std::max(spread, kMinStd));
    }
  }
  if (params_.unit) {
    double norm = 0.0;
    for (float x : v) norm += static_cast<double>(x) * x;
    norm = std::sqrt(norm);
    if (norm > 0.0)
      for (float& x : v) x = static_cast<float>(x / norm);
  }
  return v;
}

float index_vector_distance(const float* a, const float* b, std::size_t n) {
  float sum = 0.0f;
  for (std::size_t i = 0; i < n; ++i) {
    const float d = a[i] - b[i];
    sum += d * d;
  }
  return sum;
}

float index_vector_cosine_distance(const float* a, const float* b, std::size_t n) {
  float dot = 0.0f;
  for (std::size_t i = 0; i < n; ++i) dot += a[i] * b[i];
  return 1.0f - dot;
}

}  // namespace ratslam::sequence_matching
