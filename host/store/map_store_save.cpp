// MapStore::save: the system's state turned into the rows of store_tables.hpp, in one
// transaction.
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "store/map_store.hpp"
#include "store/store_tables.hpp"
#include "store/view_cell_kind.hpp"

namespace ratslam::store {
namespace {

std::int64_t as_int(std::size_t v) { return static_cast<std::int64_t>(v); }

Blob to_blob(const std::vector<double>& values) {
  Blob bytes(values.size() * sizeof(double));
  if (!values.empty()) std::memcpy(bytes.data(), values.data(), bytes.size());
  return bytes;
}

FrameRow frame_row(const StoredFrame& f) {
  const FrameResult& r = f.result;
  FrameRow row;
  row.frame = as_int(r.frame);
  row.name = f.name;
  row.time = r.time;
  row.view_id = r.view.id;
  row.view_is_new = r.view.is_new;
  row.view_error = r.view.error;
  row.view_relative_rad = r.view.relative_rad;
  row.action = static_cast<int>(r.action.type);
  row.action_src = r.action.src_id;
  row.action_dest = r.action.dest_id;
  row.action_relative_rad = r.action.relative_rad;
  row.experience_id = r.experience_id;
  row.pc_x = r.pose_cells.x;
  row.pc_y = r.pose_cells.y;
  row.pc_th = r.pose_cells.th;
  row.map_x = r.map_x;
  row.map_y = r.map_y;
  row.map_th = r.map_th;
  return row;
}

// Templates (plain or semantic) are 8-bit pixels: their mean, for SQL readers; NaN (NULL) for
// the others.
double record_mean(const std::string& kind, const Blob& record) {
  if (!records_are_pixels(kind) || record.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (std::uint8_t p : record) sum += p;
  return sum / (255.0 * static_cast<double>(record.size()));
}

ExperienceRow experience_row(const Experience& e, const PoseCellPose& pc) {
  return {e.id, e.x, e.y, e.th, e.view_id, e.time, pc.x, pc.y, pc.th};
}

LinkRow link_row(std::size_t id, const ExperienceLink& l) {
  return {as_int(id), l.from, l.to, l.d, l.heading_rad, l.facing_rad, l.dt};
}

ObjectRow object_row(std::size_t id, const MapObject& o) {
  return {as_int(id),    o.experience_id, o.label,   o.score,   as_int(o.frame),
          o.bearing_rad, o.has_range,     o.range_m, o.extent_m};
}

RunStateRow run_state_row(const RatSlamSystem& system, const ExperienceSelectorState& selector,
                          const ExperienceMapState& map, const std::vector<std::uint8_t>& front_end,
                          const SequenceProgress& progress) {
  const PoseCellState pc = system.pose_cells().state();
  std::vector<double> views;
  for (const PoseCellState::ViewCell& v : pc.views)
    views.insert(views.end(), {v.x, v.y, v.th, v.decay});
  RunStateRow row;
  row.frames = as_int(system.frames());
  row.time = system.time();
  row.pose_cells = to_blob(pc.activity);
  row.pose_cell_views = to_blob(views);
  row.current_view = pc.current_view;
  row.view_delta_th_cells = pc.view_delta_th_cells;
  row.best_x = pc.best.x;
  row.best_y = pc.best.y;
  row.best_th = pc.best.th;
  row.selector_current = selector.current;
  row.selector_previous_view = selector.previous_view;
  row.map_current = map.current;
  row.accum_dx = map.accum_dx;
  row.accum_dy = map.accum_dy;
  row.accum_dt = map.accum_dt;
  row.facing = map.facing;
  row.map_time = map.time;
  row.image_width = progress.image_width;
  row.image_height = progress.image_height;
  row.segment = as_int(progress.segment);
  row.visual_odometry = progress.visual_odometry;
  row.vo_width = progress.odometry.width;
  row.vo_height = progress.odometry.height;
  row.vo_previous_trans = to_blob(progress.odometry.previous_trans);
  row.vo_previous_rot = to_blob(progress.odometry.previous_rot);
  row.view_cells_front_end = front_end;
  return row;
}

}  // namespace

// long: one save transaction, written table by table in the schema's order, then the counts.
void MapStore::save(const RatSlamSystem& system, const std::vector<StoredFrame>& frames,
                    const SequenceProgress& progress) {
  if (!frames.empty() && frames.front().result.frame != frames_)
    fail("save of frame " + std::to_string(frames.front().result.frame) +
         " does not continue the saved frames (" + std::to_string(frames_) + ")");
  if (system.frames() != frames_ + frames.size())
    fail("save after " + std::to_string(system.frames()) + " frames holds " +
         std::to_string(frames.size()) + " new frames after " + std::to_string(frames_));
  if (sessions_.empty()) begin_session("", "");
  // The sessions after this save (the members change only once it is committed): each runs to
  // the next one's first frame, the last to the last frame saved.
  std::vector<MapSession> sessions = sessions_;
  const std::size_t total = frames_ + frames.size();
  for (std::size_t k = 0; k < sessions.size(); ++k) {
    const std::size_t end = k + 1 < sessions.size() ? sessions[k + 1].first_frame : total;
    if (end > total || end < sessions[k].first_frame ||
        (k + 1 < sessions.size() && end == sessions[k].first_frame))
      fail("cannot save: session " + std::to_string(sessions[k].number) + " begins at frame " +
           std::to_string(sessions[k].first_frame) + " and would hold no frames");
    sessions[k].frames = end - sessions[k].first_frame;
  }
  try {
    if (!saved_since_open_) {
      // Switched only now, so that opening a store that is then refused changes nothing.
      db_.exec("PRAGMA journal_mode = WAL");
      saved_since_open_ = true;
    }
    SqliteTransaction transaction(db_);

    if (format_version_ < kMapStoreFormatVersion) {
      // Version 2 to 3 only adds the sessions table: the rows there are kept, checksums and all.
      db_.exec(sessions_table().create_sql());
      db_.exec("PRAGMA user_version = " + std::to_string(kMapStoreFormatVersion));
      SqliteStatement meta = db_.prepare(meta_table().insert_sql(true));
      meta_table().insert(meta, {"format_version", std::to_string(kMapStoreFormatVersion)});
    }
    SqliteStatement session = db_.prepare(sessions_table().insert_sql(true));
    for (const MapSession& s : sessions)
      if (s.frames > 0)
        sessions_table().insert(
            session, {s.number, as_int(s.first_frame), as_int(s.frames), s.input, s.started});

    SqliteStatement frame = db_.prepare(frames_table().insert_sql());
    for (const StoredFrame& f : frames) frames_table().insert(frame, frame_row(f));

    // Templates never change once made: append the new ones. GSOM neurons adapt: rewrite all.
    const ViewCells& cells = system.view_cells();
    const std::size_t first = cells.cells_change() ? 0 : saved_view_cells_;
    const ViewCellsState view_state = cells.state(first);
    if (!view_state.annotations.empty() &&
        view_state.annotations.size() != view_state.records.size())
      fail("cannot save: the view cells gave " + std::to_string(view_state.annotations.size()) +
           " annotations for " + std::to_string(view_state.records.size()) + " cells");
    SqliteStatement cell = db_.prepare(view_cells_table().insert_sql(true));
    for (std::size_t i = 0; i < view_state.records.size(); ++i) {
      const Blob& record = view_state.records[i];
      view_cells_table().insert(
          cell, {as_int(first + i), record, record_mean(view_state.kind, record),
                 view_state.annotations.empty() ? Blob() : view_state.annotations[i]});
    }

    const ExperienceMapState map = system.experience_map().state();
    const ExperienceSelectorState selector = system.selector().state();
    SqliteStatement experience = db_.prepare(experiences_table().insert_sql(true));
    for (std::size_t i = 0; i < map.experiences.size(); ++i)
      experiences_table().insert(
          experience, experience_row(map.experiences[i], selector.experiences.at(i).pose));
    SqliteStatement link = db_.prepare(links_table().insert_sql());
    for (std::size_t i = saved_links_; i < map.links.size(); ++i)
      links_table().insert(link, link_row(i, map.links[i]));
    SqliteStatement object = db_.prepare(objects_table().insert_sql());
    for (std::size_t i = saved_objects_; i < map.objects.size(); ++i)
      objects_table().insert(object, object_row(i, map.objects[i]));

    SqliteStatement state = db_.prepare(run_state_table().insert_sql(true));
    run_state_table().insert(state,
                             run_state_row(system, selector, map, view_state.front_end, progress));

    transaction.commit();
  } catch (const SqliteError& e) {
    throw MapStoreError(path() + ": cannot save: " + e.what());
  }
  frames_ += frames.size();
  format_version_ = kMapStoreFormatVersion;
  sessions_ = std::move(sessions);
  saved_view_cells_ = system.view_cells().size();
  saved_links_ = system.experience_map().links().size();
  saved_objects_ = system.experience_map().objects().size();
}

}  // namespace ratslam::store
