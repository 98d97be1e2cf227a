#include "frontends/guided_filter.hpp"

#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace ratslam::frontends {

cv::Mat guided_filter(const cv::Mat& guide, const cv::Mat& input, int radius, double eps) {
  if (guide.empty() || guide.type() != CV_32FC1 || input.type() != CV_32FC1 ||
      guide.size() != input.size())
    throw std::invalid_argument("guided_filter: need two non-empty CV_32FC1 planes of one size");
  if (radius < 1 || eps < 0.0)
    throw std::invalid_argument("guided_filter: need radius >= 1 and eps >= 0");
  const cv::Size window(2 * radius + 1, 2 * radius + 1);
  // Scratch planes kept per thread: fresh full-frame temporaries cost more in page faults
  // than the arithmetic. Every operation writes its whole output, so results do not depend on
  // what the buffers held before.
  thread_local cv::Mat mean_i, mean_p, corr_ip, corr_ii, tmp, a, b;
  auto box = [&](const cv::Mat& m, cv::Mat& out) {
    cv::boxFilter(m, out, CV_32F, window, cv::Point(-1, -1), true, cv::BORDER_REFLECT);
  };
  box(guide, mean_i);
  box(input, mean_p);
  cv::multiply(guide, input, tmp);
  box(tmp, corr_ip);
  cv::multiply(guide, guide, tmp);
  box(tmp, corr_ii);
  cv::multiply(mean_i, mean_p, tmp);
  cv::subtract(corr_ip, tmp, corr_ip);  // cov(I, p)
  cv::multiply(mean_i, mean_i, tmp);
  cv::subtract(corr_ii, tmp, corr_ii);  // var(I)
  cv::add(corr_ii, cv::Scalar(eps), corr_ii);
  cv::divide(corr_ip, corr_ii, a);
  cv::multiply(a, mean_i, tmp);
  cv::subtract(mean_p, tmp, b);
  box(a, corr_ip);  // mean of a
  box(b, corr_ii);  // mean of b
  cv::Mat q;
  cv::multiply(corr_ip, guide, q);
  cv::add(q, corr_ii, q);
  return q;
}

}  // namespace ratslam::frontends
