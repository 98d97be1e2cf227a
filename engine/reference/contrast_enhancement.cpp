// Reference contrast enhancement (sequence_search.hpp): the window's mean and population
// standard deviation summed directly in double, for every entry on its own.
#include <algorithm>
#include <cmath>

#include "reference/reference_kernels.hpp"

namespace ratslam::engine::reference {

void contrast_enhancement(const float* distances, std::size_t n, int radius, float* enhanced) {
  const std::size_t r = static_cast<std::size_t>(radius);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i > r ? i - r : 0;
    const std::size_t hi = std::min(n - 1, i + r);
    double sum = 0.0;
    for (std::size_t w = lo; w <= hi; ++w) sum += distances[w];
    const double count = static_cast<double>(hi - lo + 1);
    const double mean = sum / count;
    double squares = 0.0;
    for (std::size_t w = lo; w <= hi; ++w) {
      const double d = distances[w] - mean;
      squares += d * d;
    }
    const double spread = std::sqrt(squares / count);
    enhanced[i] = spread <= 1e-12 * std::max(1.0, std::abs(mean))
                      ? 0.0f
                      : static_cast<float>((distances[i] - mean) / spread);
  }
}

}  // namespace ratslam::engine::reference
