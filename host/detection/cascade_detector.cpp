#include "detection/cascade_detector.hpp"

#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "common/parameter_check.hpp"

namespace ratslam::detection {

void CascadeParams::validate() const {
  check_rule(!xml_path.empty(), "cascade_xml", "a cascade XML file is required");
  check_rule(!label.empty(), "cascade_label", "a label is required");
  check_range("cascade_max_width", max_width, 0, 100000);
  check_range("cascade_scale_factor", scale_factor, 1.001, 4.0);
  check_range("cascade_min_neighbors", min_neighbors, 0, 1000);
  check_range("cascade_min_size_px", min_size_px, 1, 100000);
}

CascadeDetector::CascadeDetector(const CascadeParams& params)
    : params_((params.validate(), params)) {
  if (!std::filesystem::is_regular_file(params_.xml_path))
    throw std::runtime_error("cascade file '" + params_.xml_path +
                             "' does not exist (Debian: apt-get install opencv-data)");
  if (!cascade_.load(params_.xml_path))
    throw std::runtime_error("cannot load cascade '" + params_.xml_path + "'");
}

std::vector<Detection> CascadeDetector::detect(const cv::Mat& bgr, std::size_t) {
  if (bgr.empty() || bgr.depth() != CV_8U)
    throw std::invalid_argument("CascadeDetector: expected an 8-bit image");
  double back = 1.0;
  const cv::Mat image = limit_width(bgr, params_.max_width, back);
  cv::Mat grey;
  if (image.channels() == 1)
    grey = image;
  else
    cv::cvtColor(image, grey, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  cv::equalizeHist(grey, grey);
  std::vector<cv::Rect> found;
  cascade_.detectMultiScale(grey, found, params_.scale_factor, params_.min_neighbors, 0,
                            cv::Size(params_.min_size_px, params_.min_size_px));
  std::vector<Detection> out;
  for (const cv::Rect& r : found)
    out.push_back({params_.label, r.x + r.width / 2.0, r.y + r.height / 2.0, double(r.width),
                   double(r.height), 1.0});
  scale_detections(out, back);
  return out;
}

}  // namespace ratslam::detection
