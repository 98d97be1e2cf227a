// The map store's tables (format version 4, docs/map-store.md): one row struct per table, its
// fields as SQLite holds them, and the table's one description (table.hpp), from which its
// schema, inserts, selects and row reading all come. A column is added, removed or reordered
// here and nowhere else (and kMapStoreFormatVersion raised: map_store.hpp).
#pragma once

#include <cstdint>
#include <string>

#include "store/table.hpp"

namespace ratslam::store {

//! `meta`: key/value (format version, program, front end, byte order, configuration, ...).
struct MetaRow {
  std::string key, value;
};
//! `config`: the configuration, one row per key, to read with SQL.
struct ConfigRow {
  std::string section, key, value;
};
//! `view_cells`: one per view cell, id 0, 1, ...
struct ViewCellRow {
  std::int64_t id = 0;
  Blob data;         //!< the front end's record of the cell
  double mean = 0.;  //!< templates: mean pixel value in [0,1] (for SQL readers); NaN: NULL
  Blob annotation;   //!< semantic: the label descriptor; empty for the others
};
//! `experiences`: an experience's map pose and the selector's pose-cell pose for it.
struct ExperienceRow {
  std::int64_t id = 0;
  double x = 0., y = 0., th = 0.;
  std::int64_t view_id = 0;
  double time = 0.;
  double pc_x = 0., pc_y = 0., pc_th = 0.;
};
//! `links`: one per link, in creation order.
struct LinkRow {
  std::int64_t id = 0, from_id = 0, to_id = 0;
  double d = 0., heading_rad = 0., facing_rad = 0., dt = 0.;
};
//! `objects`: one per map object.
struct ObjectRow {
  std::int64_t id = 0, experience_id = 0;
  std::string label;
  double score = 0.;
  std::int64_t frame = 0;
  double bearing_rad = 0.;
  std::int64_t has_range = 0;
  double range_m = 0., extent_m = 0.;
};
//! `frames`: one per processed frame, the columns of frames.csv and the frame's file name.
struct FrameRow {
  std::int64_t frame = 0;
  std::string name;
  double time = 0.;
  std::int64_t view_id = 0, view_is_new = 0;
  double view_error = 0.;  //!< NaN: NULL
  double view_relative_rad = 0.;
  std::int64_t action = 0, action_src = 0, action_dest = 0;
  double action_relative_rad = 0.;
  std::int64_t experience_id = 0;
  double pc_x = 0., pc_y = 0., pc_th = 0.;
  double map_x = 0., map_y = 0., map_th = 0.;
};
//! `sessions`: one per session (a run, or a run that extended the map), number 1, 2, ...; its
//! frames are first_frame .. first_frame + frames - 1, right after the previous session's.
struct SessionRow {
  std::int64_t session = 0, first_frame = 0, frames = 0;
  std::string input;    //!< what the session ran on ("images route/images", "bag x.bag", ...)
  std::string started;  //!< when it started: UTC, ISO 8601 ("2026-12-17T14:19:20Z")
};
//! `pose_cell_views` (version 4 on): the pose cells' record of each view cell, id 0, 1, ...;
//! version 3 kept them as one blob, run_state.pose_cell_views (empty from version 4).
struct PoseCellViewRow {
  std::int64_t id = 0;
  double x = 0., y = 0., th = 0.;  //!< the pose-cell pose stored when the view cell was made
  double decay = 0.;               //!< its injection decay
};
//! `sequence_frames` (version 4 on): one per frame the sequence view cells stored, its
//! descriptor and the template active at it; version 3 packed them all into
//! run_state.view_cells_front_end.
struct SequenceFrameRow {
  std::int64_t frame = 0, template_id = 0;
  Blob descriptor;  //!< 8-bit pixels, or floats in the store's byte order
};
//! `run_state`: the one row (id 1) of everything else the run carries between frames.
struct RunStateRow {
  std::int64_t id = 1;
  std::int64_t frames = 0;
  double time = 0.;
  Blob pose_cells, pose_cell_views;
  std::int64_t current_view = -1;
  double view_delta_th_cells = 0., best_x = 0., best_y = 0., best_th = 0.;
  std::int64_t selector_current = -1, selector_previous_view = -1, map_current = -1;
  double accum_dx = 0., accum_dy = 0., accum_dt = 0., facing = 0., map_time = 0.;
  std::int64_t image_width = 0, image_height = 0, segment = 0, visual_odometry = 0;
  std::int64_t vo_width = 0, vo_height = 0;
  Blob vo_previous_trans, vo_previous_rot, view_cells_front_end;
};

const Table<MetaRow>& meta_table();
const Table<ConfigRow>& config_table();
const Table<ViewCellRow>& view_cells_table();
const Table<ExperienceRow>& experiences_table();
const Table<LinkRow>& links_table();
const Table<ObjectRow>& objects_table();
const Table<FrameRow>& frames_table();
const Table<RunStateRow>& run_state_table();
const Table<SessionRow>& sessions_table();               //!< format version 3 on
const Table<PoseCellViewRow>& pose_cell_views_table();   //!< format version 4 on
const Table<SequenceFrameRow>& sequence_frames_table();  //!< format version 4 on

//! Every table's CREATE TABLE statement, in the order above, each ending in ";\n".
std::string map_store_schema();

}  // namespace ratslam::store
