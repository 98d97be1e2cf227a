// The one place the map store tells front ends apart: which kind of view cells each makes. The
// kind is stored (meta.view_cell_kind), checked against the front end on open, and given to the
// restored view cells (ViewCellsState::kind).
#pragma once

#include <string>

namespace ratslam::store {

//! "gsom" for the gist front end, "semantic" for the semantic one, "templates" for raw, hsi, ft.
std::string view_cell_kind(const std::string& front_end);
//! Whether records of this view-cell kind are 8-bit template pixels (plain or semantic
//! templates), whose mean the store keeps for SQL readers.
bool records_are_pixels(const std::string& kind);

}  // namespace ratslam::store
