#include "frontends/semantic_run_settings.hpp"

#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <utility>
#include <vector>

#include "io/frame_source.hpp"

namespace ratslam::frontends {

SemanticViewCells::DepthSource depth_folder_source(const std::string& folder) {
  auto files = std::make_shared<std::vector<std::string>>(list_image_folder(folder));
  return [files, folder](std::size_t frame) {
    if (frame >= files->size())
      throw InputError("depth folder '" + folder + "' has " + std::to_string(files->size()) +
                       " images but frame " + std::to_string(frame) + " needs one");
    const std::string& path = (*files)[frame];
    cv::Mat depth = cv::imread(path, cv::IMREAD_ANYDEPTH);
    if (depth.empty()) throw InputError("cannot read depth image '" + path + "'");
    if (depth.depth() != CV_16U && depth.depth() != CV_32F)
      throw InputError("depth image '" + path + "' is not 16-bit or 32-bit float");
    return depth;
  };
}

std::unique_ptr<ViewCells> make_semantic_run_view_cells(const SemanticRunOptions& options,
                                                        const ViewTemplateParams& view,
                                                        const BackendMaker& backend) {
  std::shared_ptr<detection::ObjectDetector> detector = detection::make_detector(options.detector);
  SemanticViewCells::DepthSource depth;
  if (!options.depth_folder.empty()) depth = depth_folder_source(options.depth_folder);
  return std::make_unique<SemanticViewCells>(view, options.params, std::move(detector), backend(),
                                             std::move(depth));
}

SemanticStoreSettings store_settings_of(const SemanticRunOptions& options) {
  SemanticStoreSettings s;
  s.params = options.params;
  s.detector = options.detector.kind;
  s.yolo_confidence = options.detector.yolo.confidence_threshold;
  s.yolo_nms = options.detector.yolo.nms_threshold;
  s.depth_images = !options.depth_folder.empty();
  return s;
}

std::unique_ptr<ViewCells> semantic_localise_view_cells(const detection::DetectorOptions& given,
                                                        const std::string& store_settings,
                                                        const ViewTemplateParams& view,
                                                        const BackendMaker& backend) {
  SemanticStoreSettings settings;
  try {
    settings = parse_semantic_store_settings(store_settings);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("the map store's ") + e.what());
  }
  detection::DetectorOptions detector = given;
  if (detector.kind.empty()) detector.kind = settings.detector;
  if (detector.kind != settings.detector)
    throw std::invalid_argument("--detector " + detector.kind +
                                ": the map was made with detector '" + settings.detector +
                                "', whose labels this one would not share");
  detector.yolo.confidence_threshold = settings.yolo_confidence;
  detector.yolo.nms_threshold = settings.yolo_nms;
  return std::make_unique<SemanticViewCells>(view, settings.params,
                                             detection::make_detector(detector), backend());
}

}  // namespace ratslam::frontends
