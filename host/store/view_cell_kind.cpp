#include "store/view_cell_kind.hpp"

namespace ratslam::store {

std::string view_cell_kind(const std::string& front_end) {
  if (front_end == "gist") return "gsom";
  if (front_end == "semantic") return "semantic";
  return "templates";
}

bool records_are_pixels(const std::string& kind) { return kind != "gsom"; }

}  // namespace ratslam::store
