// The view cells of a named front end (--frontend raw|hsi|ft|gist, --sequence L), shared by `ratslam run` and
// `ratslam localise` (which takes the name from the map store).
#pragma once

#include <memory>
#include <string>

#include "frontends/gsom_view_cells.hpp"
#include "frontends/preprocessed_view_cells.hpp"
#include "ratslam/engine/backend.hpp"
#include "sequence_matching/frame_descriptor_encoder.hpp"
#include "sequence_matching/sequence_view_cells.hpp"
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
  const std::shared_ptr<engine::ComputeBackend> backend(
      engine::create_backend(kind, backend_options));
  std::unique_ptr<ViewCells> cells;
  if (name == "raw")
    cells = std::make_unique<TemplateViewCells>(config.view, backend);
  else if (name == "gist")
    cells = std::make_unique<frontends::GsomViewCells>(frontends::GsomParams{}, backend);
  else
    cells = std::make_unique<frontends::PreprocessedViewCells>(
        frontends::make_preprocessor(name, config), config.view, backend);
  if (!config.sequence.enabled()) return cells;
  return std::make_unique<sequence_matching::SequenceViewCells>(
      std::move(cells), sequence_matching::make_frame_descriptor_encoder(name, config),
      config.sequence, backend);
}

}  // namespace ratslam::cli
