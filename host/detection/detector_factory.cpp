#include "detection/detector_factory.hpp"

#include <filesystem>
#include <stdexcept>

#include "detection/cascade_detector.hpp"
#include "detection/detection_file_reader.hpp"
#include "detection/detector_set.hpp"
#include "detection/hog_people_detector.hpp"

namespace ratslam::detection {
namespace {

std::vector<std::unique_ptr<ObjectDetector>> cascades(const std::string& dir) {
  std::vector<std::unique_ptr<ObjectDetector>> out;
  for (const auto& [file, label] : offline_cascades()) {
    CascadeParams p;
    p.xml_path = (std::filesystem::path(dir) / file).string();
    p.label = label;
    out.push_back(std::make_unique<CascadeDetector>(p));
  }
  return out;
}

// "none": sees nothing (the semantic view cells then reduce to SAD with the recent-template rule).
class NoDetector final : public ObjectDetector {
 public:
  std::vector<Detection> detect(const cv::Mat&, std::size_t) override { return {}; }
  std::string name() const override { return "none"; }
};

}  // namespace

std::vector<std::string> detector_kinds() {
  return {"offline", "hog", "cascades", "yolo", "file", "none"};
}

std::vector<std::pair<std::string, std::string>> offline_cascades() {
  return {{"haarcascades/haarcascade_frontalface_default.xml", "face"},
          {"lbpcascades/lbpcascade_profileface.xml", "face_profile"},
          {"haarcascades/haarcascade_upperbody.xml", "upper_body"},
          {"haarcascades/haarcascade_fullbody.xml", "full_body"},
          {"haarcascades/haarcascade_russian_plate_number.xml", "licence_plate"}};
}

std::unique_ptr<ObjectDetector> make_detector(const DetectorOptions& o) {
  if (o.kind == "hog") return std::make_unique<HogPeopleDetector>();
  if (o.kind == "cascades") return std::make_unique<DetectorSet>(cascades(o.cascade_dir));
  if (o.kind == "offline") {
    std::vector<std::unique_ptr<ObjectDetector>> all = cascades(o.cascade_dir);
    all.insert(all.begin(), std::make_unique<HogPeopleDetector>());
    return std::make_unique<DetectorSet>(std::move(all));
  }
  if (o.kind == "none") return std::make_unique<NoDetector>();
  if (o.kind == "yolo") return std::make_unique<DarknetYoloDetector>(o.yolo);
  if (o.kind == "file") {
    if (o.detections_file.empty())
      throw std::invalid_argument("detector 'file' needs a detections file (--detections)");
    return std::make_unique<DetectionFileReader>(o.detections_file);
  }
  std::string valid;
  for (const auto& k : detector_kinds()) valid += (valid.empty() ? "" : ", ") + k;
  throw std::invalid_argument("unknown detector '" + o.kind + "' (valid: " + valid + ")");
}

}  // namespace ratslam::detection
