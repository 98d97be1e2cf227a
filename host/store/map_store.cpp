// MapStore::create, open and the checks of a store against a run; saving and loading the state
// are in map_store_save.cpp and map_store_load.cpp, the tables in store_tables.cpp.
#include "store/map_store.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <system_error>
#include <utility>

#include "config/ini_config.hpp"
#include "store/leftover_creations.hpp"
#include "store/row_io.hpp"
#include "store/store_tables.hpp"
#include "store/view_cell_kind.hpp"

namespace ratslam::store {
namespace {

namespace fs = std::filesystem;

// The page size a new store is made with (bytes; SQLite's default is 4096).
constexpr int kMapStorePageSize = 16384;

// Blobs of doubles are the host's IEEE-754 bytes; the store records the byte order it used.
const char* host_byte_order() {
  const std::uint16_t probe = 1;
  std::uint8_t first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 1 ? "little" : "big";
}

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

// A path the store will be made at: not a folder, and in a folder that exists.
void check_new_store_path(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw MapStoreError(path + ": is a folder, not a map store file");
  if (fs::exists(path, ec))
    throw MapStoreError(path +
                        ": a map store already exists there (give --resume to continue "
                        "it, or remove it)");
  const fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) return;
  if (!fs::exists(parent, ec))
    throw MapStoreError(path + ": the folder " + parent.string() + " does not exist");
  if (!fs::is_directory(parent, ec))
    throw MapStoreError(path + ": " + parent.string() + " is not a folder");
}

// True when the file's header says WAL mode (bytes 18 and 19 are 2) but no `-wal` file is beside
// it: the file holds all of its content, yet SQLite would make `-shm` and `-wal` files to read it.
bool is_closed_wal_store(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char header[20] = {};
  if (!in.read(header, sizeof header)) return false;
  std::error_code ec;
  return header[18] == 2 && header[19] == 2 && !fs::exists(path + "-wal", ec);
}

// Removes what a killed creation of `path` left beside it, saying so.
void clean_leftover_creations(const std::string& path) {
  for (const std::string& name : remove_leftover_creations(path))
    spdlog::info("removed {}, left by a creation of {} that was stopped", name, path);
}

}  // namespace

std::string utc_timestamp_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

MapStore::MapStore(SqliteDatabase db) : db_(std::move(db)) {}

MapStore::~MapStore() {
  if (!writable_ || !db_.handle()) return;
  try {
    // Checkpoints the WAL into the file and removes it. If a reader holds the store, this fails
    // after the busy timeout and the store stays in WAL mode, which is just as valid.
    db_.exec("PRAGMA journal_mode = DELETE");
  } catch (const SqliteError&) {
  }
}

void MapStore::fail(const std::string& what) const { throw MapStoreError(path() + ": " + what); }

MapStore MapStore::create(const std::string& path, const SystemConfig& config,
                          const std::string& front_end, const std::string& front_end_settings) {
  check_new_store_path(path);
  clean_leftover_creations(path);
  std::error_code ec;
  // Built under a temporary name, then renamed: a crash never leaves a half-made store at path.
  std::random_device rd;
  const std::string temp = path + ".creating-" + std::to_string(rd());
  try {
    {
      SqliteDatabase db(temp, SqliteDatabase::Mode::kCreate);
      // 16 KiB pages: a table row lives on one leaf page, so rows of 2 KB descriptors
      // (sequence_frames) fill 4 KiB pages only half (one row a page) but 16 KiB ones to 90 %.
      db.exec("PRAGMA page_size = " + std::to_string(kMapStorePageSize));
      SqliteTransaction transaction(db);
      db.exec(map_store_schema());
      db.exec("PRAGMA application_id = " + std::to_string(kMapStoreApplicationId));
      db.exec("PRAGMA user_version = " + std::to_string(kMapStoreFormatVersion));
      SqliteStatement meta = db.prepare(meta_table().insert_sql());
      const MetaRow rows[] = {{"format_version", std::to_string(kMapStoreFormatVersion)},
                              {"program", "ratslam 0.1.0"},
                              {"front_end", front_end},
                              {"front_end_settings", front_end_settings},
                              {"view_cell_kind", view_cell_kind(front_end)},
                              {"byte_order", host_byte_order()},
                              {"config", format_ini_config(config)}};
      for (const MetaRow& row : rows) meta_table().insert(meta, row);
      SqliteStatement entry = db.prepare(config_table().insert_sql());
      for (const ConfigEntry& e : config_entries(config))
        config_table().insert(entry, {e.section, e.key, e.value});
      transaction.commit();
    }
    fs::rename(temp, path);
  } catch (const std::exception& e) {
    fs::remove(temp, ec);
    // The reason without the temporary name, which means nothing to the user.
    const auto* sqlite = dynamic_cast<const SqliteError*>(&e);
    const auto* filesystem = dynamic_cast<const fs::filesystem_error*>(&e);
    throw MapStoreError(path + ": cannot create the map store: " +
                        (sqlite       ? sqlite->reason()
                         : filesystem ? filesystem->code().message()
                                      : std::string(e.what())));
  }
  return open(path, true);
}

