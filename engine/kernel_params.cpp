// Validation and derived sizes of the kernels' parameter structs (sad_match.hpp,
// posecell_step.hpp, sequence_search.hpp) and the distance-column check (column_check.hpp),
// shared by every backend.
#include <cmath>
#include <stdexcept>
#include <string>

#include "column_check.hpp"
#include "ratslam/engine/posecell_step.hpp"
#include "ratslam/engine/sad_match.hpp"
#include "ratslam/engine/sequence_search.hpp"

namespace ratslam::engine {

int SadShape::offset_count() const {
  const int span = panoramic ? width - 1 : 2 * shift;  // largest offset allowed
  return span / step + 1;
}

int SadShape::compared_pixels() const {
  return panoramic ? width * height : (width - 2 * shift) * height;
}

void SadShape::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("SadShape: " + what); };
  if (width < 1) fail("width must be >= 1");
  if (height < 1) fail("height must be >= 1");
  if (step < 1) fail("step must be >= 1");
  if (shift < 0) fail("shift must be >= 0");
  if (!panoramic && width <= 2 * shift) fail("width must exceed 2*shift in normal mode");
  // SAD sums (at most 255 per pixel) must fit 32 bits.
  if (static_cast<long long>(width) * height > 16'000'000) fail("template too large");
}

void PoseCellStepParams::validate() const {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("PoseCellStepParams: " + what);
  };
  if (dim_xy < 1 || dim_th < 1) fail("dimensions must be >= 1");
  if (excite_dim < 1 || excite_dim % 2 == 0) fail("excite_dim must be odd and >= 1");
  if (inhibit_dim < 1 || inhibit_dim % 2 == 0) fail("inhibit_dim must be odd and >= 1");
  const auto cube = [](int d) { return static_cast<std::size_t>(d) * d * d; };
  if (excite_weights.size() != cube(excite_dim)) fail("excite_weights must hold excite_dim^3");
  if (inhibit_weights.size() != cube(inhibit_dim)) fail("inhibit_weights must hold inhibit_dim^3");
  if (!(global_inhibition >= 0)) fail("global_inhibition must be >= 0");
}

std::vector<double> gaussian_kernel_3d(int side, double sigma) {
  if (side < 1 || side % 2 == 0)
    throw std::invalid_argument("gaussian_kernel_3d: side must be odd and >= 1");
  if (!(sigma > 0)) throw std::invalid_argument("gaussian_kernel_3d: sigma must be > 0");
  std::vector<double> w;
  w.reserve(static_cast<std::size_t>(side) * side * side);
  const int c = side / 2;
  double total = 0.0;
  for (int k = 0; k < side; ++k)
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i) {
        const double d2 = (i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c);
        w.push_back(std::exp(-d2 / (2.0 * sigma * sigma)));
        total += w.back();
      }
  for (double& v : w) v /= total;
  return w;
}

void SequenceSearchParams::validate() const {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("SequenceSearchParams: " + what);
  };
  if (length < 1) fail("length must be >= 1 (got " + std::to_string(length) + ")");
  if (speeds.empty()) fail("speeds must not be empty");
  for (double v : speeds)
    if (!std::isfinite(v) || v <= 0.0 || v > 16.0)
      fail("each speed must be in (0, 16] (got " + std::to_string(v) + ")");
  if (enhancement_radius < 0 || enhancement_radius > kMaxEnhancementRadius)
    fail("enhancement_radius must be in [0, " + std::to_string(kMaxEnhancementRadius) + "] (got " +
         std::to_string(enhancement_radius) + ")");
  if (uniqueness_radius < 0)
    fail("uniqueness_radius must be >= 0 (got " + std::to_string(uniqueness_radius) + ")");
}

std::vector<std::int32_t> SequenceSearchParams::line_offsets() const {
  std::vector<std::int32_t> offsets;
  offsets.reserve(speeds.size() * static_cast<std::size_t>(length));
  for (double v : speeds)
    for (int k = 0; k < length; ++k)
      offsets.push_back(static_cast<std::int32_t>(std::floor(v * k + 0.5)));
  return offsets;
}

void check_column(const float* distances, std::size_t n) {
  if (n == 0) throw std::invalid_argument("SequenceSearch::push_column: empty column");
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(distances[i]))
      throw std::invalid_argument("SequenceSearch::push_column: distance " + std::to_string(i) +
                                  " is not finite");
}

void check_search_ready(std::size_t columns, std::size_t length) {
  if (columns != length)
    throw std::logic_error("SequenceSearch::search: " + std::to_string(columns) + " of " +
                           std::to_string(length) + " columns pushed");
}

}  // namespace ratslam::engine
