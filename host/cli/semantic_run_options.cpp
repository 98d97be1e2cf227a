#include "cli/semantic_run_options.hpp"

#include <string>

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

}  // namespace ratslam::frontends
