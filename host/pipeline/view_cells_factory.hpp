// The view cells of a named front end whose view cells come from the configuration alone (raw,
// hsi, ft, gist: registry/frontend_registry.hpp), wrapped in sequence view cells when the
// config's [sequence] length is set: what the Python module builds for frontend= / sequence=.
// (`ratslam run` and `localise` use the registry directly, with the front ends' own options.)
#pragma once

#include <memory>
#include <string>

#include "config/system_config.hpp"
#include "ratslam/engine/backend.hpp"
#include "slam/view_cells.hpp"

namespace ratslam {

//! The front end's view cells with their templates, neurons, frame descriptors and sequence
//! search in `backend` (not null). Throws std::invalid_argument for an unknown front end, or one
//! without a sequence descriptor when config.sequence is enabled.
std::unique_ptr<ViewCells> make_view_cells(const std::string& frontend, const SystemConfig& config,
                                           std::shared_ptr<engine::ComputeBackend> backend);

}  // namespace ratslam
