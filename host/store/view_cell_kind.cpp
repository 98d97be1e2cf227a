#include "store/view_cell_kind.hpp"

#include "registry/frontend_registry.hpp"

namespace ratslam::store {

std::string view_cell_kind(const std::string& front_end) {
  const FrontEndEntry* entry = find_front_end(front_end);
  return entry ? entry->view_cell_kind : "templates";  // unknown names as before the registry
}

bool records_are_pixels(const std::string& kind) { return kind != "gsom"; }

}  // namespace ratslam::store
