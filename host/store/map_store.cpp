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
#include "store/row_checksum.hpp"

namespace ratslam::store {
namespace {

namespace fs = std::filesystem;

// The schema of format version 2 (docs/map-store.md describes every column). Every row ends in
// its checksum (RowChecksum over the table name and the row's other values, in column order).
const char* const kSchema = R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL, checksum INTEGER NOT NULL)
                  WITHOUT ROWID;
CREATE TABLE config(section TEXT NOT NULL, key TEXT NOT NULL, value TEXT NOT NULL,
                    checksum INTEGER NOT NULL, PRIMARY KEY(section, key)) WITHOUT ROWID;
CREATE TABLE view_cells(id INTEGER PRIMARY KEY, data BLOB NOT NULL, mean REAL,
                        annotation BLOB NOT NULL, checksum INTEGER NOT NULL);
CREATE TABLE experiences(id INTEGER PRIMARY KEY, x REAL NOT NULL, y REAL NOT NULL,
                         th REAL NOT NULL, view_id INTEGER NOT NULL, time REAL NOT NULL,
                         pc_x REAL NOT NULL, pc_y REAL NOT NULL, pc_th REAL NOT NULL,
                         checksum INTEGER NOT NULL);
CREATE TABLE links(id INTEGER PRIMARY KEY, from_id INTEGER NOT NULL, to_id INTEGER NOT NULL,
                   d REAL NOT NULL, heading_rad REAL NOT NULL, facing_rad REAL NOT NULL,
                   dt REAL NOT NULL, checksum INTEGER NOT NULL);
CREATE TABLE objects(id INTEGER PRIMARY KEY, experience_id INTEGER NOT NULL, label TEXT NOT NULL,
                     score REAL NOT NULL, frame INTEGER NOT NULL, bearing_rad REAL NOT NULL,
                     has_range INTEGER NOT NULL, range_m REAL NOT NULL, extent_m REAL NOT NULL,
                     checksum INTEGER NOT NULL);
CREATE TABLE frames(frame INTEGER PRIMARY KEY, name TEXT NOT NULL, time REAL NOT NULL,
                    view_id INTEGER NOT NULL, view_is_new INTEGER NOT NULL, view_error REAL,
                    view_relative_rad REAL NOT NULL, action INTEGER NOT NULL,
                    action_src INTEGER NOT NULL, action_dest INTEGER NOT NULL,
                    action_relative_rad REAL NOT NULL, experience_id INTEGER NOT NULL,
                    pc_x REAL NOT NULL, pc_y REAL NOT NULL, pc_th REAL NOT NULL,
                    map_x REAL NOT NULL, map_y REAL NOT NULL, map_th REAL NOT NULL,
                    checksum INTEGER NOT NULL);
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
                       vo_previous_rot BLOB NOT NULL, view_cells_front_end BLOB NOT NULL,
                       checksum INTEGER NOT NULL);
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
  if (front_end == "gist") return "gsom";
  if (front_end == "semantic") return "semantic";
  return "templates";
}

// Binds one row's values in column order and checksums them; run() binds the checksum as the
// last parameter and runs the statement. One RowWriter per row.
class RowWriter {
 public:
  RowWriter(SqliteStatement& statement, const char* table) : s_(statement), sum_(table) {}
  RowWriter& integer(std::int64_t v) {
    s_.bind(++index_, v);
    sum_.add(v);
    return *this;
  }
  RowWriter& real(double v) {
    s_.bind(++index_, v);
    sum_.add(v);
    return *this;
  }
  RowWriter& text(const std::string& v) {
    s_.bind(++index_, v);
    sum_.add(v);
    return *this;
  }
  RowWriter& blob(const std::vector<std::uint8_t>& v) {
    s_.bind_blob(++index_, v.data(), v.size());
    sum_.add_blob(v);
    return *this;
  }
  RowWriter& null() {
    s_.bind_null(++index_);
    sum_.add_null();
    return *this;
  }
  void run() {
    s_.bind(++index_, sum_.value());
    s_.run();
  }

 private:
  SqliteStatement& s_;
  RowChecksum sum_;
  int index_ = 0;
};