namespace {

// Refuses a file that is not a map store, or one of a format version this program does not read.
void check_format(const std::string& path, std::int64_t application_id, std::int64_t version) {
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
  if (version < kOldestReadableMapStoreFormatVersion)
    // Version 1 kept no checksums: nothing could tell its values are intact, so it is not read.
    throw MapStoreError(path + ": map-store format version " + std::to_string(version) +
                        " is older than this program reads (version " +
                        std::to_string(kOldestReadableMapStoreFormatVersion) +
                        ", which added row checksums); make the map again with this ratslam");
}

}  // namespace

MapStore MapStore::open(const std::string& path, bool writable) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw MapStoreError(path + ": no such map store");
  if (fs::is_directory(path, ec)) throw MapStoreError(path + ": is a folder, not a map store file");
  if (!fs::is_regular_file(path, ec)) throw MapStoreError(path + ": not a file");
  if (writable) clean_leftover_creations(path);
  // Read-only, a store whose last writer closed it needs no locks: opened as immutable, SQLite
  // makes no -shm/-wal files. A store being written (or left by a killed run) has its -wal file,
  // which holds its latest saves, so it is read through SQLite's locks as usual.
  const SqliteDatabase::Mode mode = writable                    ? SqliteDatabase::Mode::kReadWrite
                                    : is_closed_wal_store(path) ? SqliteDatabase::Mode::kImmutable
                                                                : SqliteDatabase::Mode::kReadOnly;
  auto open_database = [&]() {
    try {
      return SqliteDatabase(path, mode);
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
    // A truncated or overwritten file can fail here already, before the integrity check.
    if (e.is_damaged()) throw MapStoreError(path + ": the map store is damaged: " + e.reason());
    throw MapStoreError(path + ": not a ratslam map store (" + e.what() + ")");
  }
  check_format(path, application_id, version);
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
      // WAL mode comes with the first save (MapStore::save), so a store opened for writing and
      // then refused (another configuration, another image size) is left exactly as it was.
      store.writable_ = true;
      // FULL: a committed save survives a power cut too, not only a killed process.
      store.db_.exec("PRAGMA synchronous = FULL");
    }
    store.format_version_ = static_cast<int>(version);
    store.read_header();
  } catch (const SqliteError& e) {
    throw MapStoreError(path + ": the map store is damaged: " +
                        (e.is_damaged() ? e.reason() : std::string(e.what())));
  }
  return store;
}

