// Builds the detector a run asks for (`ratslam run --detector ...`).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "detection/darknet_yolo_detector.hpp"
#include "detection/detection.hpp"

namespace ratslam::detection {

struct DetectorOptions {
  //! offline: HOG people + the cascades below; hog; cascades; yolo (needs yolo.*); file (needs
  //! detections_file); none (no boxes: an ablation of the semantic term).
  std::string kind = "offline";
  YoloParams yolo;
  std::string detections_file;
  //! Folder holding haarcascades/ and lbpcascades/ (Debian's opencv-data layout).
  std::string cascade_dir = "/usr/share/opencv4";
};

//! The detector kinds make_detector accepts.
std::vector<std::string> detector_kinds();

//! The offline cascades and their labels, relative to cascade_dir: frontal face "face", profile
//! face "face_profile", upper body "upper_body", full body "full_body", licence plate
//! "licence_plate".
std::vector<std::pair<std::string, std::string>> offline_cascades();

//! Throws std::invalid_argument for an unknown kind, std::runtime_error for missing files.
std::unique_ptr<ObjectDetector> make_detector(const DetectorOptions& options);

}  // namespace ratslam::detection
