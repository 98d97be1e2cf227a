// MapStore::save: the system's state turned into the rows of store_tables.hpp, in one
// transaction.
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "store/map_store.hpp"
#include "store/row_fingerprints.hpp"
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

// The remaining state: everything but the rows of the other tables (the pose-cell views are rows
// of their own from version 4, so the blob run_state.pose_cell_views stays empty).
RunStateRow run_state_row(const RatSlamSystem& system, const std::vector<std::uint8_t>& front_end,
                          const SequenceProgress& progress) {
  const PoseCellNetwork& pc = system.pose_cells();
  const ExperienceMap& map = system.experience_map();
  const ExperienceMapState dr = map.dead_reckoning();
  RunStateRow row;
  row.frames = as_int(system.frames());
  row.time = system.time();
  row.pose_cells = to_blob(pc.activity());
  row.current_view = pc.current_view();
  row.view_delta_th_cells = pc.view_delta_th_cells();
  row.best_x = pc.best().x;
  row.best_y = pc.best().y;
  row.best_th = pc.best().th;
  row.selector_current = system.selector().current_experience();
  row.selector_previous_view = system.selector().previous_view();
  row.map_current = dr.current;
  row.accum_dx = dr.accum_dx;
  row.accum_dy = dr.accum_dy;
  row.accum_dt = dr.accum_dt;
  row.facing = dr.facing;
  row.map_time = dr.time;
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
  experience_prints_.discard();
  view_prints_.discard();
  std::size_t sequence_frames_after = saved_sequence_frames_;
  try {
    if (!saved_since_open_) {
      // Switched only now, so that opening a store that is then refused changes nothing.
      db_.exec("PRAGMA journal_mode = WAL");
      saved_since_open_ = true;
    }
    SqliteTransaction transaction(db_);

    if (format_version_ < kMapStoreFormatVersion) upgrade_format();
    SqliteStatement session = db_.prepare(sessions_table().insert_sql(true));
    for (const MapSession& s : sessions)
      if (s.frames > 0)
        sessions_table().insert(
            session, {s.number, as_int(s.first_frame), as_int(s.frames), s.input, s.started});

    SqliteStatement frame = db_.prepare(frames_table().insert_sql());
    for (const StoredFrame& f : frames) frames_table().insert(frame, frame_row(f));

    // Templates never change once made: append the new ones. GSOM neurons adapt: rewrite all.
    // The sequence view cells' frames: append those since the last save.
    const ViewCells& cells = system.view_cells();
    const std::size_t first = cells.cells_change() ? 0 : saved_view_cells_;
    const ViewCellsState view_state = cells.state_since(first, saved_sequence_frames_);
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
    const ViewCellsFrames& seq = view_state.frames;
    if (seq.size() > 0) {
      if (seq.first != saved_sequence_frames_)
        fail("cannot save: the view cells gave frames from " + std::to_string(seq.first) +
             ", not from " + std::to_string(saved_sequence_frames_));
      SqliteStatement row = db_.prepare(sequence_frames_table().insert_sql());
      SequenceFrameRow r;
      for (std::size_t i = 0; i < seq.size(); ++i) {
        const auto* d = seq.descriptors.data() + i * seq.descriptor_bytes;
        r.frame = as_int(seq.first + i);
        r.template_id = seq.templates[i];
        r.descriptor.assign(d, d + seq.descriptor_bytes);
        sequence_frames_table().insert(row, r);
      }
      sequence_frames_after = seq.first + seq.size();
    }

    // Experiences and pose-cell views change in place (relaxation, decay): only the rows whose
    // values changed since the last save are written (row_fingerprints.hpp).
    const std::vector<Experience>& experiences = system.experience_map().experiences();
    const auto& selector = system.selector().experiences();
    if (selector.size() != experiences.size())
      fail("cannot save: the selector holds " + std::to_string(selector.size()) +
           " experiences, the map " + std::to_string(experiences.size()));
    SqliteStatement experience = db_.prepare(experiences_table().insert_sql(true));
    for (std::size_t i = 0; i < experiences.size(); ++i) {
      const Experience& e = experiences[i];
      const PoseCellPose& pc = selector[i].pose;
      if (experience_prints_.changed(
              i, RowFingerprints::of(
                     {e.x, e.y, e.th, static_cast<double>(e.view_id), e.time, pc.x, pc.y, pc.th})))
        experiences_table().insert(experience, experience_row(e, pc));
    }
    const std::vector<PoseCellState::ViewCell>& views = system.pose_cells().views();
    SqliteStatement view = db_.prepare(pose_cell_views_table().insert_sql(true));
    for (std::size_t i = 0; i < views.size(); ++i) {
      const PoseCellState::ViewCell& v = views[i];
      if (view_prints_.changed(i, RowFingerprints::of({v.x, v.y, v.th, v.decay})))
        pose_cell_views_table().insert(view, {as_int(i), v.x, v.y, v.th, v.decay});
    }
    const std::vector<ExperienceLink>& map_links = system.experience_map().links();
    SqliteStatement link = db_.prepare(links_table().insert_sql());
    for (std::size_t i = saved_links_; i < map_links.size(); ++i)
      links_table().insert(link, link_row(i, map_links[i]));
    const std::vector<MapObject>& map_objects = system.experience_map().objects();
    SqliteStatement object = db_.prepare(objects_table().insert_sql());
    for (std::size_t i = saved_objects_; i < map_objects.size(); ++i)
      objects_table().insert(object, object_row(i, map_objects[i]));

    SqliteStatement state = db_.prepare(run_state_table().insert_sql(true));
    run_state_table().insert(state, run_state_row(system, view_state.front_end, progress));

    transaction.commit();
    last_save_rows_ = {frames.size(),
                       view_state.records.size(),
                       seq.size(),
                       experience_prints_.pending(),
                       view_prints_.pending(),
                       map_links.size() - saved_links_};
  } catch (const SqliteError& e) {
    experience_prints_.discard();
    view_prints_.discard();
    throw MapStoreError(path() + ": cannot save: " + e.what());
  } catch (...) {
    experience_prints_.discard();
    view_prints_.discard();
    throw;
  }
  experience_prints_.commit();
  view_prints_.commit();
  frames_ += frames.size();
  format_version_ = kMapStoreFormatVersion;
  sessions_ = std::move(sessions);
  saved_view_cells_ = system.view_cells().size();
  saved_sequence_frames_ = sequence_frames_after;
  saved_links_ = system.experience_map().links().size();
  saved_objects_ = system.experience_map().objects().size();
}

void MapStore::upgrade_format() {
  // Version 2 to 3 added the sessions table, 3 to 4 the pose_cell_views and sequence_frames
  // tables: the rows already there are kept, checksums and all. The first save then writes every
  // pose-cell view and sequence frame (none is saved in the new tables yet), and the blobs that
  // held them in run_state are rewritten without them.
  if (format_version_ < 3) db_.exec(sessions_table().create_sql());
  db_.exec(pose_cell_views_table().create_sql());
  db_.exec(sequence_frames_table().create_sql());
  db_.exec("PRAGMA user_version = " + std::to_string(kMapStoreFormatVersion));
  SqliteStatement meta = db_.prepare(meta_table().insert_sql(true));
  meta_table().insert(meta, {"format_version", std::to_string(kMapStoreFormatVersion)});
}

}  // namespace ratslam::store
