// The view cells of a named front end (--frontend raw|hsi|ft|gist), shared by `ratslam run` and
// `ratslam localise` (which takes the name from the map store).
#pragma once

#include <memory>
#include <string>

#include "frontends/gsom_view_cells.hpp"
#include "frontends/preprocessed_view_cells.hpp"
#include "ratslam/engine/backend.hpp"
#include "slam/system_config.hpp"
#include "slam/view_cells.hpp"

namespace ratslam::cli {

//! View cells of front end `name`; null for "raw" (RatSlamSystem then makes TemplateViewCells).
//! The GSOM weights and the HSI/FT templates live in a backend of the run's kind (--backend),
//! like the raw front end's templates.
inline std::unique_ptr<ViewCells> make_front_end_view_cells(
    const std::string& name, const SystemConfig& config, engine::BackendKind kind,
    const engine::BackendOptions& backend_options) {
  if (name == "raw") return nullptr;
  if (name == "gist")
    return std::make_unique<frontends::GsomViewCells>(
        frontends::GsomParams{},
        std::shared_ptr<engine::ComputeBackend>(engine::create_backend(kind, backend_options)));
  return std::make_unique<frontends::PreprocessedViewCells>(
      frontends::make_preprocessor(name, config), config.view,
      std::shared_ptr<engine::ComputeBackend>(engine::create_backend(kind, backend_options)));
}

}  // namespace ratslam::cli
