// Reference batch SAD: OpenRatSLAM's loop. For each template: the mean prefilter on pixel sums,
// then every offset, the SAD accumulated in double row by row, abandoning the offset once the
// partial sum exceeds the best so far (it can then only lose). Strict comparisons keep the
// lowest template index, then the lowest offset, on ties.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "index_list_check.hpp"
#include "read_range_check.hpp"
#include "reference/reference_kernels.hpp"

namespace ratslam::engine::reference {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

std::uint64_t pixel_sum(const std::uint8_t* pixels, std::size_t count) {
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < count; ++i) sum += pixels[i];
  return sum;
}

class SadStore final : public SadTemplateStore {
 public:
  explicit SadStore(const SadShape& shape) : SadTemplateStore(shape) { shape.validate(); }

  void append(const std::uint8_t* pixels, std::size_t count) override {
    const std::size_t bytes = template_bytes();
    pixels_.insert(pixels_.end(), pixels, pixels + count * bytes);
    for (std::size_t t = 0; t < count; ++t) sums_.push_back(pixel_sum(pixels + t * bytes, bytes));
  }

  std::size_t size() const override { return sums_.size(); }

  void read(std::size_t first, std::size_t count, std::uint8_t* out) override {
    check_read_range("SadTemplateStore", first, count, size());
    std::copy_n(pixels_.begin() + first * template_bytes(), count * template_bytes(), out);
  }

  SadMatch match(const std::uint8_t* query, const SadQuery& options,
                 SadPerTemplate* per_template) override {
    const std::uint64_t query_sum = pixel_sum(query, template_bytes());
    if (per_template) {
      per_template->sad.assign(size(), SadMatch::kNoMatch);
      per_template->offset.assign(size(), 0);
    }
    SadMatch best;
    double best_sad = kInfinity;
    for (std::size_t t = 0; t < size(); ++t) {
      const std::uint64_t diff = query_sum > sums_[t] ? query_sum - sums_[t] : sums_[t] - query_sum;
      if (diff > options.max_sum_difference) continue;
      ++best.templates_read;
      // With per-template results each template needs its own best, not the overall one.
      double own_sad = per_template ? kInfinity : best_sad;
      int own_offset = 0;
      if (!scan_offsets(query, templ(t), own_sad, own_offset)) continue;
      if (per_template) {
        per_template->sad[t] = static_cast<std::uint32_t>(own_sad);
        per_template->offset[t] = own_offset;
      }
      if (own_sad < best_sad) {
        best_sad = own_sad;
        best.template_index = static_cast<std::int64_t>(t);
        best.offset = own_offset;
        best.sad = static_cast<std::uint32_t>(own_sad);
      }
    }
    return best;
  }

  // match()'s loop over the listed templates (ascending, so strict < keeps the lowest index).
  SadMatch match_among(const std::uint8_t* query, const SadQuery& options,
                       const std::uint32_t* indices, std::size_t count) override {
    check_index_list("SadTemplateStore", indices, count, size());
    const std::uint64_t query_sum = pixel_sum(query, template_bytes());
    SadMatch best;
    double best_sad = kInfinity;
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t t = indices[i];
      const std::uint64_t diff = query_sum > sums_[t] ? query_sum - sums_[t] : sums_[t] - query_sum;
      if (diff > options.max_sum_difference) continue;
      ++best.templates_read;
      int offset = 0;
      if (!scan_offsets(query, templ(t), best_sad, offset)) continue;
      best.template_index = static_cast<std::int64_t>(t);
      best.offset = offset;
      best.sad = static_cast<std::uint32_t>(best_sad);
    }
    return best;
  }

  void min_sads(const std::uint8_t* query, const StoreRange* ranges, std::size_t count,
                std::uint32_t* out) override {
    for (std::size_t r = 0; r < count; ++r)
      check_read_range("SadTemplateStore", ranges[r].first, ranges[r].count, size(), "min_sads");
    for (std::size_t r = 0; r < count; ++r)
      for (std::size_t i = 0; i < ranges[r].count; ++i) {
        double sad = kInfinity;
        int offset = 0;
        scan_offsets(query, templ(ranges[r].first + i), sad, offset);
        *out++ = static_cast<std::uint32_t>(sad);
      }
  }

  void similarity(const std::uint8_t* queries, std::size_t count, std::uint32_t* out) override {
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint8_t* query = queries + i * template_bytes();
      for (std::size_t t = 0; t < size(); ++t) {
        double sad = kInfinity;
        int offset = 0;
        scan_offsets(query, templ(t), sad, offset);
        out[i * size() + t] = static_cast<std::uint32_t>(sad);
      }
    }
  }

 private:
  std::size_t template_bytes() const {
    return static_cast<std::size_t>(shape_.width) * shape_.height;
  }
  const std::uint8_t* templ(std::size_t t) const { return pixels_.data() + t * template_bytes(); }

  // Every offset of one template; lowers (best_sad, best_offset) when an offset is strictly
  // better. Returns whether it did.
  bool scan_offsets(const std::uint8_t* query, const std::uint8_t* templ, double& best_sad,
                    int& best_offset) const {
    const int last = shape_.panoramic ? shape_.width - 1 : 2 * shape_.shift;
    bool improved = false;
    for (int o = 0; o <= last; o += shape_.step) {
      const double sad = offset_sad(query, templ, o, best_sad);
      if (sad < best_sad) {
        best_sad = sad;
        best_offset = o;
        improved = true;
      }
    }
    return improved;
  }

  // SAD at offset o; stops after any row where the partial sum exceeds bound.
  double offset_sad(const std::uint8_t* query, const std::uint8_t* templ, int o,
                    double bound) const {
    const int width = shape_.width;
    const int shift = shape_.shift;
    double sum = 0.0;
    for (int y = 0; y < shape_.height && sum <= bound; ++y) {
      const std::uint8_t* q = query + static_cast<std::size_t>(y) * width;
      const std::uint8_t* t = templ + static_cast<std::size_t>(y) * width;
      if (shape_.panoramic) {
        // Query column c against template column (c + o) mod width.
        for (int c = 0; c < width; ++c)
          sum += std::fabs(static_cast<double>(q[c]) - static_cast<double>(t[(c + o) % width]));
      } else {
        // Query columns [S, X-S) against template columns [o, o + X - 2S).
        for (int c = 0; c < width - 2 * shift; ++c)
          sum += std::fabs(static_cast<double>(q[shift + c]) - static_cast<double>(t[o + c]));
      }
    }
    return sum;
  }

  std::vector<std::uint8_t> pixels_;  // row-major templates, back to back
  std::vector<std::uint64_t> sums_;   // each template's pixel sum (prefilter)
};

}  // namespace

std::unique_ptr<SadTemplateStore> make_sad_store(const SadShape& shape) {
  return std::make_unique<SadStore>(shape);
}

}  // namespace ratslam::engine::reference
