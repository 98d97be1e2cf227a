// The `ratslam run` options of the semantic front end (--detector, --yolo-*, --detections,
// --depth, ...) and the view-cell factory they select. Kept here so the run command only adds
// one call.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>

#include "detection/detector_factory.hpp"
#include "frontends/semantic_store_settings.hpp"
#include "frontends/semantic_view_cells.hpp"
#include "pipeline/sequence_runner.hpp"

namespace ratslam::frontends {

struct SemanticRunOptions {
  detection::DetectorOptions detector;
  SemanticParams params;
  std::string depth_folder;  //!< depth images aligned with the colour frames (empty: none)
};

//! Adds --detector, --yolo-cfg, --yolo-weights, --yolo-names, --yolo-confidence, --yolo-nms,
//! --detections, --cascade-dir, --depth, --depth-scale, --hfov, --semantic-alpha,
//! --semantic-beta, --semantic-recent.
void add_semantic_run_options(CLI::App* run, SemanticRunOptions& options);

//! View cells for a run: the detector is built (and its files checked) when the run starts; the
//! depth folder's images are matched to frames by position in natural name order. The SAD
//! templates live in the run's backend.
std::function<std::unique_ptr<ViewCells>(const SystemConfig&)> semantic_view_cells_factory(
    const SemanticRunOptions& options, const RunOptions& run);

//! What a map store keeps of these options (checked on --resume, used by `ratslam localise`).
SemanticStoreSettings store_settings_of(const SemanticRunOptions& options);

//! `ratslam localise`'s options for a semantic map: --detector (default: the map's) and the
//! detector's inputs for the new sequence (--detections, --yolo-cfg/-weights/-names,
//! --cascade-dir). The matching parameters and YOLO thresholds come from the store.
void add_semantic_localise_options(CLI::App* localise, detection::DetectorOptions& detector);

//! The view cells `ratslam localise` matches with in a semantic map: the store's settings
//! (MapStore::front_end_settings) with the detector `given`. Throws std::invalid_argument when
//! the settings are malformed or `given` names another detector kind than the map's.
std::unique_ptr<ViewCells> semantic_localise_view_cells(const detection::DetectorOptions& given,
                                                        const std::string& store_settings,
                                                        const SystemConfig& config,
                                                        engine::BackendKind kind,
                                                        const engine::BackendOptions& backend);

//! Depth image k of a folder (natural order, any depth: 16-bit PNG as written by RGB-D
//! drivers). Throws InputError naming the folder when frame k has no depth image, or the file
//! when it cannot be read or is not single-channel.
SemanticViewCells::DepthSource depth_folder_source(const std::string& folder);

}  // namespace ratslam::frontends
