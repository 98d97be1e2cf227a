// One pair's distance, as the column store measures it (sad_match.hpp, gist_distance.hpp).
#include "sequence_matching/descriptor_distance.hpp"

#include <cmath>

namespace ratslam::sequence_matching {

double sad_scale(const DescriptorLayout& layout) {
  return 1.0 / (255.0 * layout.sad_shape.compared_pixels());
}

float sad_distance(const DescriptorLayout& layout, std::uint32_t sad) {
  float d = 0.0f;
  sad_distances(layout, &sad, 1, &d);
  return d;
}

void sad_distances(const DescriptorLayout& layout, const std::uint32_t* sads, std::size_t n,
                   float* out) {
  const double scale = sad_scale(layout);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<float>(sads[i] * scale);
}

float descriptor_distance(const DescriptorLayout& layout, const void* query, const void* stored) {
  if (layout.bytes)
    return sad_distance(layout,
                        engine::best_sad(layout.sad_shape, static_cast<const std::uint8_t*>(query),
                                         static_cast<const std::uint8_t*>(stored)));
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
