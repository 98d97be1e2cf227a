// The semantic front end's settings a saved map depends on, as the "key = value" lines the map
// store keeps (MapStore::front_end_settings): the matching parameters (SemanticParams, object
// placement included), the detector's kind and YOLO thresholds, and whether depth images placed
// the objects. Not the detector's or depth images' files: those belong to a sequence, and
// `ratslam localise` brings its own. `ratslam run --resume` must give the same settings;
// `ratslam localise` takes them from the store.
#pragma once

#include <string>

#include "detection/detector_factory.hpp"
#include "frontends/semantic_view_cells.hpp"

namespace ratslam::frontends {

struct SemanticStoreSettings {
  SemanticParams params;
  std::string detector = "offline";  //!< DetectorOptions::kind
  double yolo_confidence = 0.25;     //!< YoloParams::confidence_threshold
  double yolo_nms = 0.45;            //!< YoloParams::nms_threshold
  bool depth_images = false;         //!< objects were placed from aligned depth images
};

//! One "key = value" line per setting, numbers with 17 significant digits (exact round trip).
std::string format_semantic_store_settings(const SemanticStoreSettings& settings);

//! The settings back from format_semantic_store_settings's text. Throws std::invalid_argument
//! naming the missing, unknown or bad key (values are validated as SemanticParams does).
SemanticStoreSettings parse_semantic_store_settings(const std::string& text);

}  // namespace ratslam::frontends
