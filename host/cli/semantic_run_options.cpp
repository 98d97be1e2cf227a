#include "cli/semantic_run_options.hpp"

#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "io/frame_source.hpp"

namespace ratslam::frontends {

void add_semantic_run_options(CLI::App* run, SemanticRunOptions& o) {
  const std::string g = "Semantic front end (--frontend semantic)";
  run->add_option("--detector", o.detector.kind,
                  "object detector: offline (HOG people + OpenCV cascades), hog, cascades, yolo "
                  "(--yolo-cfg/--yolo-weights/--yolo-names) or file (--detections)")
      ->check(CLI::IsMember(detection::detector_kinds()))
      ->capture_default_str()
      ->group(g);
  run->add_option("--yolo-cfg", o.detector.yolo.cfg_path, "Darknet YOLOv2 .cfg")
      ->check(CLI::ExistingFile)
      ->group(g);
  run->add_option("--yolo-weights", o.detector.yolo.weights_path, "Darknet .weights")
      ->check(CLI::ExistingFile)
      ->group(g);
  run->add_option("--yolo-names", o.detector.yolo.names_path, "class names, one per line")
      ->check(CLI::ExistingFile)
      ->group(g);
  run->add_option("--yolo-confidence", o.detector.yolo.confidence_threshold,
                  "YOLO box threshold on objectness x class probability")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str()
      ->group(g);
  run->add_option("--yolo-nms", o.detector.yolo.nms_threshold, "YOLO NMS IoU threshold")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str()
      ->group(g);
  run->add_option("--detections", o.detector.detections_file,
                  "detections file (.csv: frame,label,x,y,width,height[,score]; .jsonl)")
      ->check(CLI::ExistingFile)
      ->group(g);
  run->add_option("--cascade-dir", o.detector.cascade_dir,
                  "folder with haarcascades/ and lbpcascades/ (Debian opencv-data)")
      ->capture_default_str()
      ->group(g);
  run->add_option("--depth", o.depth_folder,
                  "depth image folder aligned with the colour frames (RGB-D): objects get a range")
      ->check(CLI::ExistingDirectory)
      ->group(g);
  run->add_option("--depth-scale", o.params.placement.depth_scale_m,
                  "metres per unit of 16-bit depth images")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(g);
  run->add_option("--hfov", o.params.placement.horizontal_fov_deg,
                  "camera horizontal field of view, degrees (object bearings)")
      ->check(CLI::Range(1.0, 179.0))
      ->capture_default_str()
      ->group(g);
  run->add_option("--semantic-alpha", o.params.alpha, "eq. 4 weight of the semantic error")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(g);
  run->add_option("--semantic-beta", o.params.beta, "eq. 4 weight of the SAD error")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(g);
  run->add_option("--semantic-recent", o.params.recent_templates_excluded,
                  "most recent templates never matched")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(g);
}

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

std::function<std::unique_ptr<ViewCells>(const SystemConfig&)> semantic_view_cells_factory(
    const SemanticRunOptions& options, const RunOptions& run) {
  const engine::BackendKind kind = run.backend;
  const engine::BackendOptions backend_options = run.backend_options;
  return [options, kind, backend_options](const SystemConfig& c) -> std::unique_ptr<ViewCells> {
    std::shared_ptr<detection::ObjectDetector> detector =
        detection::make_detector(options.detector);
    SemanticViewCells::DepthSource depth;
    if (!options.depth_folder.empty()) depth = depth_folder_source(options.depth_folder);
    return std::make_unique<SemanticViewCells>(
        c.view, options.params, std::move(detector),
        std::shared_ptr<engine::ComputeBackend>(engine::create_backend(kind, backend_options)),
        std::move(depth));
  };
}

}  // namespace ratslam::frontends