// Reads one row's columns in order, checksumming what it reads; verify() compares the next
// column, the stored checksum. Every column before it must have been read.
class RowReader {
 public:
  RowReader(const SqliteStatement& statement, const char* table)
      : s_(statement), table_(table), sum_(table) {}
  std::int64_t integer() {
    const std::int64_t v = s_.column_int(index_++);
    sum_.add(v);
    return v;
  }
  double real() {
    const double v = s_.column_double(index_++);
    sum_.add(v);
    return v;
  }
  std::string text() {
    std::string v = s_.column_text(index_++);
    sum_.add(v);
    return v;
  }
  std::vector<std::uint8_t> blob() {
    std::vector<std::uint8_t> v = s_.column_blob(index_++);
    sum_.add_blob(v);
    return v;
  }
  //! Throws MapStoreError naming the table and `row` when the stored checksum differs.
  void verify(const std::string& path, const std::string& row) const {
    if (s_.is_null(index_) || s_.column_int(index_) != sum_.value())
      throw MapStoreError(path + ": table " + table_ + ", " + row +
                          ": checksum mismatch (the stored data was changed or damaged)");
  }
  //! For tables keyed 0, 1, 2, ...: verify() for row `id`, described as "<what> <id>", then
  //! expect_id() that it is row `expected` of the table.
  void verify_numbered(const std::string& path, std::int64_t id, const char* what,
                       std::size_t expected) const;

 private:
  const SqliteStatement& s_;
  std::string table_;
  RowChecksum sum_;
  int index_ = 0;
};

// "key = value" lines (front-end settings) as ordered pairs; blank lines are skipped.
std::vector<std::pair<std::string, std::string>> settings_entries(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> entries;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(begin, end - begin);
    begin = end + 1;
    if (line.empty()) continue;
    const std::size_t eq = line.find(" = ");
    if (eq == std::string::npos)
      entries.emplace_back(line, "");
    else
      entries.emplace_back(line.substr(0, eq), line.substr(eq + 3));
  }
  return entries;
}

std::int64_t as_int(std::size_t v) { return static_cast<std::int64_t>(v); }

}  // namespace

MapStore::MapStore(SqliteDatabase db) : db_(std::move(db)) {}

void MapStore::fail(const std::string& what) const { throw MapStoreError(path() + ": " + what); }

