#include "frontends/ft_saliency.hpp"

#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "frontends/bgr_input.hpp"

namespace ratslam::frontends {

cv::Mat ft_saliency(const cv::Mat& image) {
  const cv::Mat bgr = grey_or_bgr_as_bgr(image, "ft_saliency");
  cv::Mat lab;
  bgr.convertTo(lab, CV_32FC3, 1.0 / 255.0);
  cv::cvtColor(lab, lab, cv::COLOR_BGR2Lab);
  const cv::Scalar mean = cv::mean(lab);
  cv::Mat blurred;
  cv::GaussianBlur(lab, blurred, cv::Size(5, 5), 0.0, 0.0, cv::BORDER_REFLECT);
  cv::Mat diff = blurred - mean;
  cv::Mat sq;
  cv::multiply(diff, diff, sq);
  std::vector<cv::Mat> planes;
  cv::split(sq, planes);
  cv::Mat dist = planes[0] + planes[1] + planes[2];
  cv::sqrt(dist, dist);
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(dist, &lo, &hi);
  cv::Mat out;
  if (hi > lo)
    dist.convertTo(out, CV_8UC1, 255.0 / (hi - lo), -255.0 * lo / (hi - lo));
  else
    out = cv::Mat::zeros(dist.size(), CV_8UC1);
  return out;
}

}  // namespace ratslam::frontends
