#include "cli/semantic_run_options.hpp"

#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "io/frame_source.hpp"
#include "ratslam/engine/backend.hpp"

namespace ratslam::frontends {

namespace {

// --yolo-*, --detections, --cascade-dir (--detector is added by the callers: its default differs).
void add_detector_input_options(CLI::App* run, detection::DetectorOptions& d, const std::string& g,
                                bool thresholds) {
  run->add_option("--yolo-cfg", d.yolo.cfg_path, "Darknet YOLOv2 .cfg")
      ->check(CLI::ExistingFile)
      ->group(g);
  run->add_option("--yolo-weights", d.yolo.weights_path, "Darknet .weights")
      ->check(CLI::ExistingFile)
      ->group(g);
  run->add_option("--yolo-names", d.yolo.names_path, "class names, one per line")
      ->check(CLI::ExistingFile)
      ->group(g);
  if (thresholds) {
    run->add_option("--yolo-confidence", d.yolo.confidence_threshold,
                    "YOLO box threshold on objectness x class probability")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str()
        ->group(g);
    run->add_option("--yolo-nms", d.yolo.nms_threshold, "YOLO NMS IoU threshold")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str()
        ->group(g);
  }
  run->add_option("--detections", d.detections_file,
                  "detections file (.csv: frame,label,x,y,width,height[,score]; .jsonl)")
      ->check(CLI::ExistingFile)
      ->group(g);
  run->add_option("--cascade-dir", d.cascade_dir,
                  "folder with haarcascades/ and lbpcascades/ (Debian opencv-data)")
      ->capture_default_str()
      ->group(g);
}

}  // namespace

void add_semantic_run_options(CLI::App* run, SemanticRunOptions& o) {
  const std::string g = "Semantic front end (--frontend semantic)";
  run->add_option("--detector", o.detector.kind,
                  "object detector: offline (HOG people + OpenCV cascades), hog, cascades, yolo "
                  "(--yolo-cfg/--yolo-weights/--yolo-names) or file (--detections)")
      ->check(CLI::IsMember(detection::detector_kinds()))
      ->capture_default_str()
      ->group(g);
  add_detector_input_options(run, o.detector, g, true);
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

SemanticStoreSettings store_settings_of(const SemanticRunOptions& options) {
  SemanticStoreSettings s;
  s.params = options.params;
  s.detector = options.detector.kind;
  s.yolo_confidence = options.detector.yolo.confidence_threshold;
  s.yolo_nms = options.detector.yolo.nms_threshold;
  s.depth_images = !options.depth_folder.empty();
  return s;
}

void add_semantic_localise_options(CLI::App* localise, detection::DetectorOptions& detector) {
  const std::string g = "Semantic maps (made with --frontend semantic)";
  detector.kind.clear();
  localise
      ->add_option("--detector", detector.kind,
                   "object detector (default: the map's, which it must equal); its inputs are "
                   "this sequence's: --detections, --yolo-cfg/--yolo-weights/--yolo-names, "
                   "--cascade-dir")
      ->check(CLI::IsMember(detection::detector_kinds()))
      ->group(g);
  add_detector_input_options(localise, detector, g, false);
}

std::unique_ptr<ViewCells> semantic_localise_view_cells(const detection::DetectorOptions& given,
                                                        const std::string& store_settings,
                                                        const SystemConfig& config,
                                                        engine::BackendKind kind,
                                                        const engine::BackendOptions& backend) {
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
  return std::make_unique<SemanticViewCells>(
      config.view, settings.params, detection::make_detector(detector),
      std::shared_ptr<engine::ComputeBackend>(engine::create_backend(kind, backend)));
}

}  // namespace ratslam::frontends
