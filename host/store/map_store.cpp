#include "store/map_store.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <system_error>
#include <utility>

#include "io/ini_config.hpp"

namespace ratslam::store {
namespace {

namespace fs = std::filesystem;

// The schema of format version 1 (docs/map-store.md describes every column).
const char* const kSchema = R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL) WITHOUT ROWID;
CREATE TABLE config(section TEXT NOT NULL, key TEXT NOT NULL, value TEXT NOT NULL,
                    PRIMARY KEY(section, key)) WITHOUT ROWID;
CREATE TABLE view_cells(id INTEGER PRIMARY KEY, data BLOB NOT NULL, mean REAL);
CREATE TABLE experiences(id INTEGER PRIMARY KEY, x REAL NOT NULL, y REAL NOT NULL,
                         th REAL NOT NULL, view_id INTEGER NOT NULL, time REAL NOT NULL,
                         pc_x REAL NOT NULL, pc_y REAL NOT NULL, pc_th REAL NOT NULL);
CREATE TABLE links(id INTEGER PRIMARY KEY, from_id INTEGER NOT NULL, to_id INTEGER NOT NULL,
                   d REAL NOT NULL, heading_rad REAL NOT NULL, facing_rad REAL NOT NULL,
                   dt REAL NOT NULL);
CREATE TABLE objects(id INTEGER PRIMARY KEY, experience_id INTEGER NOT NULL, label TEXT NOT NULL,
                     score REAL NOT NULL, frame INTEGER NOT NULL, bearing_rad REAL NOT NULL,
                     has_range INTEGER NOT NULL, range_m REAL NOT NULL, extent_m REAL NOT NULL);
CREATE TABLE frames(frame INTEGER PRIMARY KEY, name TEXT NOT NULL, time REAL NOT NULL,
                    view_id INTEGER NOT NULL, view_is_new INTEGER NOT NULL, view_error REAL,
                    view_relative_rad REAL NOT NULL, action INTEGER NOT NULL,
                    action_src INTEGER NOT NULL, action_dest INTEGER NOT NULL,
                    action_relative_rad REAL NOT NULL, experience_id INTEGER NOT NULL,
                    pc_x REAL NOT NULL, pc_y REAL NOT NULL, pc_th REAL NOT NULL,
                    map_x REAL NOT NULL, map_y REAL NOT NULL, map_th REAL NOT NULL);
CREATE TABLE run_state(id INTEGER PRIMARY KEY CHECK (id = 1),
                       frames INTEGER NOT NULL, time REAL NOT NULL,
                       pose_cells BLOB NOT NULL, pose_cell_views BLOB NOT NULL,
                       current_view INTEGER NOT NULL, view_delta_th_cells REAL NOT NULL,
                       best_x REAL NOT NULL, best_y REAL NOT NULL, best_th REAL NOT NULL,
                       selector_current INTEGER NOT NULL, selector_previous_view INTEGER NOT NULL,
                       map_current INTEGER NOT NULL, accum_dx REAL NOT NULL,
                       accum_dy REAL NOT NULL, accum_dt REAL NOT NULL, facing REAL NOT NULL,
                       map_time REAL NOT NULL, image_width INTEGER NOT NULL,
                       image_height INTEGER NOT NULL, segment INTEGER NOT NULL,
                       visual_odometry INTEGER NOT NULL, vo_width INTEGER NOT NULL,
                       vo_height INTEGER NOT NULL, vo_previous_trans BLOB NOT NULL,
                       vo_previous_rot BLOB NOT NULL);
)sql";

// Blobs of doubles are the host's IEEE-754 bytes; the store records the byte order it used.
const char* host_byte_order() {
  const std::uint16_t probe = 1;
  std::uint8_t first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 1 ? "little" : "big";
}

std::vector<std::uint8_t> to_blob(const std::vector<double>& values) {
  std::vector<std::uint8_t> bytes(values.size() * sizeof(double));
  if (!values.empty()) std::memcpy(bytes.data(), values.data(), bytes.size());
  return bytes;
}

std::string view_cell_kind(const std::string& front_end) {
  return front_end == "gist" ? "gsom" : "templates";
}

void bind_blob(SqliteStatement& s, int index, const std::vector<std::uint8_t>& bytes) {
  s.bind_blob(index, bytes.data(), bytes.size());
}

std::int64_t as_int(std::size_t v) { return static_cast<std::int64_t>(v); }

}  // namespace

