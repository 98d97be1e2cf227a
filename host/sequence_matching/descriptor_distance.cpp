// One pair's distance, as the column store measures it (sad_match.hpp, gist_distance.hpp).
#include "sequence_matching/descriptor_distance.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>

namespace ratslam::sequence_matching {

std::uint32_t best_sad(const engine::SadShape& shape, const std::uint8_t* query,
                       const std::uint8_t* stored) {
  const int width = shape.width;
  const int last = shape.panoramic ? width - 1 : 2 * shape.shift;
  const int compared = shape.panoramic ? width : width - 2 * shape.shift;
  std::uint32_t best = std::numeric_limits<std::uint32_t>::max();
  for (int o = 0; o <= last; o += shape.step) {
    std::uint32_t sum = 0;
    for (int y = 0; y < shape.height && sum < best; ++y) {
      const std::uint8_t* q = query + static_cast<std::size_t>(y) * width;
      const std::uint8_t* t = stored + static_cast<std::size_t>(y) * width;
      if (shape.panoramic) {
        // Query column c against stored column (c + o) mod width, in two straight runs.
        const int wrap = width - o;
        for (int c = 0; c < wrap; ++c) sum += static_cast<std::uint32_t>(std::abs(q[c] - t[c + o]));
        for (int c = wrap; c < width; ++c)
          sum += static_cast<std::uint32_t>(std::abs(q[c] - t[c - wrap]));
      } else {
        // Query columns [S, X-S) against stored columns [o, o + X - 2S).
        const std::uint8_t* qs = q + shape.shift;
        const std::uint8_t* ts = t + o;
        for (int c = 0; c < compared; ++c)
          sum += static_cast<std::uint32_t>(std::abs(qs[c] - ts[c]));
      }
    }
    if (sum < best) best = sum;
  }
  return best;
}

float descriptor_distance(const DescriptorLayout& layout, const void* query, const void* stored) {
  if (layout.bytes) {
    const double scale = 1.0 / (255.0 * layout.sad_shape.compared_pixels());
    return static_cast<float>(best_sad(layout.sad_shape, static_cast<const std::uint8_t*>(query),
                                       static_cast<const std::uint8_t*>(stored)) *
                              scale);
  }
  const auto* a = static_cast<const float*>(query);
  const auto* b = static_cast<const float*>(stored);
  double sum = 0.0;
  for (std::size_t i = 0; i < layout.dimension; ++i) {
    const double d = static_cast<double>(a[i]) - b[i];
    sum += d * d;
  }
  return static_cast<float>(std::sqrt(sum));
}

}  // namespace ratslam::sequence_matching