MapStore MapStore::create(const std::string& path, const SystemConfig& config,
                          const std::string& front_end, const std::string& front_end_settings) {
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
      SqliteStatement meta = db.prepare("INSERT INTO meta(key, value, checksum) VALUES(?, ?, ?)");
      const std::pair<const char*, std::string> rows[] = {
          {"format_version", std::to_string(kMapStoreFormatVersion)},
          {"program", "ratslam 0.1.0"},
          {"front_end", front_end},
          {"front_end_settings", front_end_settings},
          {"view_cell_kind", view_cell_kind(front_end)},
          {"byte_order", host_byte_order()},
          {"config", format_ini_config(config)}};
      for (const auto& [key, value] : rows) RowWriter(meta, "meta").text(key).text(value).run();
      SqliteStatement entry =
          db.prepare("INSERT INTO config(section, key, value, checksum) VALUES(?, ?, ?, ?)");
      for (const ConfigEntry& e : config_entries(config))
        RowWriter(entry, "config").text(e.section).text(e.key).text(e.value).run();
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
  if (version < kMapStoreFormatVersion)
    // Version 1 kept no checksums: nothing could tell its values are intact, so it is not read.
    throw MapStoreError(path + ": map-store format version " + std::to_string(version) +
                        " is older than this program reads (version " +
                        std::to_string(kMapStoreFormatVersion) +
                        ", which added row checksums); make the map again with this ratslam");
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
  SqliteStatement rows = db_.prepare("SELECT key, value, checksum FROM meta");
  while (rows.step()) {
    RowReader row(rows, "meta");
    const std::string key = row.text();
    meta[key] = row.text();
    row.verify(path(), "key '" + key + "'");
  }
  // Not read back (meta.config is), but what a user reads with SQL must be intact too.
  SqliteStatement entries = db_.prepare("SELECT section, key, value, checksum FROM config");
  while (entries.step()) {
    RowReader row(entries, "config");
    const std::string section = row.text();
    const std::string key = row.text();
    row.text();
    row.verify(path(), "key [" + section + "] " + key);
  }
  for (const char* key :
       {"front_end", "front_end_settings", "byte_order", "config", "view_cell_kind"})
    if (meta.find(key) == meta.end()) fail(std::string("table meta lacks '") + key + "'");
  if (meta["byte_order"] != host_byte_order())
    fail("written on a " + meta["byte_order"] + "-endian machine; this one is " +
         host_byte_order() + "-endian");
  front_end_ = meta["front_end"];
  front_end_settings_ = meta["front_end_settings"];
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

void MapStore::check_same_front_end_settings(const std::string& front_end_settings) const {
  const auto stored = settings_entries(front_end_settings_);
  const auto given = settings_entries(front_end_settings);
  auto find = [](const auto& entries, const std::string& key) {
    return std::find_if(entries.begin(), entries.end(),
                        [&key](const auto& e) { return e.first == key; });
  };
  for (const auto& [key, value] : stored) {
    const auto it = find(given, key);
    if (it == given.end())
      fail("made with front-end setting " + key + " = " + value + ", which this run lacks");
    if (it->second != value)
      fail("made with different front-end settings: " + key + " is " + value +
           " in the store but " + it->second + " now");
  }
  for (const auto& [key, value] : given)
    if (find(stored, key) == stored.end())
      fail("this run has front-end setting " + key + " = " + value + ", which the store lacks");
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
        "INSERT INTO frames VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    for (const StoredFrame& f : frames) {
      const FrameResult& r = f.result;
      RowWriter(frame, "frames")
          .integer(as_int(r.frame))
          .text(f.name)
          .real(r.time)
          .integer(r.view.id)
          .integer(r.view.is_new)
          .real(r.view.error)
          .real(r.view.relative_rad)
          .integer(static_cast<int>(r.action.type))
          .integer(r.action.src_id)
          .integer(r.action.dest_id)
          .real(r.action.relative_rad)
          .integer(r.experience_id)
          .real(r.pose_cells.x)
          .real(r.pose_cells.y)
          .real(r.pose_cells.th)
          .real(r.map_x)
          .real(r.map_y)
          .real(r.map_th)
          .run();
    }

    // Templates never change once made: append the new ones. GSOM neurons adapt: rewrite all.
    const ViewCells& cells = system.view_cells();
    const std::size_t first = cells.cells_change() ? 0 : saved_view_cells_;
    const ViewCellsState view_state = cells.state(first);
    if (!view_state.annotations.empty() &&
        view_state.annotations.size() != view_state.records.size())
      fail("cannot save: the view cells gave " + std::to_string(view_state.annotations.size()) +
           " annotations for " + std::to_string(view_state.records.size()) + " cells");
    SqliteStatement cell = db_.prepare(
        "INSERT OR REPLACE INTO view_cells(id, data, mean, annotation, checksum) "
        "VALUES(?, ?, ?, ?, ?)");
    const std::vector<std::uint8_t> no_annotation;
    for (std::size_t i = 0; i < view_state.records.size(); ++i) {
      const std::vector<std::uint8_t>& record = view_state.records[i];
      RowWriter row(cell, "view_cells");
      row.integer(as_int(first + i)).blob(record);
      // Templates (plain or semantic) are 8-bit pixels: their mean, for SQL readers.
      if (view_state.kind != "gsom" && !record.empty()) {
        double sum = 0.0;
        for (std::uint8_t p : record) sum += p;
        row.real(sum / (255.0 * static_cast<double>(record.size())));
      } else {
        row.null();
      }
      row.blob(view_state.annotations.empty() ? no_annotation : view_state.annotations[i]);
      row.run();
    }

    const ExperienceMapState map = system.experience_map().state();
    const ExperienceSelectorState selector = system.selector().state();
    SqliteStatement experience =
        db_.prepare("INSERT OR REPLACE INTO experiences VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    for (std::size_t i = 0; i < map.experiences.size(); ++i) {
      const Experience& e = map.experiences[i];
      const PoseCellPose& pc = selector.experiences.at(i).pose;
      RowWriter(experience, "experiences")
          .integer(e.id)
          .real(e.x)
          .real(e.y)
          .real(e.th)
          .integer(e.view_id)
          .real(e.time)
          .real(pc.x)
          .real(pc.y)
          .real(pc.th)
          .run();
    }
    SqliteStatement link = db_.prepare("INSERT INTO links VALUES(?, ?, ?, ?, ?, ?, ?, ?)");
    for (std::size_t i = saved_links_; i < map.links.size(); ++i) {
      const ExperienceLink& l = map.links[i];
      RowWriter(link, "links")
          .integer(as_int(i))
          .integer(l.from)
          .integer(l.to)
          .real(l.d)
          .real(l.heading_rad)
          .real(l.facing_rad)
          .real(l.dt)
          .run();
    }
    SqliteStatement object =
        db_.prepare("INSERT INTO objects VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    for (std::size_t i = saved_objects_; i < map.objects.size(); ++i) {
      const MapObject& o = map.objects[i];
      RowWriter(object, "objects")
          .integer(as_int(i))
          .integer(o.experience_id)
          .text(o.label)
          .real(o.score)
          .integer(as_int(o.frame))
          .real(o.bearing_rad)
          .integer(o.has_range)
          .real(o.range_m)
          .real(o.extent_m)
          .run();
    }

    const PoseCellState pc = system.pose_cells().state();
    std::vector<double> views;
    for (const PoseCellState::ViewCell& v : pc.views)
      views.insert(views.end(), {v.x, v.y, v.th, v.decay});
    SqliteStatement state = db_.prepare(
        "INSERT OR REPLACE INTO run_state VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
        "?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    RowWriter(state, "run_state")
        .integer(1)
        .integer(as_int(system.frames()))
        .real(system.time())
        .blob(to_blob(pc.activity))
        .blob(to_blob(views))
        .integer(pc.current_view)
        .real(pc.view_delta_th_cells)
        .real(pc.best.x)
        .real(pc.best.y)
        .real(pc.best.th)
        .integer(selector.current)
        .integer(selector.previous_view)
        .integer(map.current)
        .real(map.accum_dx)
        .real(map.accum_dy)
        .real(map.accum_dt)
        .real(map.facing)
        .real(map.time)
        .integer(progress.image_width)
        .integer(progress.image_height)
        .integer(as_int(progress.segment))
        .integer(progress.visual_odometry)
        .integer(progress.odometry.width)
        .integer(progress.odometry.height)
        .blob(to_blob(progress.odometry.previous_trans))
        .blob(to_blob(progress.odometry.previous_rot))
        .blob(view_state.front_end)
        .run();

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

void RowReader::verify_numbered(const std::string& path, std::int64_t id, const char* what,
                                std::size_t expected) const {
  const std::string n = std::to_string(id);
  verify(path, "row " + n + " (" + what + " " + n + ")");
  expect_id(id, expected, table_.c_str(), path);
}

std::size_t as_count(std::int64_t v) {
  return static_cast<std::size_t>(std::max<std::int64_t>(0, v));
}

// Every SELECT below names its columns, in table order: a store whose table lacks one fails to
// prepare (a named error) rather than reading past the row.

// The run_state row, every column, its checksum verified.
struct RunStateRow {
  std::size_t frames = 0;
  double time = 0.0;
  std::vector<std::uint8_t> pose_cells, pose_cell_views;
  std::int64_t current_view = -1;
  double view_delta_th_cells = 0.0, best_x = 0.0, best_y = 0.0, best_th = 0.0;
  std::int64_t selector_current = -1, selector_previous_view = -1, map_current = -1;
  double accum_dx = 0.0, accum_dy = 0.0, accum_dt = 0.0, facing = 0.0, map_time = 0.0;
  std::int64_t image_width = 0, image_height = 0, segment = 0, visual_odometry = 0;
  std::int64_t vo_width = 0, vo_height = 0;
  std::vector<std::uint8_t> vo_previous_trans, vo_previous_rot, view_cells_front_end;
};

std::optional<RunStateRow> read_run_state(const SqliteDatabase& db) {
  SqliteStatement statement = db.prepare(
      "SELECT id, frames, time, pose_cells, pose_cell_views, current_view, view_delta_th_cells, "
      "best_x, best_y, best_th, selector_current, selector_previous_view, map_current, accum_dx, "
      "accum_dy, accum_dt, facing, map_time, image_width, image_height, segment, "
      "visual_odometry, vo_width, vo_height, vo_previous_trans, vo_previous_rot, "
      "view_cells_front_end, checksum FROM run_state WHERE id = 1");
  if (!statement.step()) return std::nullopt;
  RowReader row(statement, "run_state");
  RunStateRow r;
  row.integer();  // id, 1
  r.frames = as_count(row.integer());
  r.time = row.real();
  r.pose_cells = row.blob();
  r.pose_cell_views = row.blob();
  r.current_view = row.integer();
  r.view_delta_th_cells = row.real();
  r.best_x = row.real();
  r.best_y = row.real();
  r.best_th = row.real();
  r.selector_current = row.integer();
  r.selector_previous_view = row.integer();
  r.map_current = row.integer();
  r.accum_dx = row.real();
  r.accum_dy = row.real();
  r.accum_dt = row.real();
  r.facing = row.real();
  r.map_time = row.real();
  r.image_width = row.integer();
  r.image_height = row.integer();
  r.segment = row.integer();
  r.visual_odometry = row.integer();
  r.vo_width = row.integer();
  r.vo_height = row.integer();
  r.vo_previous_trans = row.blob();
  r.vo_previous_rot = row.blob();
  r.view_cells_front_end = row.blob();
  row.verify(db.path(), "row 1");
  return r;
}

}  // namespace

std::optional<SystemState> MapStore::load_state() const {
  SystemState s;
  try {
    s.view_cells.kind = view_cell_kind(front_end_);
    SqliteStatement cells =
        db_.prepare("SELECT id, data, mean, annotation, checksum FROM view_cells ORDER BY id");
    bool annotated = false;
    while (cells.step()) {
      RowReader row(cells, "view_cells");
      const std::int64_t id = row.integer();
      std::vector<std::uint8_t> data = row.blob();
      row.real();  // mean: for SQL readers only
      std::vector<std::uint8_t> annotation = row.blob();
      row.verify_numbered(path(), id, "view cell", s.view_cells.records.size());
      s.view_cells.records.push_back(std::move(data));
      annotated = annotated || !annotation.empty();
      s.view_cells.annotations.push_back(std::move(annotation));
    }
    // Front ends that annotate nothing get no annotations (every one empty).
    if (!annotated) s.view_cells.annotations.clear();

    SqliteStatement experiences = db_.prepare(
        "SELECT id, x, y, th, view_id, time, pc_x, pc_y, pc_th, checksum FROM experiences ORDER "
        "BY id");
    while (experiences.step()) {
      RowReader row(experiences, "experiences");
      const std::int64_t id = row.integer();
      Experience e;
      e.id = static_cast<int>(s.map.experiences.size());
      e.x = row.real();
      e.y = row.real();
      e.th = row.real();
      const std::int64_t view_id = row.integer();
      e.time = row.real();
      ExperienceSelectorState::Experience r;
      r.pose.x = row.real();
      r.pose.y = row.real();
      r.pose.th = row.real();
      row.verify_numbered(path(), id, "experience", s.map.experiences.size());
      e.view_id = as_index(view_id, "experience view_id", path());
      r.view_id = e.view_id;
      s.map.experiences.push_back(e);
      s.selector.experiences.push_back(r);
    }

    SqliteStatement links = db_.prepare(
        "SELECT id, from_id, to_id, d, heading_rad, facing_rad, dt, checksum FROM links ORDER BY "
        "id");
    while (links.step()) {
      RowReader row(links, "links");
      const std::int64_t id = row.integer();
      const std::int64_t from = row.integer(), to = row.integer();
      ExperienceLink l;
      l.d = row.real();
      l.heading_rad = row.real();
      l.facing_rad = row.real();
      l.dt = row.real();
      row.verify_numbered(path(), id, "link", s.map.links.size());
      l.from = as_index(from, "link from_id", path());
      l.to = as_index(to, "link to_id", path());
      s.map.links.push_back(l);
    }

    SqliteStatement objects = db_.prepare(
        "SELECT id, experience_id, label, score, frame, bearing_rad, has_range, range_m, "
        "extent_m, checksum FROM objects ORDER BY id");
    while (objects.step()) {
      RowReader row(objects, "objects");
      const std::int64_t id = row.integer();
      const std::int64_t experience_id = row.integer();
      MapObject o;
      o.label = row.text();
      o.score = row.real();
      o.frame = as_count(row.integer());
      o.bearing_rad = row.real();
      o.has_range = row.integer() != 0;
      o.range_m = row.real();
      o.extent_m = row.real();
      row.verify_numbered(path(), id, "object", s.map.objects.size());
      o.experience_id = as_index(experience_id, "object experience_id", path());
      s.map.objects.push_back(o);
    }

    const std::optional<RunStateRow> state = read_run_state(db_);
    if (!state) {
      // Never saved into: the state of a system that has seen no frame (empty tables).
      if (!s.view_cells.records.empty() || !s.map.experiences.empty())
        fail("holds view cells or experiences but no run_state row");
      return std::nullopt;
    }
    s.frames = state->frames;
    s.time = state->time;
    s.pose_cells.activity = doubles_of(state->pose_cells, "run_state.pose_cells", path());
    const std::vector<double> views =
        doubles_of(state->pose_cell_views, "run_state.pose_cell_views", path());
    if (views.size() % 4 != 0)
      fail("run_state.pose_cell_views does not hold 4 numbers per view cell");
    for (std::size_t i = 0; i < views.size(); i += 4)
      s.pose_cells.views.push_back({views[i], views[i + 1], views[i + 2], views[i + 3]});
    s.pose_cells.current_view = as_index(state->current_view, "run_state.current_view", path());
    s.pose_cells.view_delta_th_cells = state->view_delta_th_cells;
    s.pose_cells.best = {state->best_x, state->best_y, state->best_th};
    s.selector.current = as_index(state->selector_current, "run_state.selector_current", path());
    s.selector.previous_view =
        as_index(state->selector_previous_view, "run_state.selector_previous_view", path());
    s.map.current = as_index(state->map_current, "run_state.map_current", path());
    s.map.accum_dx = state->accum_dx;
    s.map.accum_dy = state->accum_dy;
    s.map.accum_dt = state->accum_dt;
    s.map.facing = state->facing;
    s.map.time = state->map_time;
    s.view_cells.front_end = state->view_cells_front_end;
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
    SqliteStatement rows = db_.prepare(
        "SELECT frame, name, time, view_id, view_is_new, view_error, view_relative_rad, action, "
        "action_src, action_dest, action_relative_rad, experience_id, pc_x, pc_y, pc_th, map_x, "
        "map_y, map_th, checksum FROM frames ORDER BY frame");
    while (rows.step()) {
      RowReader row(rows, "frames");
      const std::int64_t id = row.integer();
      StoredFrame f;
      FrameResult& r = f.result;
      r.frame = frames.size();
      f.name = row.text();
      r.time = row.real();
      const std::int64_t view_id = row.integer();
      r.view.is_new = row.integer() != 0;
      r.view.error = row.real();
      r.view.relative_rad = row.real();
      const std::int64_t action = row.integer();
      const std::int64_t src = row.integer(), dest = row.integer();
      r.action.relative_rad = row.real();
      const std::int64_t experience_id = row.integer();
      r.pose_cells.x = row.real();
      r.pose_cells.y = row.real();
      r.pose_cells.th = row.real();
      r.map_x = row.real();
      r.map_y = row.real();
      r.map_th = row.real();
      row.verify_numbered(path(), id, "frame", frames.size());
      r.view.id = as_index(view_id, "frame view_id", path());
      if (action < 0 || action > 3)
        fail("frame " + std::to_string(r.frame) + " has action " + std::to_string(action));
      r.action.type = static_cast<ExperienceActionType>(action);
      r.action.src_id = as_index(src, "frame action_src", path());
      r.action.dest_id = as_index(dest, "frame action_dest", path());
      r.experience_id = as_index(experience_id, "frame experience_id", path());
      frames.push_back(std::move(f));
    }
  } catch (const SqliteError& e) {
    fail(std::string("the map store is damaged: ") + e.what());
  }
  return frames;
}

}  // namespace ratslam::store