MapStore::MapStore(SqliteDatabase db) : db_(std::move(db)) {}

void MapStore::fail(const std::string& what) const { throw MapStoreError(path() + ": " + what); }

MapStore MapStore::create(const std::string& path, const SystemConfig& config,
                          const std::string& front_end) {
  std::error_code ec;
  if (fs::exists(path, ec))
    throw MapStoreError(path +
                        ": a map store already exists there (give --resume to continue "
                        "it, or remove it)");
  // Built under a temporary name, then renamed: a crash never leaves a half-made store at path.
  std::random_device rd;
  const std::string temp = path + ".creating-" + std::to_string(rd());
  try {
    {
      SqliteDatabase db(temp, SqliteDatabase::Mode::kCreate);
      SqliteTransaction transaction(db);
      db.exec(kSchema);
      db.exec("PRAGMA application_id = " + std::to_string(kMapStoreApplicationId));
      db.exec("PRAGMA user_version = " + std::to_string(kMapStoreFormatVersion));
      SqliteStatement meta = db.prepare("INSERT INTO meta(key, value) VALUES(?, ?)");
      const std::pair<const char*, std::string> rows[] = {
          {"format_version", std::to_string(kMapStoreFormatVersion)},
          {"program", "ratslam 0.1.0"},
          {"front_end", front_end},
          {"view_cell_kind", view_cell_kind(front_end)},
          {"byte_order", host_byte_order()},
          {"config", format_ini_config(config)}};
      for (const auto& [key, value] : rows) meta.bind(1, std::string(key)).bind(2, value).run();
      SqliteStatement entry = db.prepare("INSERT INTO config(section, key, value) VALUES(?, ?, ?)");
      for (const ConfigEntry& e : config_entries(config))
        entry.bind(1, e.section).bind(2, e.key).bind(3, e.value).run();
      transaction.commit();
    }
    fs::rename(temp, path);
  } catch (const std::exception& e) {
    fs::remove(temp, ec);
    throw MapStoreError(path + ": cannot create the map store: " + e.what());
  }
  return open(path, true);
}

MapStore MapStore::open(const std::string& path, bool writable) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw MapStoreError(path + ": no such map store");
  if (!fs::is_regular_file(path, ec)) throw MapStoreError(path + ": not a file");
  auto open_database = [&]() {
    try {
      return SqliteDatabase(
          path, writable ? SqliteDatabase::Mode::kReadWrite : SqliteDatabase::Mode::kReadOnly);
    } catch (const SqliteError& e) {
      throw MapStoreError(path + ": cannot open the map store (" + e.what() + ")");
    }
  };
  MapStore store(open_database());
  std::int64_t application_id = 0, version = 0;
  try {
    application_id = store.db_.query_int("PRAGMA application_id");
    version = store.db_.query_int("PRAGMA user_version");
  } catch (const SqliteError& e) {
    throw MapStoreError(path + ": not a ratslam map store (" + e.what() + ")");
  }
  if (application_id != kMapStoreApplicationId)
    throw MapStoreError(path + ": not a ratslam map store (its SQLite application_id is " +
                        std::to_string(application_id) + ", a map store's is " +
                        std::to_string(kMapStoreApplicationId) + ")");
  if (version > kMapStoreFormatVersion)
    throw MapStoreError(path + ": map-store format version " + std::to_string(version) +
                        " is newer than this program reads (up to version " +
                        std::to_string(kMapStoreFormatVersion) + "); use a newer ratslam");
  if (version < 1)
    throw MapStoreError(path + ": map-store format version " + std::to_string(version) +
                        " is not valid");
  try {
    // Catches a truncated file or damaged pages before any of it is trusted.
    SqliteStatement check = store.db_.prepare("PRAGMA integrity_check(10)");
    std::string problems;
    while (check.step()) {
      const std::string line = check.column_text(0);
      if (line != "ok") problems += (problems.empty() ? "" : "; ") + line;
    }
    if (!problems.empty())
      throw MapStoreError(path + ": the map store failed SQLite's integrity check: " + problems);
    if (writable) {
      store.db_.exec("PRAGMA journal_mode = WAL");
      // FULL: a committed save survives a power cut too, not only a killed process.
      store.db_.exec("PRAGMA synchronous = FULL");
    }
    store.format_version_ = static_cast<int>(version);
    store.read_header();
  } catch (const SqliteError& e) {
    throw MapStoreError(path + ": the map store is damaged: " + e.what());
  }
  return store;
}

