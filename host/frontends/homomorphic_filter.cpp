#include "frontends/homomorphic_filter.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core/hal/hal.hpp>
#include <stdexcept>
#include <vector>

namespace ratslam::frontends {

double homomorphic_gain(const HomomorphicParams& p, double d) {
  return (p.r_high - p.r_low) * (1.0 - std::exp(-p.c * (d * d) / (p.d0 * p.d0))) + p.r_low;
}

HomomorphicFilter::HomomorphicFilter(const HomomorphicParams& params) : params_(params) {
  params_.validate();
}

cv::Mat HomomorphicFilter::transfer_function(int rows, int cols) const {
  cv::Mat h(rows, cols, CV_32FC1);
  for (int v = 0; v < rows; ++v) {
    const double dv = v <= rows / 2 ? v : v - rows;
    float* row = h.ptr<float>(v);
    for (int u = 0; u < cols; ++u) {
      const double du = u <= cols / 2 ? u : u - cols;
      row[u] = static_cast<float>(homomorphic_gain(params_, std::sqrt(du * du + dv * dv)));
    }
  }
  return h;
}

void HomomorphicFilter::log_intensity(const float* intensity, float* z, int n) {
  for (int x = 0; x < n; ++x) z[x] = 255.0f * intensity[x] + 1.0f;
  cv::hal::log32f(z, z, n);  // OpenCV's vectorised ln (what cv::log runs)
}

cv::Mat HomomorphicFilter::apply(const cv::Mat& intensity) {
  if (intensity.empty() || intensity.type() != CV_32FC1)
    throw std::invalid_argument("HomomorphicFilter::apply: need a non-empty CV_32FC1 plane");
  // Buffers reused between frames (page faults cost more than the maths).
  log_.create(intensity.size(), CV_32FC1);
  for (int y = 0; y < intensity.rows; ++y)
    log_intensity(intensity.ptr<float>(y), log_.ptr<float>(y), intensity.cols);
  const OutputMap map = filter_log(log_, linear_);
  cv::Mat out(intensity.size(), CV_32FC1);
  for (int y = 0; y < out.rows; ++y) {
    const float* in = linear_.ptr<float>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < out.cols; ++x) o[x] = map(in[x]);
  }
  return out;
}

HomomorphicFilter::OutputMap HomomorphicFilter::filter_log(const cv::Mat& log_intensity,
                                                           cv::Mat& linear) {
  if (log_intensity.empty() || log_intensity.type() != CV_32FC1)
    throw std::invalid_argument("HomomorphicFilter::filter_log: need a non-empty CV_32FC1 plane");
  if (!filter_ || filter_->size() != log_intensity.size())
    filter_ = std::make_unique<RealEvenFilter>(
        transfer_function(log_intensity.rows, log_intensity.cols), params_.fft);
  filter_->apply(log_intensity, linear);  // eq. 7, 10, 11 (H is real and even)
  // eq. 12 and the move back to [0, 1], in place, row by row; per-row sums for the stretch
  // (added up in row order afterwards, so the result does not depend on the thread count).
  const int rows = linear.rows, cols = linear.cols;
  std::vector<double> row_sum(rows), row_sum_sq(rows);
  tbb::parallel_for(tbb::blocked_range<int>(0, rows), [&](const tbb::blocked_range<int>& range) {
    for (int y = range.begin(); y < range.end(); ++y) {
      float* v = linear.ptr<float>(y);
      cv::hal::exp32f(v, v, cols);
      double sum = 0.0, sum_sq = 0.0;
      for (int x = 0; x < cols; ++x) {
        v[x] = (v[x] - 1.0f) * (1.0f / 255.0f);
        sum += v[x];
        sum_sq += static_cast<double>(v[x]) * v[x];
      }
      row_sum[y] = sum;
      row_sum_sq[y] = sum_sq;
    }
  });
  OutputMap map;
  if (params_.stretch) {
    // exp of the boosted high frequencies is heavy-tailed, so a min..max stretch would be set
    // by a few pixels: map mean -/+ stretch_sigmas standard deviations to 0 / 1 instead.
    double sum = 0.0, sum_sq = 0.0;
    for (int y = 0; y < rows; ++y) {
      sum += row_sum[y];
      sum_sq += row_sum_sq[y];
    }
    const double n = static_cast<double>(linear.total());
    const double mean = sum / n;
    const double sd = std::sqrt(std::max(sum_sq / n - mean * mean, 0.0));
    const double span = 2.0 * params_.stretch_sigmas * sd;
    if (span > 0.0) {
      map.scale = static_cast<float>(1.0 / span);
      map.offset = static_cast<float>(0.5 - mean / span);
    } else {
      map.scale = 0.0f;
      map.offset = 0.5f;
    }
  }
  return map;
}

}  // namespace ratslam::frontends
