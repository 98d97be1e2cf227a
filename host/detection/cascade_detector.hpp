// A Haar or LBP cascade (Viola & Jones 2001) from an OpenCV cascade XML, e.g. the ones Debian's
// `opencv-data` package installs under /usr/share/opencv4/{haarcascades,lbpcascades}: an offline
// detector that needs no download. Each cascade has one label; boxes score 1 (cascades give no
// confidence), and min_neighbors is the acceptance rule instead.
#pragma once

#include <opencv2/objdetect.hpp>
#include <string>
#include <vector>

#include "detection/detection.hpp"

namespace ratslam::detection {

struct CascadeParams {
  std::string xml_path;       //!< cascade file
  std::string label;          //!< label of its boxes, e.g. "face"
  int max_width = 640;        //!< frames wider than this are downscaled first (0: full size)
  double scale_factor = 1.1;  //!< pyramid step (> 1)
  int min_neighbors = 4;      //!< overlapping raw hits a box needs
  int min_size_px = 24;       //!< smallest box side, px of the (downscaled) frame

  void validate() const;  //!< throws ParameterError naming the field
};

class CascadeDetector final : public ObjectDetector {
 public:
  //! Throws std::runtime_error naming the file if the cascade cannot be loaded.
  explicit CascadeDetector(const CascadeParams& params);
  std::vector<Detection> detect(const cv::Mat& bgr, std::size_t frame_index) override;
  std::string name() const override { return "cascade:" + params_.label; }

 private:
  CascadeParams params_;
  cv::CascadeClassifier cascade_;
};

//! Where Debian's opencv-data puts the cascades.
inline constexpr const char* kDebianCascadeDir = "/usr/share/opencv4";

}  // namespace ratslam::detection
