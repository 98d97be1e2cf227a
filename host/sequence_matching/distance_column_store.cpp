// The distance columns of sequence matching, on the backend's SAD or Gist store.
#include "sequence_matching/distance_column_store.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "sequence_matching/descriptor_distance.hpp"
#include "slam/angle_constants.hpp"

namespace ratslam::sequence_matching {

DistanceColumnStore::DistanceColumnStore(const DescriptorLayout& layout,
                                         std::shared_ptr<engine::ComputeBackend> backend)
    : layout_(layout), backend_(std::move(backend)) {
  if (!backend_) throw std::invalid_argument("DistanceColumnStore: no backend");
  if (layout_.fused()) {
    for (const DescriptorLayout& part : layout_.parts) {
      if (part.fused()) throw std::invalid_argument("DistanceColumnStore: a fused part is fused");
      parts_.emplace_back(part, backend_);
    }
    return;
  }
  if (layout_.bytes)
    sad_ = backend_->create_sad_store(layout_.sad_shape);
  else
    gist_ = backend_->create_gist_store(layout_.dimension);
}

std::size_t DistanceColumnStore::size() const {
  if (!parts_.empty()) return parts_.front().size();
  return sad_ ? sad_->size() : gist_->size();
}

namespace {

void check_fused_sizes(const DescriptorLayout& layout, const FrameDescriptor& d, const char* what) {
  if (d.bytes.size() != layout.byte_size() || d.values.size() != layout.value_size())
    throw std::invalid_argument(std::string("DistanceColumnStore: a fused ") + what + " of " +
                                std::to_string(d.bytes.size()) + " bytes and " +
                                std::to_string(d.values.size()) + " floats, expected " +
                                std::to_string(layout.byte_size()) + " and " +
                                std::to_string(layout.value_size()));
}

}  // namespace

void z_score_column(float* column, std::size_t n) {
  if (n == 0) return;
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += column[i];
  const double mean = sum / static_cast<double>(n);
  double squares = 0.0;
  for (std::size_t i = 0; i < n; ++i) squares += (column[i] - mean) * (column[i] - mean);
  const double sd = std::sqrt(squares / static_cast<double>(n));
  // Below float resolution of the mean the spread is rounding, not distance.
  if (!(sd > 1e-7 * std::max(1.0, std::abs(mean)))) {
    std::fill(column, column + n, 0.0f);
    return;
  }
  for (std::size_t i = 0; i < n; ++i) column[i] = static_cast<float>((column[i] - mean) / sd);
}

void DistanceColumnStore::append_frames(const std::uint8_t* bytes, const float* values,
                                        std::size_t count) {
  if (parts_.empty()) {
    if (layout_.bytes)
      append_bytes(bytes, count);
    else
      append_values(values, count);
    return;
  }
  const std::size_t byte_stride = layout_.byte_size();
  const std::size_t value_stride = layout_.value_size();
  for (std::size_t k = 0; k < count; ++k) {
    std::size_t byte_at = k * byte_stride;
    std::size_t value_at = k * value_stride;
    for (DistanceColumnStore& part : parts_) {
      if (part.layout().bytes) {
        part.append_bytes(bytes + byte_at, 1);
        byte_at += part.layout().size();
      } else {
        part.append_values(values + value_at, 1);
        value_at += part.layout().size();
      }
    }
  }
}

std::size_t DistanceColumnStore::descriptor_bytes() const {
  return layout_.byte_size() + layout_.value_size() * sizeof(float);
}

void DistanceColumnStore::distances(const std::uint8_t* query, const engine::StoreRange* ranges,
                                    std::size_t count, float* out) {
  if (!parts_.empty())
    throw std::invalid_argument("DistanceColumnStore::distances: not for a fused layout");
  std::size_t total = 0;
  for (std::size_t r = 0; r < count; ++r) total += ranges[r].count;
  if (sad_) {
    sad_scratch_.resize(total);
    sad_->min_sads(query, ranges, count, sad_scratch_.data());
    sad_distances(layout_, sad_scratch_.data(), total, out);
    return;
  }
  std::vector<std::uint8_t> stored;
  for (std::size_t r = 0; r < count; ++r) {
    stored.resize(ranges[r].count * descriptor_bytes());
    read(ranges[r].first, ranges[r].count, stored.data());
    for (std::size_t i = 0; i < ranges[r].count; ++i)
      *out++ = descriptor_distance(layout_, query, stored.data() + i * descriptor_bytes());
  }
}

void DistanceColumnStore::read(std::size_t first, std::size_t count, std::uint8_t* out) const {
  if (!parts_.empty()) {
    // Each frame's row: the byte parts back to back, then the float parts (append_frames' order).
    const std::size_t per = descriptor_bytes();
    std::size_t byte_at = 0, value_at = layout_.byte_size();
    std::vector<std::uint8_t> part_out;
    for (const DistanceColumnStore& part : parts_) {
      const std::size_t part_bytes = part.descriptor_bytes();
      part_out.resize(count * part_bytes);
      part.read(first, count, part_out.data());
      std::size_t& at = part.layout().bytes ? byte_at : value_at;
      for (std::size_t k = 0; k < count; ++k)
        std::memcpy(out + k * per + at, part_out.data() + k * part_bytes, part_bytes);
      at += part_bytes;
    }
    return;
  }
  if (sad_) {
    sad_->read(first, count, out);
    return;
  }
  std::vector<float> values(count * layout_.dimension);
  gist_->read(first, count, values.data());
  if (!values.empty()) std::memcpy(out, values.data(), values.size() * sizeof(float));
}

void DistanceColumnStore::append(const FrameDescriptor& d) {
  if (!parts_.empty()) {
    check_fused_sizes(layout_, d, "descriptor");
    append_frames(d.bytes.data(), d.values.data(), 1);
    return;
  }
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
  if (!parts_.empty()) throw std::invalid_argument("DistanceColumnStore: fused: append_frames");
  if (!sad_) throw std::invalid_argument("DistanceColumnStore: float descriptors expected");
  sad_->append(bytes, count);
}

void DistanceColumnStore::append_values(const float* values, std::size_t count) {
  if (!parts_.empty()) throw std::invalid_argument("DistanceColumnStore: fused: append_frames");
  if (!gist_) throw std::invalid_argument("DistanceColumnStore: 8-bit descriptors expected");
  gist_->append(values, count);
}

void DistanceColumnStore::column(const FrameDescriptor& query, float* out) {
  if (!parts_.empty()) {
    check_fused_sizes(layout_, query, "query");
    columns(query.bytes.data(), query.values.data(), 1, out);
    return;
  }
  const std::size_t have = layout_.bytes ? query.bytes.size() : query.values.size();
  if (have != layout_.size())
    throw std::invalid_argument("DistanceColumnStore: a query of " + std::to_string(have) +
                                " values, expected " + std::to_string(layout_.size()));
  columns(layout_.bytes ? static_cast<const void*>(query.bytes.data()) : query.values.data(), 1,
          out);
}

void DistanceColumnStore::push_column(const FrameDescriptor& query, engine::SequenceSearch& search,
                                      std::size_t n) {
  n = std::min(n, size());
  if (!parts_.empty()) {
    check_fused_sizes(layout_, query, "query");
    std::vector<float> column(size());
    columns(query.bytes.data(), query.values.data(), 1, column.data(), n);
    search.push_column(column.data(), n);
    return;
  }
  const std::size_t have = layout_.bytes ? query.bytes.size() : query.values.size();
  if (have != layout_.size())
    throw std::invalid_argument("DistanceColumnStore: a query of " + std::to_string(have) +
                                " values, expected " + std::to_string(layout_.size()));
  if (sad_)  // the units of columns(): mean |difference| per compared pixel
    search.push_sad_column(*sad_, query.bytes.data(), n, sad_scale(layout_));
  else
    search.push_gist_column(*gist_, query.values.data(), n);
}

void DistanceColumnStore::columns(const std::uint8_t* bytes, const float* values, std::size_t count,
                                  float* out, std::size_t against) {
  if (parts_.empty()) {
    columns(layout_.bytes ? static_cast<const void*>(bytes) : values, count, out);
    return;
  }
  const std::size_t n = size();
  if (n == 0 || count == 0) return;
  std::fill(out, out + count * n, 0.0f);
  part_column_.resize(count * n);
  const std::size_t byte_stride = layout_.byte_size();
  const std::size_t value_stride = layout_.value_size();
  std::size_t byte_at = 0;
  std::size_t value_at = 0;
  double weight_sum = 0.0;
  for (std::size_t k = 0; k < parts_.size(); ++k) {
    DistanceColumnStore& part = parts_[k];
    const float weight =
        layout_.part_weights.empty() ? 1.0f : static_cast<float>(layout_.part_weights[k]);
    weight_sum += weight;
    // This part's queries back to back, as its own store takes them.
    const std::size_t size = part.layout().size();
    const void* packed = nullptr;
    if (part.layout().bytes) {
      part_bytes_.resize(count * size);
      for (std::size_t q = 0; q < count; ++q)
        std::copy_n(bytes + q * byte_stride + byte_at, size, part_bytes_.begin() + q * size);
      byte_at += size;
      packed = part_bytes_.data();
    } else {
      part_values_.resize(count * size);
      for (std::size_t q = 0; q < count; ++q)
        std::copy_n(values + q * value_stride + value_at, size, part_values_.begin() + q * size);
      value_at += size;
      packed = part_values_.data();
    }
    part.columns(packed, count, part_column_.data());
    for (std::size_t q = 0; q < count; ++q)
      z_score_column(part_column_.data() + q * n, std::min(n, against));
    for (std::size_t i = 0; i < count * n; ++i) out[i] += weight * part_column_[i];
  }
  const auto total = static_cast<float>(weight_sum);
  for (std::size_t i = 0; i < count * n; ++i) out[i] /= total;
}

void DistanceColumnStore::columns(const void* queries, std::size_t count, float* out) {
  if (!parts_.empty())
    throw std::invalid_argument("DistanceColumnStore: fused queries have bytes and floats");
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

double DistanceColumnStore::relative_rad(const FrameDescriptor& query, std::size_t index) {
  if (!sad_ || !layout_.sad_shape.panoramic) return 0.0;
  if (index >= size() || query.bytes.size() != layout_.size())
    throw std::invalid_argument("DistanceColumnStore::relative_rad: frame " +
                                std::to_string(index) + " of " + std::to_string(size()) +
                                ", or a query of the wrong size");
  // The column kept only each frame's best SAD; its offset comes from a scan of that one frame,
  // read back from the backend (a frame's bytes, not a result per stored frame), on a reference
  // store (offsets are exact, and the same, on every backend).
  std::vector<std::uint8_t> stored(layout_.size());
  sad_->read(index, 1, stored.data());
  auto one =
      engine::create_backend(engine::BackendKind::kReference)->create_sad_store(layout_.sad_shape);
  one->append(stored.data(), 1);
  const engine::SadMatch best = one->match(query.bytes.data(), engine::SadQuery{});
  double rad = 2.0 * kPi * best.offset / layout_.sad_shape.width;
  if (rad > kPi) rad -= 2.0 * kPi;
  return rad;
}

}  // namespace ratslam::sequence_matching
