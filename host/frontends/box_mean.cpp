#include "frontends/box_mean.hpp"

#include <stdexcept>
#include <vector>

namespace ratslam::frontends {
namespace {

constexpr int kBlock = 16;  // outputs summed together, in a local array the compiler vectorises

// out[j] = sum over k < taps of in[k][j + k * stride], j < n: the taps' sum for one row, in
// blocks of kBlock outputs (the last partial block one value at a time).
void sum_taps(const float* const* in, int taps, int stride, int n, float scale, float* out) {
  int j = 0;
  for (; j + kBlock <= n; j += kBlock) {
    float sum[kBlock] = {};
    for (int k = 0; k < taps; ++k) {
      const float* tap = in[k] + j + k * stride;
      for (int l = 0; l < kBlock; ++l) sum[l] += tap[l];
    }
    for (int l = 0; l < kBlock; ++l) out[j + l] = sum[l] * scale;
  }
  for (; j < n; ++j) {
    float sum = 0.0f;
    for (int k = 0; k < taps; ++k) sum += in[k][j + k * stride];
    out[j] = sum * scale;
  }
}

}  // namespace

void box_mean(const cv::Mat& src, cv::Mat& dst, int radius) {
  if (src.empty() || src.depth() != CV_32F)
    throw std::invalid_argument("box_mean: need a non-empty CV_32F plane");
  if (radius < 1) throw std::invalid_argument("box_mean: need radius >= 1");
  if (dst.data == src.data) throw std::invalid_argument("box_mean: dst must not share src's data");
  const int rows = src.rows, cols = src.cols, channels = src.channels();
  const int width = cols * channels;  // floats per row
  const int taps = 2 * radius + 1;
  const auto reflect = [](int i, int n) { return cv::borderInterpolate(i, n, cv::BORDER_REFLECT); };
  dst.create(src.size(), src.type());

  // Per output row: the vertical sum of the window's rows (reflected at the top and bottom)
  // into the middle of a padded row, its borders reflected, then the horizontal sum of that.
  std::vector<const float*> window(taps), shifted(taps);
  std::vector<float> padded(static_cast<std::size_t>(cols + 2 * radius) * channels);
  float* interior = padded.data() + static_cast<std::size_t>(radius) * channels;
  for (int k = 0; k < taps; ++k) shifted[k] = padded.data();  // tap k is offset k * channels
  for (int y = 0; y < rows; ++y) {
    for (int k = 0; k < taps; ++k) window[k] = src.ptr<float>(reflect(y - radius + k, rows));
    sum_taps(window.data(), taps, 0, width, 1.0f, interior);
    for (int x = -radius; x < 0; ++x)
      for (int c = 0; c < channels; ++c)
        interior[x * channels + c] = interior[reflect(x, cols) * channels + c];
    for (int x = cols; x < cols + radius; ++x)
      for (int c = 0; c < channels; ++c)
        interior[x * channels + c] = interior[reflect(x, cols) * channels + c];
    sum_taps(shifted.data(), taps, channels, width, 1.0f / static_cast<float>(taps * taps),
             dst.ptr<float>(y));
  }
}

}  // namespace ratslam::frontends
