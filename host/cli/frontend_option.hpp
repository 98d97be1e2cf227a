// The view cells of a run's or a localisation's front end (registry/frontend_registry.hpp), in a
// backend of the run's kind (--backend), shared by `ratslam run` and `ratslam localise` (which
// takes the front end's name and settings from the map store).
#pragma once

#include <memory>
#include <string>

#include "config/system_config.hpp"
#include "ratslam/engine/backend.hpp"
#include "registry/frontend_registry.hpp"
#include "slam/view_cells.hpp"

namespace ratslam::cli {

//! View cells of `entry`; null where RatSlamSystem makes its own (raw without sequences). The
//! GSOM weights, the templates and the sequence search live in a backend of kind `kind`, made
//! when the view cells are. `stored_settings`: the map store's front-end settings (localise).
inline std::unique_ptr<ViewCells> make_front_end_view_cells(
    const FrontEndEntry& entry, const SystemConfig& config, const FrontEndOptions& options,
    engine::BackendKind kind, const engine::BackendOptions& backend_options,
    const std::string* stored_settings = nullptr) {
  if (!needs_own_view_cells(entry, config)) return nullptr;
  auto backend = [kind, backend_options] {
    return std::shared_ptr<engine::ComputeBackend>(engine::create_backend(kind, backend_options));
  };
  return ratslam::make_front_end_view_cells(entry, {config, backend, options}, stored_settings);
}

}  // namespace ratslam::cli