void MapStore::read_header() {
  std::map<std::string, std::string> meta;
  SqliteStatement rows = db_.prepare("SELECT key, value FROM meta");
  while (rows.step()) meta[rows.column_text(0)] = rows.column_text(1);
  for (const char* key : {"front_end", "byte_order", "config", "view_cell_kind"})
    if (meta.find(key) == meta.end()) fail(std::string("table meta lacks '") + key + "'");
  if (meta["byte_order"] != host_byte_order())
    fail("written on a " + meta["byte_order"] + "-endian machine; this one is " +
         host_byte_order() + "-endian");
  front_end_ = meta["front_end"];
  if (meta["view_cell_kind"] != view_cell_kind(front_end_))
    fail("front end '" + front_end_ + "' does not go with view cells of kind '" +
         meta["view_cell_kind"] + "'");
  try {
    config_ = parse_ini_config(meta["config"], path() + " (stored configuration)");
  } catch (const ConfigError& e) {
    fail(std::string("the stored configuration is not valid: ") + e.what());
  }
  frames_ = static_cast<std::size_t>(db_.query_int("SELECT COUNT(*) FROM frames"));
  const std::int64_t state_rows = db_.query_int("SELECT COUNT(*) FROM run_state");
  const std::int64_t state_frames =
      state_rows ? db_.query_int("SELECT frames FROM run_state WHERE id = 1") : 0;
  if (state_frames != static_cast<std::int64_t>(frames_))
    fail("table frames holds " + std::to_string(frames_) + " frames but the saved state is after " +
         std::to_string(state_frames));
  if (frames_ > 0 &&
      db_.query_int("SELECT MAX(frame) FROM frames") + 1 != static_cast<std::int64_t>(frames_))
    fail("table frames does not number its frames 0, 1, 2, ...");
  saved_view_cells_ = static_cast<std::size_t>(db_.query_int("SELECT COUNT(*) FROM view_cells"));
  saved_links_ = static_cast<std::size_t>(db_.query_int("SELECT COUNT(*) FROM links"));
  saved_objects_ = static_cast<std::size_t>(db_.query_int("SELECT COUNT(*) FROM objects"));
}

void MapStore::check_same_run(const SystemConfig& config, const std::string& front_end) const {
  if (front_end != front_end_)
    fail("made with front end '" + front_end_ + "', not '" + front_end + "'");
  const std::vector<ConfigEntry> stored = config_entries(config_), given = config_entries(config);
  for (std::size_t i = 0; i < stored.size(); ++i)
    // topic_root only names ROS topics; it cannot change the map.
    if (stored[i].key != "topic_root" && stored[i].value != given[i].value)
      fail("made with a different configuration: [" + stored[i].section + "] " + stored[i].key +
           " is " + stored[i].value + " in the store but " + given[i].value + " now");
}

