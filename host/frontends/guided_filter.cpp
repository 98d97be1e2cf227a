#include "frontends/guided_filter.hpp"

#include <stdexcept>

#include "frontends/box_mean.hpp"

namespace ratslam::frontends {
cv::Mat guided_filter(const cv::Mat& guide, const cv::Mat& input, int radius, double eps) {
  cv::Mat q;
  guided_filter(guide, input, radius, eps, q);
  return q;
}

// long: He et al.'s guided filter as one sequence of fused per-pixel passes and box means over
// the same per-thread scratch planes.
void guided_filter(const cv::Mat& guide, const cv::Mat& input, int radius, double eps,
                   cv::Mat& out) {
  if (guide.empty() || guide.type() != CV_32FC1 || input.type() != CV_32FC1 ||
      guide.size() != input.size())
    throw std::invalid_argument("guided_filter: need two non-empty CV_32FC1 planes of one size");
  if (radius < 1 || eps < 0.0)
    throw std::invalid_argument("guided_filter: need radius >= 1 and eps >= 0");
  if (out.data == guide.data || out.data == input.data)
    throw std::invalid_argument("guided_filter: the output must not share the input's data");
  const bool self_guided = guide.data == input.data && guide.step == input.step;
  const int rows = guide.rows, cols = guide.cols;
  const float e = static_cast<float>(eps);
  // Scratch planes kept per thread: fresh full-frame temporaries cost more in page faults
  // than the arithmetic. Every step writes its whole output, so results do not depend on
  // what the buffers held before.
  thread_local cv::Mat moments, means, coeffs, coeff_means;
  // Per pixel: (I, I^2), or (I, p, I p, I^2) with a separate guide; then their box means.
  moments.create(rows, cols, self_guided ? CV_32FC2 : CV_32FC4);
  for (int y = 0; y < rows; ++y) {
    const float* gi = guide.ptr<float>(y);
    const float* pi = input.ptr<float>(y);
    float* m = moments.ptr<float>(y);
    if (self_guided) {
      for (int x = 0; x < cols; ++x) {
        m[2 * x] = gi[x];
        m[2 * x + 1] = gi[x] * gi[x];
      }
    } else {
      for (int x = 0; x < cols; ++x) {
        m[4 * x] = gi[x];
        m[4 * x + 1] = pi[x];
        m[4 * x + 2] = gi[x] * pi[x];
        m[4 * x + 3] = gi[x] * gi[x];
      }
    }
  }
  box_mean(moments, means, radius);
  // Per window: a = cov(I, p) / (var(I) + eps), b = mean(p) - a mean(I); then their box means.
  coeffs.create(rows, cols, CV_32FC2);
  for (int y = 0; y < rows; ++y) {
    const float* m = means.ptr<float>(y);
    float* ab = coeffs.ptr<float>(y);
    for (int x = 0; x < cols; ++x) {
      float mean_i, mean_p, corr_ip, corr_ii;
      if (self_guided) {
        mean_i = mean_p = m[2 * x];
        corr_ip = corr_ii = m[2 * x + 1];
      } else {
        mean_i = m[4 * x];
        mean_p = m[4 * x + 1];
        corr_ip = m[4 * x + 2];
        corr_ii = m[4 * x + 3];
      }
      const float a = (corr_ip - mean_i * mean_p) / ((corr_ii - mean_i * mean_i) + e);
      ab[2 * x] = a;
      ab[2 * x + 1] = mean_p - a * mean_i;
    }
  }
  box_mean(coeffs, coeff_means, radius);
  out.create(rows, cols, CV_32FC1);
  for (int y = 0; y < rows; ++y) {
    const float* gi = guide.ptr<float>(y);
    const float* ab = coeff_means.ptr<float>(y);
    float* q = out.ptr<float>(y);
    for (int x = 0; x < cols; ++x) q[x] = ab[2 * x] * gi[x] + ab[2 * x + 1];
  }
}

}  // namespace ratslam::frontends
