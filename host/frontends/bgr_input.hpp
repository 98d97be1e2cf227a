// The 8-bit input the image stages take (ft saliency, HSI): grey, which they widen to BGR, or BGR.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

namespace ratslam::frontends {

//! `image` as 3-channel BGR: a CV_8UC1 image converted, a CV_8UC3 one shared as it is. Throws
//! std::invalid_argument naming `who` for any other type.
inline cv::Mat grey_or_bgr_as_bgr(const cv::Mat& image, const std::string& who) {
  cv::Mat bgr;
  if (image.type() == CV_8UC1)
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  else if (image.type() == CV_8UC3)
    bgr = image;
  else
    throw std::invalid_argument(who + ": need a CV_8UC1 or CV_8UC3 image");
  return bgr;
}

}  // namespace ratslam::frontends
