// OpenCV's built-in HOG + linear SVM people detector (Dalal & Triggs 2005; the default
// 64x128 model shipped inside OpenCV), as an offline detector that needs no download.
// Boxes are labelled "person"; the SVM margin is mapped to a score in (0, 1) by a logistic.
#pragma once

#include <opencv2/objdetect.hpp>
#include <string>
#include <vector>

#include "detection/detection.hpp"

namespace ratslam::detection {

struct HogPeopleParams {
  //! Frames wider than this are downscaled before detection (speed; boxes are scaled back);
  //! 0 = full size. People must be at least 64x128 px after scaling.
  int max_width = 640;
  double hit_threshold = 0.0;  //!< SVM margin a window needs (OpenCV's default 0)
  double scale = 1.05;         //!< pyramid scale step (> 1)
  int window_stride = 8;       //!< px, multiple of the 8 px cell size
  double min_score = 0.5;      //!< boxes with logistic(margin) below this are dropped

  void validate() const;  //!< throws ParameterError naming the field
};

class HogPeopleDetector final : public ObjectDetector {
 public:
  explicit HogPeopleDetector(const HogPeopleParams& params = {});
  std::vector<Detection> detect(const cv::Mat& bgr, std::size_t frame_index) override;
  std::string name() const override { return "hog-people"; }

 private:
  HogPeopleParams params_;
  cv::HOGDescriptor hog_;
};

}  // namespace ratslam::detection
