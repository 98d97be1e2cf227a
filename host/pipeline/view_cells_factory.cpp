#include "pipeline/view_cells_factory.hpp"

#include <stdexcept>

#include "registry/frontend_registry.hpp"

namespace ratslam {

std::unique_ptr<ViewCells> make_view_cells(const std::string& frontend, const SystemConfig& config,
                                           std::shared_ptr<engine::ComputeBackend> backend) {
  auto config_only = [](const FrontEndEntry& e) { return e.config_only && e.make_view_cells; };
  const FrontEndEntry* entry = find_front_end(frontend);
  if (!entry || !config_only(*entry))
    throw std::invalid_argument("unknown front end '" + frontend + "' (valid: " +
                                join_front_end_names(front_end_names(config_only)) + ")");
  const FrontEndOptions no_options;
  return make_front_end_view_cells(*entry, {config, [backend] { return backend; }, no_options});
}

}  // namespace ratslam
