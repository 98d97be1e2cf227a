// The view cells of a named front end (raw, hsi, ft, gist), wrapped in sequence view cells when
// the config's [sequence] length is set: what `ratslam run`, `ratslam localise` and the Python
// module build for --frontend / --sequence. (The semantic front end has its own factory, with
// its detectors: frontends/semantic_run_options.hpp.)
#pragma once

#include <memory>
#include <string>

#include "ratslam/engine/backend.hpp"
#include "slam/system_config.hpp"
#include "slam/view_cells.hpp"

namespace ratslam {

//! The front end's view cells with their templates, neurons, frame descriptors and sequence
//! search in `backend` (not null). Throws std::invalid_argument for an unknown front end, or one
//! without a sequence descriptor when config.sequence is enabled.
std::unique_ptr<ViewCells> make_view_cells(const std::string& frontend, const SystemConfig& config,
                                           std::shared_ptr<engine::ComputeBackend> backend);

}  // namespace ratslam
