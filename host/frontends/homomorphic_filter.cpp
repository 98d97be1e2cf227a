#include "frontends/homomorphic_filter.hpp"

#include <cmath>
#include <stdexcept>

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

cv::Mat HomomorphicFilter::apply(const cv::Mat& intensity) {
  if (intensity.empty() || intensity.type() != CV_32FC1)
    throw std::invalid_argument("HomomorphicFilter::apply: need a non-empty CV_32FC1 plane");
  if (!filter_ || filter_->size() != intensity.size())
    filter_ = std::make_unique<RealEvenFilter>(transfer_function(intensity.rows, intensity.cols),
                                               params_.fft);
  cv::Mat& z = log_;  // buffer reused between frames (page faults cost more than the maths)
  intensity.convertTo(z, CV_32F, 255.0, 1.0);  // 1 + 255 I: ln stays finite at I = 0
  cv::log(z, z);                               // eq. 6
  cv::Mat filtered = filter_->apply(z);        // eq. 7, 10, 11 (H is real and even)
  cv::exp(filtered, filtered);                 // eq. 12
  filtered.convertTo(filtered, CV_32F, 1.0 / 255.0, -1.0 / 255.0);
  if (params_.stretch) {
    // exp of the boosted high frequencies is heavy-tailed, so a min..max stretch would be set
    // by a few pixels: map mean -/+ stretch_sigmas standard deviations to 0 / 1 instead.
    cv::Scalar mean, sd;
    cv::meanStdDev(filtered, mean, sd);
    const double span = 2.0 * params_.stretch_sigmas * sd[0];
    if (span > 0.0)
      filtered.convertTo(filtered, CV_32F, 1.0 / span, 0.5 - mean[0] / span);
    else
      filtered.setTo(0.5);
  }
  cv::min(cv::max(filtered, 0.0), 1.0, filtered);
  return filtered;
}

}  // namespace ratslam::frontends
