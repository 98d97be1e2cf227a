// The `ratslam run` options of the semantic front end (--detector, --yolo-*, --detections,
// --depth, ...) and those of `ratslam localise` for a semantic map. Kept here so the commands only
// add one call each.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "detection/detector_factory.hpp"
#include "frontends/semantic_run_settings.hpp"

namespace ratslam::frontends {

//! Adds --detector, --yolo-cfg, --yolo-weights, --yolo-names, --yolo-confidence, --yolo-nms,
//! --detections, --cascade-dir, --depth, --depth-scale, --hfov, --semantic-alpha,
//! --semantic-beta, --semantic-recent.
void add_semantic_run_options(CLI::App* run, SemanticRunOptions& options);

//! `ratslam localise`'s options for a semantic map: --detector (default: the map's) and the
//! detector's inputs for the new sequence (--detections, --yolo-cfg/-weights/-names,
//! --cascade-dir). The matching parameters and YOLO thresholds come from the store.
void add_semantic_localise_options(CLI::App* localise, detection::DetectorOptions& detector);

}  // namespace ratslam::frontends
