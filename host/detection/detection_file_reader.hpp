// Detections read from a file, so that any external detector (a YOLO run elsewhere, a labelling
// tool) can feed the semantic front end. One box per row, frames by 0-based stream index:
//
//   CSV (.csv), header first, columns in this order, score optional (default 1):
//     frame,label,x,y,width,height[,score]
//     12,person,310.5,200,40,120,0.87
//   JSON Lines (.jsonl or .json), one object per non-blank line:
//     {"frame": 12, "label": "person", "x": 310.5, "y": 200, "width": 40, "height": 120,
//      "score": 0.87}
//
// x, y: box centre in pixels of the colour frame; width, height > 0; score in [0, 1]. Frames with
// no rows have no detections. Blank lines and CSV lines starting with '#' are skipped.
#pragma once

#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "detection/detection.hpp"

namespace ratslam::detection {

//! A malformed detections file; what() names the file, the line and the problem.
class DetectionFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! All boxes of the file, by frame. Throws DetectionFileError (missing file, bad header, wrong
//! field count, non-numeric or out-of-range value, empty label) naming the line.
std::map<std::size_t, std::vector<Detection>> read_detections_file(const std::string& path);

class DetectionFileReader final : public ObjectDetector {
 public:
  //! Reads the whole file now (so a bad file fails before the run starts).
  explicit DetectionFileReader(const std::string& path);
  //! The file's boxes for frame_index (the image is not looked at).
  std::vector<Detection> detect(const cv::Mat& bgr, std::size_t frame_index) override;
  std::string name() const override { return "file:" + path_; }

 private:
  std::string path_;
  std::map<std::size_t, std::vector<Detection>> boxes_;
};

}  // namespace ratslam::detection
