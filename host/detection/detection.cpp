#include "detection/detection.hpp"

#include <opencv2/imgproc.hpp>

namespace ratslam::detection {

void scale_detections(std::vector<Detection>& boxes, double factor) {
  for (Detection& d : boxes) {
    d.x *= factor;
    d.y *= factor;
    d.width *= factor;
    d.height *= factor;
  }
}

cv::Mat limit_width(const cv::Mat& bgr, int max_width, double& factor_back) {
  factor_back = 1.0;
  if (max_width <= 0 || bgr.cols <= max_width) return bgr;
  const double scale = static_cast<double>(max_width) / bgr.cols;
  cv::Mat small;
  cv::resize(bgr, small, cv::Size(max_width, std::max(1, cvRound(bgr.rows * scale))), 0, 0,
             cv::INTER_AREA);
  factor_back = static_cast<double>(bgr.cols) / small.cols;
  return small;
}

}  // namespace ratslam::detection
