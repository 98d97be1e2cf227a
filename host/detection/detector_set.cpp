#include "detection/detector_set.hpp"

#include <stdexcept>
#include <utility>

namespace ratslam::detection {

DetectorSet::DetectorSet(std::vector<std::unique_ptr<ObjectDetector>> detectors)
    : detectors_(std::move(detectors)) {
  if (detectors_.empty()) throw std::invalid_argument("DetectorSet: no detectors");
  for (const auto& d : detectors_)
    if (!d) throw std::invalid_argument("DetectorSet: null detector");
}

std::vector<Detection> DetectorSet::detect(const cv::Mat& bgr, std::size_t frame_index) {
  std::vector<Detection> all;
  for (const auto& d : detectors_) {
    std::vector<Detection> found = d->detect(bgr, frame_index);
    all.insert(all.end(), std::make_move_iterator(found.begin()),
               std::make_move_iterator(found.end()));
  }
  return all;
}

std::string DetectorSet::name() const {
  std::string n;
  for (const auto& d : detectors_) n += (n.empty() ? "" : "+") + d->name();
  return n;
}

}  // namespace ratslam::detection
