// The view cells of a named front end (--frontend raw|hsi|ft|gist, --sequence L), shared by
// `ratslam run` and `ratslam localise` (which takes the name from the map store).
#pragma once

#include <memory>
#include <string>

#include "pipeline/view_cells_factory.hpp"
#include "ratslam/engine/backend.hpp"
#include "slam/system_config.hpp"
#include "slam/view_cells.hpp"

namespace ratslam::cli {

//! View cells of front end `name`; null for "raw" without sequences (RatSlamSystem then makes
//! TemplateViewCells). The GSOM weights and the HSI/FT templates live in a backend of the run's
//! kind (--backend), like the raw front end's templates. With config.sequence enabled
//! (--sequence L), sequence view cells over the front end's, in the same backend.
inline std::unique_ptr<ViewCells> make_front_end_view_cells(
    const std::string& name, const SystemConfig& config, engine::BackendKind kind,
    const engine::BackendOptions& backend_options) {
  if (name == "raw" && !config.sequence.enabled()) return nullptr;
  return make_view_cells(name, config, engine::create_backend(kind, backend_options));
}

}  // namespace ratslam::cli
