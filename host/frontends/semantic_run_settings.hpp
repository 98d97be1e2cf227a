// What a run or a localisation with the semantic front end is given beyond the configuration
// (the detector and its inputs, the matching parameters, a depth folder), and the view cells it
// makes from them. The command-line options that fill them: cli/semantic_run_options.hpp.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "detection/detector_factory.hpp"
#include "frontends/semantic_store_settings.hpp"
#include "frontends/semantic_view_cells.hpp"
#include "ratslam/engine/backend.hpp"

namespace ratslam::frontends {

struct SemanticRunOptions {
  detection::DetectorOptions detector;
  SemanticParams params;
  std::string depth_folder;  //!< depth images aligned with the colour frames (empty: none)
};

//! Makes the compute backend the view cells keep their templates in, when they are made.
using BackendMaker = std::function<std::shared_ptr<engine::ComputeBackend>()>;

//! View cells for a run: the detector is built (and its files checked) here; the depth folder's
//! images are matched to frames by position in natural name order. The SAD templates live in
//! the backend `backend` makes.
std::unique_ptr<ViewCells> make_semantic_run_view_cells(const SemanticRunOptions& options,
                                                        const ViewTemplateParams& view,
                                                        const BackendMaker& backend);

//! What a map store keeps of these options (checked on --resume, used by `ratslam localise`).
SemanticStoreSettings store_settings_of(const SemanticRunOptions& options);

//! The view cells `ratslam localise` matches with in a semantic map: the store's settings
//! (MapStore::front_end_settings) with the detector `given`. Throws std::invalid_argument when
//! the settings are malformed or `given` names another detector kind than the map's.
std::unique_ptr<ViewCells> semantic_localise_view_cells(const detection::DetectorOptions& given,
                                                        const std::string& store_settings,
                                                        const ViewTemplateParams& view,
                                                        const BackendMaker& backend);

//! Depth image k of a folder (natural order, any depth: 16-bit PNG as written by RGB-D
//! drivers). Throws InputError naming the folder when frame k has no depth image, or the file
//! when it cannot be read or is not single-channel.
SemanticViewCells::DepthSource depth_folder_source(const std::string& folder);

}  // namespace ratslam::frontends
