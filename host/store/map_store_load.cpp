// MapStore::load_state, restore, load_progress, load_frames: the rows of store_tables.hpp read,
// each checked against its checksum before any of its values is used, then turned back into the
// system's state with every id, index and blob length checked (each failure names the table,
// row or field).
#include <algorithm>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "store/map_store.hpp"
#include "store/retrieval_index_file.hpp"
#include "store/row_io.hpp"
#include "store/store_tables.hpp"
#include "store/view_cell_kind.hpp"

namespace ratslam::store {
namespace {

// Doubles from a blob of `what`, which must hold a whole number of them.
std::vector<double> doubles_of(const Blob& bytes, const std::string& what,
                               const std::string& path) {
  if (bytes.size() % sizeof(double) != 0)
    throw MapStoreError(path + ": " + what + " holds " + std::to_string(bytes.size()) +
                        " bytes, not a whole number of 8-byte numbers");
  std::vector<double> values(bytes.size() / sizeof(double));
  if (!values.empty()) std::memcpy(values.data(), bytes.data(), bytes.size());
  return values;
}

int as_index(std::int64_t v, const std::string& what, const std::string& path) {
  if (v < -1 || v > std::numeric_limits<int>::max())
    throw MapStoreError(path + ": " + what + " = " + std::to_string(v) + " is out of range");
  return static_cast<int>(v);
}

std::size_t as_count(std::int64_t v) {
  return static_cast<std::size_t>(std::max<std::int64_t>(0, v));
}

// Reads every row of a table keyed 0, 1, 2, ... in key order (its key column `key_column`, the
// field `key`), checks its checksum and its place (RowReader::verify_numbered; `what` names one
// row) and hands it to use(Row&&).
template <class Row, class Use>
void for_each_numbered_row(const SqliteDatabase& db, const Table<Row>& table,
                           const char* key_column, std::int64_t Row::*key, const char* what,
                           Use use) {
  SqliteStatement statement = db.prepare(table.select_sql(std::string("ORDER BY ") + key_column));
  for (std::size_t n = 0; statement.step(); ++n) {
    RowReader reader(statement, table.name());
    Row row = table.read(reader);
    reader.verify_numbered(db.path(), row.*key, what, n);
    use(std::move(row));
  }
}

// One frames row as the frame's result and name.
StoredFrame stored_frame(FrameRow&& row, const std::string& path) {
  StoredFrame f;
  FrameResult& r = f.result;
  r.frame = as_count(row.frame);
  f.name = std::move(row.name);
  r.time = row.time;
  r.view.id = as_index(row.view_id, "frame view_id", path);
  r.view.is_new = row.view_is_new != 0;
  r.view.error = row.view_error;
  r.view.relative_rad = row.view_relative_rad;
  if (row.action < 0 || row.action > 3)
    throw MapStoreError(path + ": frame " + std::to_string(r.frame) + " has action " +
                        std::to_string(row.action));
  r.action.type = static_cast<ExperienceActionType>(row.action);
  r.action.src_id = as_index(row.action_src, "frame action_src", path);
  r.action.dest_id = as_index(row.action_dest, "frame action_dest", path);
  r.action.relative_rad = row.action_relative_rad;
  r.experience_id = as_index(row.experience_id, "frame experience_id", path);
  r.pose_cells = {row.pc_x, row.pc_y, row.pc_th};
  r.map_x = row.map_x;
  r.map_y = row.map_y;
  r.map_th = row.map_th;
  return f;
}

// The run_state row, its checksum verified; nullopt when the store was never saved into.
std::optional<RunStateRow> read_run_state(const SqliteDatabase& db) {
  SqliteStatement statement = db.prepare(run_state_table().select_sql("WHERE id = 1"));
  if (!statement.step()) return std::nullopt;
  RowReader reader(statement, run_state_table().name());
  RunStateRow row = run_state_table().read(reader);
  reader.verify(db.path(), "row 1");
  return row;
}

// The view_cells rows as records and annotations.
void read_view_cells(const SqliteDatabase& db, ViewCellsState& cells) {
  bool annotated = false;
  for_each_numbered_row(db, view_cells_table(), "id", &ViewCellRow::id, "view cell",
                        [&](ViewCellRow&& row) {  // row.mean is for SQL readers only
                          cells.records.push_back(std::move(row.data));
                          annotated = annotated || !row.annotation.empty();
                          cells.annotations.push_back(std::move(row.annotation));
                        });
  // Front ends that annotate nothing get no annotations (every one empty).
  if (!annotated) cells.annotations.clear();
}

// The experiences, links and objects rows as the map's and the selector's records.
void read_map(const SqliteDatabase& db, ExperienceMapState& map,
              ExperienceSelectorState& selector) {
  const std::string& path = db.path();
  for_each_numbered_row(db, experiences_table(), "id", &ExperienceRow::id, "experience",
                        [&](ExperienceRow&& row) {
                          Experience e;
                          e.id = static_cast<int>(map.experiences.size());
                          e.x = row.x;
                          e.y = row.y;
                          e.th = row.th;
                          e.view_id = as_index(row.view_id, "experience view_id", path);
                          e.time = row.time;
                          ExperienceSelectorState::Experience r;
                          r.pose = {row.pc_x, row.pc_y, row.pc_th};
                          r.view_id = e.view_id;
                          map.experiences.push_back(e);
                          selector.experiences.push_back(r);
                        });
  for_each_numbered_row(db, links_table(), "id", &LinkRow::id, "link", [&](LinkRow&& row) {
    ExperienceLink l;
    l.from = as_index(row.from_id, "link from_id", path);
    l.to = as_index(row.to_id, "link to_id", path);
    l.d = row.d;
    l.heading_rad = row.heading_rad;
    l.facing_rad = row.facing_rad;
    l.dt = row.dt;
    map.links.push_back(l);
  });
  for_each_numbered_row(db, objects_table(), "id", &ObjectRow::id, "object", [&](ObjectRow&& row) {
    MapObject o;
    o.experience_id = as_index(row.experience_id, "object experience_id", path);
    o.label = std::move(row.label);
    o.score = row.score;
    o.frame = as_count(row.frame);
    o.bearing_rad = row.bearing_rad;
    o.has_range = row.has_range != 0;
    o.range_m = row.range_m;
    o.extent_m = row.extent_m;
    map.objects.push_back(o);
  });
}

// Version 4 on: the pose_cell_views rows as the pose cells' view records.
void read_pose_cell_views(const SqliteDatabase& db, std::vector<PoseCellState::ViewCell>& views) {
  for_each_numbered_row(db, pose_cell_views_table(), "id", &PoseCellViewRow::id, "pose-cell view",
                        [&](PoseCellViewRow&& row) {
                          views.push_back({row.x, row.y, row.th, row.decay});
                        });
}

// Version 4 on: the sequence_frames rows as the view cells' per-frame records, every descriptor
// of one size.
void read_sequence_frames(const SqliteDatabase& db, ViewCellsFrames& frames) {
  for_each_numbered_row(
      db, sequence_frames_table(), "frame", &SequenceFrameRow::frame, "sequence frame",
      [&](SequenceFrameRow&& row) {
        if (frames.size() == 0) frames.descriptor_bytes = row.descriptor.size();
        if (row.descriptor.size() != frames.descriptor_bytes)
          throw MapStoreError(db.path() + ": table sequence_frames: frame " +
                              std::to_string(row.frame) + " holds a descriptor of " +
                              std::to_string(row.descriptor.size()) + " bytes, frame 0 one of " +
                              std::to_string(frames.descriptor_bytes));
        frames.descriptors.insert(frames.descriptors.end(), row.descriptor.begin(),
                                  row.descriptor.end());
        frames.templates.push_back(
            as_index(row.template_id, "sequence frame template_id", db.path()));
      });
}

// The run_state row's part of the system state (everything but the rows of the other tables).
void apply_run_state(const RunStateRow& state, const std::string& path, SystemState& s) {
  s.frames = as_count(state.frames);
  s.time = state.time;
  s.pose_cells.activity = doubles_of(state.pose_cells, "run_state.pose_cells", path);
  const std::vector<double> views =
      doubles_of(state.pose_cell_views, "run_state.pose_cell_views", path);
  if (views.size() % 4 != 0)
    throw MapStoreError(path + ": run_state.pose_cell_views does not hold 4 numbers per view cell");
  for (std::size_t i = 0; i < views.size(); i += 4)
    s.pose_cells.views.push_back({views[i], views[i + 1], views[i + 2], views[i + 3]});
  s.pose_cells.current_view = as_index(state.current_view, "run_state.current_view", path);
  s.pose_cells.view_delta_th_cells = state.view_delta_th_cells;
  s.pose_cells.best = {state.best_x, state.best_y, state.best_th};
  s.selector.current = as_index(state.selector_current, "run_state.selector_current", path);
  s.selector.previous_view =
      as_index(state.selector_previous_view, "run_state.selector_previous_view", path);
  s.map.current = as_index(state.map_current, "run_state.map_current", path);
  s.map.accum_dx = state.accum_dx;
  s.map.accum_dy = state.accum_dy;
  s.map.accum_dt = state.accum_dt;
  s.map.facing = state.facing;
  s.map.time = state.map_time;
  s.view_cells.front_end = state.view_cells_front_end;
}

}  // namespace

std::optional<SystemState> MapStore::load_state() const {
  SystemState s;
  try {
    s.view_cells.kind = view_cell_kind(front_end_);
    read_view_cells(db_, s.view_cells);
    read_map(db_, s.map, s.selector);
    const std::optional<RunStateRow> state = read_run_state(db_);
    if (!state) {
      // Never saved into: the state of a system that has seen no frame (empty tables).
      if (!s.view_cells.records.empty() || !s.map.experiences.empty())
        fail("holds view cells or experiences but no run_state row");
      return std::nullopt;
    }
    apply_run_state(*state, path(), s);
    if (format_version_ >= 4) {
      if (!s.pose_cells.views.empty())
        fail(
            "run_state.pose_cell_views holds views, which table pose_cell_views holds from "
            "format version 4");
      read_pose_cell_views(db_, s.pose_cells.views);
      read_sequence_frames(db_, s.view_cells.frames);
    }
    // Where each saved frame left the robot (exp_anchor: a sequence match of that frame).
    for_each_numbered_row(
        db_, frames_table(), "frame", &FrameRow::frame, "frame", [&](FrameRow&& row) {
          s.frame_experiences.push_back(as_index(row.experience_id, "frame experience_id", path()));
        });
  } catch (const SqliteError& e) {
    fail(std::string("the map store is damaged: ") + e.what());
  }
  return s;
}

void MapStore::restore(RatSlamSystem& system) const {
  const std::optional<SystemState> state = load_state();
  if (!state) return;
  try {
    system.restore(*state);
  } catch (const std::invalid_argument& e) {
    fail(std::string("the saved state does not fit this configuration or front end: ") + e.what());
  }
  // The sequence index as the last run left it, when it belongs to these frames (else the
  // first search rebuilds it, as without the files).
  load_retrieval_index(path(), system,
                       static_cast<std::size_t>(std::max(0, config_.sequence.exclude_recent)));
}

SequenceProgress MapStore::load_progress() const {
  SequenceProgress p;
  try {
    const std::optional<RunStateRow> state = read_run_state(db_);
    if (!state) return p;
    p.image_width = as_index(state->image_width, "run_state.image_width", path());
    p.image_height = as_index(state->image_height, "run_state.image_height", path());
    p.segment = as_count(state->segment);
    p.visual_odometry = state->visual_odometry != 0;
    p.odometry.width = as_index(state->vo_width, "run_state.vo_width", path());
    p.odometry.height = as_index(state->vo_height, "run_state.vo_height", path());
    p.odometry.previous_trans =
        doubles_of(state->vo_previous_trans, "run_state.vo_previous_trans", path());
    p.odometry.previous_rot =
        doubles_of(state->vo_previous_rot, "run_state.vo_previous_rot", path());
  } catch (const SqliteError& e) {
    fail(std::string("the map store is damaged: ") + e.what());
  }
  return p;
}

std::vector<StoredFrame> MapStore::load_frames() const {
  std::vector<StoredFrame> frames;
  try {
    for_each_numbered_row(
        db_, frames_table(), "frame", &FrameRow::frame, "frame",
        [&](FrameRow&& row) { frames.push_back(stored_frame(std::move(row), path())); });
    // Sessions cover the frames in order (read_sessions checked it).
    std::size_t s = 0;
    for (StoredFrame& f : frames) {
      while (s + 1 < sessions_.size() && f.result.frame >= sessions_[s + 1].first_frame) ++s;
      f.session = sessions_.empty() ? 0 : sessions_[s].number;
    }
  } catch (const SqliteError& e) {
    fail(std::string("the map store is damaged: ") + e.what());
  }
  return frames;
}

}  // namespace ratslam::store
