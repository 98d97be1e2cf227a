#include "detection/hog_people_detector.hpp"

#include <cmath>
#include <stdexcept>

#include "common/parameter_check.hpp"

namespace ratslam::detection {

void HogPeopleParams::validate() const {
  check_range("hog_max_width", max_width, 0, 100000);
  check_range("hog_hit_threshold", hit_threshold, -10.0, 10.0);
  check_range("hog_scale", scale, 1.001, 4.0);
  check_rule(window_stride > 0 && window_stride % 8 == 0, "hog_window_stride",
             "must be a positive multiple of 8");
  check_range("hog_min_score", min_score, 0.0, 1.0);
}

HogPeopleDetector::HogPeopleDetector(const HogPeopleParams& params)
    : params_((params.validate(), params)) {
  hog_.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
}

std::vector<Detection> HogPeopleDetector::detect(const cv::Mat& bgr, std::size_t) {
  if (bgr.empty() || bgr.depth() != CV_8U)
    throw std::invalid_argument("HogPeopleDetector: expected an 8-bit image");
  double back = 1.0;
  const cv::Mat image = limit_width(bgr, params_.max_width, back);
  std::vector<Detection> out;
  if (image.cols < hog_.winSize.width || image.rows < hog_.winSize.height) return out;
  std::vector<cv::Rect> found;
  std::vector<double> weights;
  hog_.detectMultiScale(image, found, weights, params_.hit_threshold,
                        cv::Size(params_.window_stride, params_.window_stride), cv::Size(),
                        params_.scale, 2.0, false);
  for (std::size_t i = 0; i < found.size(); ++i) {
    const double margin = i < weights.size() ? weights[i] : 0.0;
    const double score = 1.0 / (1.0 + std::exp(-margin));
    if (score < params_.min_score) continue;
    const cv::Rect& r = found[i];
    out.push_back({"person", r.x + r.width / 2.0, r.y + r.height / 2.0, double(r.width),
                   double(r.height), score});
  }
  scale_detections(out, back);
  return out;
}

}  // namespace ratslam::detection