void MapStore::read_header() {
  std::map<std::string, std::string> meta;
  SqliteStatement rows = db_.prepare(meta_table().select_sql());
  while (rows.step()) {
    RowReader reader(rows, meta_table().name());
    const MetaRow row = meta_table().read(reader);
    reader.verify(path(), "key '" + row.key + "'");
    meta[row.key] = row.value;
  }
  // Not read back (meta.config is), but what a user reads with SQL must be intact too.
  SqliteStatement entries = db_.prepare(config_table().select_sql());
  while (entries.step()) {
    RowReader reader(entries, config_table().name());
    const ConfigRow row = config_table().read(reader);
    reader.verify(path(), "key [" + row.section + "] " + row.key);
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
  if (format_version_ >= 4) {
    // The sequence view cells store every frame they see; a run without them stores none.
    saved_sequence_frames_ =
        static_cast<std::size_t>(db_.query_int("SELECT COUNT(*) FROM sequence_frames"));
    if (saved_sequence_frames_ != 0 && saved_sequence_frames_ != frames_)
      fail("table sequence_frames holds " + std::to_string(saved_sequence_frames_) +
           " frames but table frames " + std::to_string(frames_));
  }
  read_sessions();
}

void MapStore::read_sessions() {
  sessions_.clear();
  if (format_version_ < 3) {
    // Before the sessions table every store held one run.
    if (frames_ > 0) sessions_.push_back({1, 0, frames_, "", ""});
    return;
  }
  SqliteStatement rows = db_.prepare(sessions_table().select_sql("ORDER BY session"));
  std::size_t next_frame = 0;
  while (rows.step()) {
    RowReader reader(rows, sessions_table().name());
    const SessionRow row = sessions_table().read(reader);
    const std::string what = "session " + std::to_string(row.session);
    reader.verify(path(), what);
    if (row.session != static_cast<std::int64_t>(sessions_.size()) + 1)
      fail("table sessions has " + what + " where session " + std::to_string(sessions_.size() + 1) +
           " belongs");
    if (row.first_frame != static_cast<std::int64_t>(next_frame))
      fail("table sessions: " + what + " starts at frame " + std::to_string(row.first_frame) +
           ", not right after the previous session (frame " + std::to_string(next_frame) + ")");
    if (row.frames < 1)
      fail("table sessions: " + what + " holds " + std::to_string(row.frames) + " frames");
    next_frame += static_cast<std::size_t>(row.frames);
    sessions_.push_back({static_cast<int>(row.session), static_cast<std::size_t>(row.first_frame),
                         static_cast<std::size_t>(row.frames), row.input, row.started});
  }
  if (next_frame != frames_)
    fail("table sessions covers " + std::to_string(next_frame) + " frames but table frames holds " +
         std::to_string(frames_));
}

void MapStore::begin_session(const std::string& input, const std::string& started,
                             std::optional<std::size_t> first_frame) {
  const std::size_t first = first_frame.value_or(frames_);
  if (first < frames_)
    fail("cannot begin a session at frame " + std::to_string(first) + ": frames 0 to " +
         std::to_string(frames_ - 1) + " are saved");
  if (sessions_.empty() && first != 0)
    fail("the first session begins at frame 0, not " + std::to_string(first));
  if (!sessions_.empty() && first == sessions_.back().first_frame) {
    sessions_.back().input = input;
    sessions_.back().started = started;
    return;
  }
  if (!sessions_.empty() && first < sessions_.back().first_frame)
    fail("cannot begin a session at frame " + std::to_string(first) + ", before session " +
         std::to_string(sessions_.back().number) + " (frame " +
         std::to_string(sessions_.back().first_frame) + ")");
  const int number = sessions_.empty() ? 1 : sessions_.back().number + 1;
  sessions_.push_back({number, first, 0, input, started});
}

void MapStore::check_same_image_size(int width, int height) const {
  if (frames_ == 0) return;
  const SequenceProgress saved = load_progress();
  if (saved.image_width != width || saved.image_height != height)
    fail("made from " + std::to_string(saved.image_width) + "x" +
         std::to_string(saved.image_height) + " images, not " + std::to_string(width) + "x" +
         std::to_string(height) +
         " (the templates and the visual odometry are cut from pixel "
         "positions, so a map extends only with images of its own size)");
}

void MapStore::check_same_run(const SystemConfig& config, const std::string& front_end) const {
  if (front_end != front_end_)
    fail("made with front end '" + front_end_ + "', not '" + front_end + "'");
  const std::vector<ConfigEntry> stored = config_entries(config_), given = config_entries(config);
  // Keys that cannot change the map: topic_root only names ROS topics, index_localise_scan only
  // chooses what localisation compares with, exp_localise only how it places a frame.
  const auto compared = [](const ConfigEntry& e) {
    return e.key != "topic_root" && e.key != "index_localise_scan" && e.key != "exp_localise";
  };
  for (std::size_t i = 0; i < stored.size(); ++i)
    if (compared(stored[i]) && stored[i].value != given[i].value)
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

}  // namespace ratslam::store
