// Several detectors run on the same frame, their boxes concatenated (the offline default: HOG
// people + OpenCV's cascades gives more than one label type, which eq. 2 of Deng et al. needs:
// with a single label type its weight 1 - c/sum(c) is 0 and the semantic term vanishes).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "detection/detection.hpp"

namespace ratslam::detection {

class DetectorSet final : public ObjectDetector {
 public:
  explicit DetectorSet(std::vector<std::unique_ptr<ObjectDetector>> detectors);
  std::vector<Detection> detect(const cv::Mat& bgr, std::size_t frame_index) override;
  std::string name() const override;

 private:
  std::vector<std::unique_ptr<ObjectDetector>> detectors_;
};

}  // namespace ratslam::detection