void MapStore::save(const RatSlamSystem& system, const std::vector<StoredFrame>& frames,
                    const SequenceProgress& progress) {
  if (!frames.empty() && frames.front().result.frame != frames_)
    fail("save of frame " + std::to_string(frames.front().result.frame) +
         " does not continue the saved frames (" + std::to_string(frames_) + ")");
  if (system.frames() != frames_ + frames.size())
    fail("save after " + std::to_string(system.frames()) + " frames holds " +
         std::to_string(frames.size()) + " new frames after " + std::to_string(frames_));
  try {
    SqliteTransaction transaction(db_);

    SqliteStatement frame = db_.prepare(
        "INSERT INTO frames VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    for (const StoredFrame& f : frames) {
      const FrameResult& r = f.result;
      frame.bind(1, as_int(r.frame)).bind(2, f.name).bind(3, r.time);
      frame.bind(4, std::int64_t{r.view.id}).bind(5, std::int64_t{r.view.is_new});
      frame.bind(6, r.view.error).bind(7, r.view.relative_rad);
      frame.bind(8, std::int64_t{static_cast<int>(r.action.type)});
      frame.bind(9, std::int64_t{r.action.src_id}).bind(10, std::int64_t{r.action.dest_id});
      frame.bind(11, r.action.relative_rad).bind(12, std::int64_t{r.experience_id});
      frame.bind(13, r.pose_cells.x).bind(14, r.pose_cells.y).bind(15, r.pose_cells.th);
      frame.bind(16, r.map_x).bind(17, r.map_y).bind(18, r.map_th);
      frame.run();
    }

    // Templates never change once made: append the new ones. GSOM neurons adapt: rewrite all.
    const ViewCells& cells = system.view_cells();
    const std::size_t first = cells.cells_change() ? 0 : saved_view_cells_;
    const ViewCellsState view_state = cells.state(first);
    SqliteStatement cell =
        db_.prepare("INSERT OR REPLACE INTO view_cells(id, data, mean) VALUES(?, ?, ?)");
    for (std::size_t i = 0; i < view_state.records.size(); ++i) {
      const std::vector<std::uint8_t>& record = view_state.records[i];
      cell.bind(1, as_int(first + i));
      bind_blob(cell, 2, record);
      if (view_state.kind == "templates" && !record.empty()) {
        double sum = 0.0;
        for (std::uint8_t p : record) sum += p;
        cell.bind(3, sum / (255.0 * static_cast<double>(record.size())));
      } else {
        cell.bind_null(3);
      }
      cell.run();
    }

    const ExperienceMapState map = system.experience_map().state();
    const ExperienceSelectorState selector = system.selector().state();
    SqliteStatement experience =
        db_.prepare("INSERT OR REPLACE INTO experiences VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?)");
    for (std::size_t i = 0; i < map.experiences.size(); ++i) {
      const Experience& e = map.experiences[i];
      const PoseCellPose& pc = selector.experiences.at(i).pose;
      experience.bind(1, std::int64_t{e.id}).bind(2, e.x).bind(3, e.y).bind(4, e.th);
      experience.bind(5, std::int64_t{e.view_id}).bind(6, e.time);
      experience.bind(7, pc.x).bind(8, pc.y).bind(9, pc.th);
      experience.run();
    }
    SqliteStatement link = db_.prepare("INSERT INTO links VALUES(?, ?, ?, ?, ?, ?, ?)");
    for (std::size_t i = saved_links_; i < map.links.size(); ++i) {
      const ExperienceLink& l = map.links[i];
      link.bind(1, as_int(i)).bind(2, std::int64_t{l.from}).bind(3, std::int64_t{l.to});
      link.bind(4, l.d).bind(5, l.heading_rad).bind(6, l.facing_rad).bind(7, l.dt);
      link.run();
    }
    SqliteStatement object = db_.prepare("INSERT INTO objects VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?)");
    for (std::size_t i = saved_objects_; i < map.objects.size(); ++i) {
      const MapObject& o = map.objects[i];
      object.bind(1, as_int(i)).bind(2, std::int64_t{o.experience_id}).bind(3, o.label);
      object.bind(4, o.score).bind(5, as_int(o.frame)).bind(6, o.bearing_rad);
      object.bind(7, std::int64_t{o.has_range}).bind(8, o.range_m).bind(9, o.extent_m);
      object.run();
    }

    const PoseCellState pc = system.pose_cells().state();
    std::vector<double> views;
    for (const PoseCellState::ViewCell& v : pc.views)
      views.insert(views.end(), {v.x, v.y, v.th, v.decay});
    SqliteStatement state = db_.prepare(
        "INSERT OR REPLACE INTO run_state VALUES(1, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
        "?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    state.bind(1, as_int(system.frames())).bind(2, system.time());
    bind_blob(state, 3, to_blob(pc.activity));
    bind_blob(state, 4, to_blob(views));
    state.bind(5, std::int64_t{pc.current_view}).bind(6, pc.view_delta_th_cells);
    state.bind(7, pc.best.x).bind(8, pc.best.y).bind(9, pc.best.th);
    state.bind(10, std::int64_t{selector.current}).bind(11, std::int64_t{selector.previous_view});
    state.bind(12, std::int64_t{map.current}).bind(13, map.accum_dx).bind(14, map.accum_dy);
    state.bind(15, map.accum_dt).bind(16, map.facing).bind(17, map.time);
    state.bind(18, std::int64_t{progress.image_width});
    state.bind(19, std::int64_t{progress.image_height});
    state.bind(20, as_int(progress.segment));
    state.bind(21, std::int64_t{progress.visual_odometry});
    state.bind(22, std::int64_t{progress.odometry.width});
    state.bind(23, std::int64_t{progress.odometry.height});
    bind_blob(state, 24, to_blob(progress.odometry.previous_trans));
    bind_blob(state, 25, to_blob(progress.odometry.previous_rot));
    state.run();

    transaction.commit();
  } catch (const SqliteError& e) {
    throw MapStoreError(path() + ": cannot save: " + e.what());
  }
  frames_ += frames.size();
  saved_view_cells_ = system.view_cells().size();
  saved_links_ = system.experience_map().links().size();
  saved_objects_ = system.experience_map().objects().size();
}

namespace {

// Doubles from a blob of `what`, which must hold a whole number of them.
std::vector<double> doubles_of(const std::vector<std::uint8_t>& bytes, const std::string& what,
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

// Rows of a table keyed 0, 1, 2, ...: throws naming the first gap.
void expect_id(std::int64_t id, std::size_t expected, const char* table, const std::string& path) {
  if (id != static_cast<std::int64_t>(expected))
    throw MapStoreError(path + ": table " + table + " has row " + std::to_string(id) +
                        " where row " + std::to_string(expected) + " belongs");
}

}  // namespace

std::optional<SystemState> MapStore::load_state() const {
  SystemState s;
  try {
    s.view_cells.kind = view_cell_kind(front_end_);
    SqliteStatement cells = db_.prepare("SELECT id, data FROM view_cells ORDER BY id");
    while (cells.step()) {
      expect_id(cells.column_int(0), s.view_cells.records.size(), "view_cells", path());
      s.view_cells.records.push_back(cells.column_blob(1));
    }

    SqliteStatement experiences = db_.prepare(
        "SELECT id, x, y, th, view_id, time, pc_x, pc_y, pc_th FROM experiences ORDER BY id");
    while (experiences.step()) {
      expect_id(experiences.column_int(0), s.map.experiences.size(), "experiences", path());
      Experience e;
      e.id = static_cast<int>(s.map.experiences.size());
      e.x = experiences.column_double(1);
      e.y = experiences.column_double(2);
      e.th = experiences.column_double(3);
      e.view_id = as_index(experiences.column_int(4), "experience view_id", path());
      e.time = experiences.column_double(5);
      s.map.experiences.push_back(e);
      ExperienceSelectorState::Experience r;
      r.pose = {experiences.column_double(6), experiences.column_double(7),
                experiences.column_double(8)};
      r.view_id = e.view_id;
      s.selector.experiences.push_back(r);
    }

    SqliteStatement links = db_.prepare(
        "SELECT id, from_id, to_id, d, heading_rad, facing_rad, dt FROM links ORDER BY id");
    while (links.step()) {
      expect_id(links.column_int(0), s.map.links.size(), "links", path());
      ExperienceLink l;
      l.from = as_index(links.column_int(1), "link from_id", path());
      l.to = as_index(links.column_int(2), "link to_id", path());
      l.d = links.column_double(3);
      l.heading_rad = links.column_double(4);
      l.facing_rad = links.column_double(5);
      l.dt = links.column_double(6);
      s.map.links.push_back(l);
    }

    SqliteStatement objects = db_.prepare(
        "SELECT id, experience_id, label, score, frame, bearing_rad, has_range, range_m, "
        "extent_m FROM objects ORDER BY id");
    while (objects.step()) {
      expect_id(objects.column_int(0), s.map.objects.size(), "objects", path());
      MapObject o;
      o.experience_id = as_index(objects.column_int(1), "object experience_id", path());
      o.label = objects.column_text(2);
      o.score = objects.column_double(3);
      o.frame = static_cast<std::size_t>(std::max<std::int64_t>(0, objects.column_int(4)));
      o.bearing_rad = objects.column_double(5);
      o.has_range = objects.column_int(6) != 0;
      o.range_m = objects.column_double(7);
      o.extent_m = objects.column_double(8);
      s.map.objects.push_back(o);
    }

    SqliteStatement state = db_.prepare(
        "SELECT frames, time, pose_cells, pose_cell_views, current_view, view_delta_th_cells, "
        "best_x, best_y, best_th, selector_current, selector_previous_view, map_current, "
        "accum_dx, accum_dy, accum_dt, facing, map_time FROM run_state WHERE id = 1");
    if (!state.step()) {
      // Never saved into: the state of a system that has seen no frame (empty tables).
      if (!s.view_cells.records.empty() || !s.map.experiences.empty())
        fail("holds view cells or experiences but no run_state row");
      return std::nullopt;
    }
    s.frames = static_cast<std::size_t>(std::max<std::int64_t>(0, state.column_int(0)));
    s.time = state.column_double(1);
    s.pose_cells.activity = doubles_of(state.column_blob(2), "run_state.pose_cells", path());
    const std::vector<double> views =
        doubles_of(state.column_blob(3), "run_state.pose_cell_views", path());
    if (views.size() % 4 != 0)
      fail("run_state.pose_cell_views does not hold 4 numbers per view cell");
    for (std::size_t i = 0; i < views.size(); i += 4)
      s.pose_cells.views.push_back({views[i], views[i + 1], views[i + 2], views[i + 3]});
    s.pose_cells.current_view = as_index(state.column_int(4), "run_state.current_view", path());
    s.pose_cells.view_delta_th_cells = state.column_double(5);
    s.pose_cells.best = {state.column_double(6), state.column_double(7), state.column_double(8)};
    s.selector.current = as_index(state.column_int(9), "run_state.selector_current", path());
    s.selector.previous_view =
        as_index(state.column_int(10), "run_state.selector_previous_view", path());
    s.map.current = as_index(state.column_int(11), "run_state.map_current", path());
    s.map.accum_dx = state.column_double(12);
    s.map.accum_dy = state.column_double(13);
    s.map.accum_dt = state.column_double(14);
    s.map.facing = state.column_double(15);
    s.map.time = state.column_double(16);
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
}

SequenceProgress MapStore::load_progress() const {
  SequenceProgress p;
  try {
    SqliteStatement state = db_.prepare(
        "SELECT image_width, image_height, segment, visual_odometry, vo_width, vo_height, "
        "vo_previous_trans, vo_previous_rot FROM run_state WHERE id = 1");
    if (!state.step()) return p;
    p.image_width = as_index(state.column_int(0), "run_state.image_width", path());
    p.image_height = as_index(state.column_int(1), "run_state.image_height", path());
    p.segment = static_cast<std::size_t>(std::max<std::int64_t>(0, state.column_int(2)));
    p.visual_odometry = state.column_int(3) != 0;
    p.odometry.width = as_index(state.column_int(4), "run_state.vo_width", path());
    p.odometry.height = as_index(state.column_int(5), "run_state.vo_height", path());
    p.odometry.previous_trans =
        doubles_of(state.column_blob(6), "run_state.vo_previous_trans", path());
    p.odometry.previous_rot = doubles_of(state.column_blob(7), "run_state.vo_previous_rot", path());
  } catch (const SqliteError& e) {
    fail(std::string("the map store is damaged: ") + e.what());
  }
  return p;
}

std::vector<StoredFrame> MapStore::load_frames() const {
  std::vector<StoredFrame> frames;
  try {
    SqliteStatement rows = db_.prepare("SELECT * FROM frames ORDER BY frame");
    while (rows.step()) {
      expect_id(rows.column_int(0), frames.size(), "frames", path());
      StoredFrame f;
      FrameResult& r = f.result;
      r.frame = frames.size();
      f.name = rows.column_text(1);
      r.time = rows.column_double(2);
      r.view.id = as_index(rows.column_int(3), "frame view_id", path());
      r.view.is_new = rows.column_int(4) != 0;
      r.view.error = rows.column_double(5);
      r.view.relative_rad = rows.column_double(6);
      const std::int64_t action = rows.column_int(7);
      if (action < 0 || action > 3)
        fail("frame " + std::to_string(r.frame) + " has action " + std::to_string(action));
      r.action.type = static_cast<ExperienceActionType>(action);
      r.action.src_id = as_index(rows.column_int(8), "frame action_src", path());
      r.action.dest_id = as_index(rows.column_int(9), "frame action_dest", path());
      r.action.relative_rad = rows.column_double(10);
      r.experience_id = as_index(rows.column_int(11), "frame experience_id", path());
      r.pose_cells = {rows.column_double(12), rows.column_double(13), rows.column_double(14)};
      r.map_x = rows.column_double(15);
      r.map_y = rows.column_double(16);
      r.map_th = rows.column_double(17);
      frames.push_back(std::move(f));
    }
  } catch (const SqliteError& e) {
    fail(std::string("the map store is damaged: ") + e.what());
  }
  return frames;
}

}  // namespace ratslam::store
