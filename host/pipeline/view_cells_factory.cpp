#include "pipeline/view_cells_factory.hpp"

#include <stdexcept>

#include "frontends/gsom_view_cells.hpp"
#include "frontends/preprocessed_view_cells.hpp"
#include "sequence_matching/frame_descriptor_encoder.hpp"
#include "sequence_matching/sequence_view_cells.hpp"

namespace ratslam {

std::unique_ptr<ViewCells> make_view_cells(const std::string& frontend, const SystemConfig& config,
                                           std::shared_ptr<engine::ComputeBackend> backend) {
  std::unique_ptr<ViewCells> cells;
  if (frontend == "raw")
    cells = std::make_unique<TemplateViewCells>(config.view, backend);
  else if (frontend == "gist")
    cells = std::make_unique<frontends::GsomViewCells>(frontends::GsomParams{}, backend);
  else if (frontend == "hsi" || frontend == "ft")
    cells = std::make_unique<frontends::PreprocessedViewCells>(
        frontends::make_preprocessor(frontend, config), config.view, backend);
  else
    throw std::invalid_argument("unknown front end '" + frontend + "' (valid: raw, hsi, ft, gist)");
  if (!config.sequence.enabled()) return cells;
  return std::make_unique<sequence_matching::SequenceViewCells>(
      std::move(cells), sequence_matching::make_frame_descriptor_encoder(frontend, config),
      config.sequence, std::move(backend));
}

}  // namespace ratslam
