// Object detections: labelled boxes in image pixels, and the one interface every detector
// (YOLOv2 through OpenCV DNN, a detections file, HOG people, Haar/LBP cascades) implements.
// The semantic front end (Deng et al. 2023) only sees these boxes: s_i = [type, x, y, w, h].
#pragma once

#include <cstddef>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace ratslam::detection {

//! One labelled box. Coordinates are pixels of the frame given to detect(), origin top-left.
struct Detection {
  std::string label;    //!< object type, e.g. "person"
  double x = 0.0;       //!< box centre, px
  double y = 0.0;       //!< box centre, px
  double width = 0.0;   //!< px
  double height = 0.0;  //!< px
  double score = 1.0;   //!< detector confidence in [0, 1]
};

class ObjectDetector {
 public:
  virtual ~ObjectDetector() = default;
  //! Boxes in the 8-bit BGR frame `frame_index` (0-based position in the stream). Detectors that
  //! read precomputed boxes use the index; image detectors use the pixels.
  virtual std::vector<Detection> detect(const cv::Mat& bgr, std::size_t frame_index) = 0;
  //! Short description for logs, e.g. "hog-people".
  virtual std::string name() const = 0;
};

//! Scales boxes found on a resized copy back to the original frame (factor = original/resized).
void scale_detections(std::vector<Detection>& boxes, double factor);

//! A copy of `bgr` no wider than max_width (aspect kept; max_width <= 0: unchanged) and the
//! factor that maps its pixels back to the original.
cv::Mat limit_width(const cv::Mat& bgr, int max_width, double& factor_back);

}  // namespace ratslam::detection
