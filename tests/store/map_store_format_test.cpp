// The map store's on-disk format, pinned: a store saved from a hand-made state holds exactly the
// schema of format version 4 (sqlite_master: version 2's tables, then `sessions`, then
// `pose_cell_views` and `sequence_frames`) and exactly the golden rows below, checksums
// included; stores built by hand with the schema text that versions 2 and 3 have always
// written, holding their rows, load back to the hand-made state (version 2 as one session); and
// a first save makes them version 4 without touching their rows. The version-2 checksums were
// recorded from the store code as it was before the table descriptions (8296460), so both
// directions hold between that code and this; the sessions row's and the version-3
// format_version row's were recorded when version 3 was made, the version-4 rows' (run_state
// without its pose-cell views, the pose_cell_views rows, format_version 4) when version 4 was.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "config/ini_config.hpp"
#include "store/map_store.hpp"
#include "store/row_checksum.hpp"
#include "store/store_test_support.hpp"
#include "support/temp_dir.hpp"

namespace ratslam {
namespace {

using store::MapStore;
using store::RowChecksum;
using store::SequenceProgress;
using store::StoredFrame;
using test::TempDir;

// The schema text format version 2 wrote before its tables were described once (SQLite keeps
// each CREATE statement's text in sqlite_master as it was given).
const char* const kVersion2Schema = R"sql(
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

// The table version 3 added, as it writes it.
const char* const kSessionsSchema =
    "CREATE TABLE sessions(session INTEGER PRIMARY KEY, first_frame INTEGER NOT NULL, "
    "frames INTEGER NOT NULL, input TEXT NOT NULL, started TEXT NOT NULL, "
    "checksum INTEGER NOT NULL)";

// The tables version 4 added, as it writes them.
const char* const kVersion4Schema =
    "CREATE TABLE pose_cell_views(id INTEGER PRIMARY KEY, x REAL NOT NULL, y REAL NOT NULL, "
    "th REAL NOT NULL, decay REAL NOT NULL, checksum INTEGER NOT NULL);"
    "CREATE TABLE sequence_frames(frame INTEGER PRIMARY KEY, template_id INTEGER NOT NULL, "
    "descriptor BLOB NOT NULL, checksum INTEGER NOT NULL);";

const std::vector<std::string> kVersion2Tables = {"meta",  "config",  "view_cells", "experiences",
                                                  "links", "objects", "frames",     "run_state"};
const std::vector<std::string> kVersion3Tables = {"meta",        "config",    "view_cells",
                                                  "experiences", "links",     "objects",
                                                  "frames",      "run_state", "sessions"};
const std::vector<std::string> kVersion4Tables = {
    "meta",   "config",    "view_cells", "experiences",     "links",          "objects",
    "frames", "run_state", "sessions",   "pose_cell_views", "sequence_frames"};

// One CREATE statement with its whitespace made canonical: runs of blanks become one space, with
// none just inside parentheses and none before a comma or semicolon.
std::string canonical_sql(const std::string& sql) {
  std::string out;
  bool blank = false;
  for (char c : sql) {
    if (c == ' ' || c == '\n' || c == '\t') {
      blank = true;
      continue;
    }
    if (blank && !out.empty() && out.back() != '(' && c != ')' && c != ',' && c != ';') out += ' ';
    blank = false;
    out += c;
  }
  return out;
}

// The CREATE statements of kVersion2Schema, then kSessionsSchema, then kVersion4Schema's,
// canonical, in order.
std::vector<std::string> version4_statements() {
  std::vector<std::string> statements;
  auto add = [&statements](const std::string& text) {
    std::size_t begin = 0;
    for (std::size_t end; (end = text.find(';', begin)) != std::string::npos; begin = end + 1)
      statements.push_back(canonical_sql(text.substr(begin, end - begin)));
  };
  add(kVersion2Schema);
  statements.push_back(canonical_sql(kSessionsSchema));
  add(kVersion4Schema);
  return statements;
}

struct Blob {
  std::vector<std::uint8_t> bytes;
  bool operator==(const Blob& o) const { return bytes == o.bytes; }
};
using Value = std::variant<std::nullptr_t, std::int64_t, double, std::string, Blob>;
using Row = std::vector<Value>;

std::string describe(const Value& v) {
  if (std::holds_alternative<std::nullptr_t>(v)) return "NULL";
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&v)) {
    char text[40];
    std::snprintf(text, sizeof text, "%.17g (real)", *d);
    return text;
  }
  if (const auto* s = std::get_if<std::string>(&v)) return "'" + *s + "'";
  const Blob& b = std::get<Blob>(v);
  char text[64];
  std::snprintf(text, sizeof text, "blob of %zu bytes, fnv %016llx", b.bytes.size(),
                static_cast<unsigned long long>(store::fnv1a_64(b.bytes.data(), b.bytes.size())));
  return text;
}

std::string describe(const Row& row) {
  std::string s;
  for (const Value& v : row) s += (s.empty() ? "" : " | ") + describe(v);
  return s;
}

Blob doubles(const std::vector<double>& values) {
  Blob b;
  b.bytes.resize(values.size() * sizeof(double));
  if (!values.empty()) std::memcpy(b.bytes.data(), values.data(), b.bytes.size());
  return b;
}

Value i(std::int64_t v) { return v; }

class RawDatabase {
 public:
  RawDatabase(const std::string& path, int flags) {
    if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK)
      throw std::runtime_error("cannot open " + path);
  }
  ~RawDatabase() { sqlite3_close(db_); }
  void exec(const std::string& sql) {
    char* error = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
      const std::string message = error ? error : "?";
      sqlite3_free(error);
      throw std::runtime_error(message + " in " + sql);
    }
  }
  //! Every row of `sql`'s result, each value as SQLite holds it.
  std::vector<Row> rows(const std::string& sql) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string(sqlite3_errmsg(db_)) + " in " + sql);
    std::vector<Row> result;
    while (sqlite3_step(s) == SQLITE_ROW) {
      Row row;
      for (int c = 0; c < sqlite3_column_count(s); ++c) {
        switch (sqlite3_column_type(s, c)) {
          case SQLITE_NULL:
            row.emplace_back(nullptr);
            break;
          case SQLITE_INTEGER:
            row.emplace_back(static_cast<std::int64_t>(sqlite3_column_int64(s, c)));
            break;
          case SQLITE_FLOAT:
            row.emplace_back(sqlite3_column_double(s, c));
            break;
          case SQLITE_TEXT:
            row.emplace_back(std::string(reinterpret_cast<const char*>(sqlite3_column_text(s, c)),
                                         static_cast<std::size_t>(sqlite3_column_bytes(s, c))));
            break;
          default: {
            const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(s, c));
            row.emplace_back(Blob{std::vector<std::uint8_t>(p, p + sqlite3_column_bytes(s, c))});
          }
        }
      }
      result.push_back(std::move(row));
    }
    sqlite3_finalize(s);
    return result;
  }
  //! Inserts `row` into `table`, each value bound with its own SQLite type.
  void insert(const std::string& table, const Row& row) {
    std::string sql = "INSERT INTO " + table + " VALUES(";
    for (std::size_t c = 0; c < row.size(); ++c) sql += c ? ", ?" : "?";
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, (sql + ")").c_str(), -1, &s, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string(sqlite3_errmsg(db_)) + " in " + sql);
    for (std::size_t c = 0; c < row.size(); ++c) {
      const int n = static_cast<int>(c) + 1;
      const Value& v = row[c];
      if (const auto* x = std::get_if<std::int64_t>(&v))
        sqlite3_bind_int64(s, n, *x);
      else if (const auto* d = std::get_if<double>(&v))
        sqlite3_bind_double(s, n, *d);
      else if (const auto* t = std::get_if<std::string>(&v))
        sqlite3_bind_text(s, n, t->c_str(), static_cast<int>(t->size()), SQLITE_TRANSIENT);
      else if (const auto* b = std::get_if<Blob>(&v))
        sqlite3_bind_blob64(s, n, b->bytes.empty() ? "" : static_cast<const void*>(b->bytes.data()),
                            b->bytes.size(), SQLITE_TRANSIENT);
      else
        sqlite3_bind_null(s, n);
    }
    const int code = sqlite3_step(s);
    sqlite3_finalize(s);
    if (code != SQLITE_DONE) throw std::runtime_error("cannot insert into " + table);
  }

 private:
  sqlite3* db_ = nullptr;
};

// ---- the hand-made run: 2 view cells, 2 experiences, 1 link, 1 object, 3 frames ----

SystemConfig small_config() {
  SystemConfig c;
  c.view.template_x_size = 4;
  c.view.template_y_size = 2;
  c.view.vt_shift_match = 1;  // template_x_size must exceed twice it
  c.view.vt_step_match = 1;
  c.pose_cells.pc_dim_xy = 7;
  c.pose_cells.pc_dim_th = 7;
  return c;
}

std::vector<double> activity() {
  std::vector<double> a(7 * 7 * 7, 0.0);
  a[0] = 0.5;
  a[100] = 0.25;
  return a;
}

SystemState hand_state() {
  SystemState s;
  s.frames = 3;
  s.time = 3.0;
  s.view_cells.kind = "templates";
  // 8-bit pixels whose means, 255/2040 and 510/2040, are exact doubles.
  s.view_cells.records = {{0, 255, 0, 0, 0, 0, 0, 0}, {255, 255, 0, 0, 0, 0, 0, 0}};
  s.pose_cells.activity = activity();
  s.pose_cells.views = {{1.0, 2.0, 3.0, 0.5}, {4.0, 5.0, 6.0, 0.25}};
  s.pose_cells.current_view = 1;
  s.pose_cells.view_delta_th_cells = -1.5;
  s.pose_cells.best = {3.5, 2.25, 6.0};
  s.selector.experiences = {{{1.0, 2.0, 3.0}, 0}, {{4.0, 5.0, 6.0}, 1}};
  s.selector.current = 1;
  s.selector.previous_view = 1;
  s.map.experiences = {{0, 0.0, 0.0, 0.0, 0, 0.0}, {1, 1.5, -2.25, 0.75, 1, 2.5}};
  s.map.links = {{0, 1, 2.5, -0.5, 0.75, 2.5}};
  s.map.objects = {{1, "person", 0.875, 2, 0.125, true, 3.5, 0.5}};
  s.map.current = 1;
  s.map.accum_dx = 0.25;
  s.map.accum_dy = -0.125;
  s.map.accum_dt = 0.5;
  s.map.facing = 0.75;
  s.map.time = 3.0;
  return s;
}

std::vector<StoredFrame> hand_frames() {
  std::vector<StoredFrame> frames(3);
  const double inf = std::numeric_limits<double>::infinity();
  const int view_ids[] = {0, 1, 1};
  const bool view_new[] = {true, true, false};
  const double view_error[] = {inf, 0.375, 0.0625}, view_rad[] = {0.0, 0.0, -0.25};
  const ExperienceAction actions[] = {{ExperienceActionType::kCreateNode, -1, 0, 0.0},
                                      {ExperienceActionType::kCreateNode, 0, 1, 0.0},
                                      {ExperienceActionType::kNone, 1, 1, 0.5}};
  for (std::size_t f = 0; f < 3; ++f) {
    const double t = static_cast<double>(f) + 1.0;
    frames[f].name = "f" + std::to_string(f) + ".png";
    FrameResult& r = frames[f].result;
    r.frame = f;
    r.time = t;
    r.view.id = view_ids[f];
    r.view.is_new = view_new[f];
    r.view.error = view_error[f];
    r.view.relative_rad = view_rad[f];
    r.action = actions[f];
    r.experience_id = f == 0 ? 0 : 1;
    r.pose_cells = {t, 2.0 * t, 0.5 * t};
    r.map_x = 0.25 * t;
    r.map_y = -0.5 * t;
    r.map_th = 0.125 * t;
  }
  return frames;
}

SequenceProgress hand_progress() {
  SequenceProgress p;
  p.image_width = 64;
  p.image_height = 32;
  p.segment = 1;
  p.visual_odometry = true;
  p.odometry.width = 64;
  p.odometry.height = 32;
  p.odometry.previous_trans = {0.5, 1.5};
  p.odometry.previous_rot = {2.5};
  return p;
}

// The hand-made run's one session.
const char* const kHandInput = "images hand/images";
const char* const kHandStarted = "2026-12-17T14:19:20Z";
// Recorded when version 3 was made (RowChecksum over the table name and the row's values).
constexpr std::int64_t kFormatVersion3Checksum = -3871867733196811581;
constexpr std::int64_t kHandSessionChecksum = -2592431642398245244;
// Recorded when version 4 was made.
constexpr std::int64_t kFormatVersion4Checksum = -3871862235638670526;
constexpr std::int64_t kVersion4RunStateChecksum = -4642765421482369919;
constexpr std::int64_t kPoseCellView0Checksum = -8344239024919286991;
constexpr std::int64_t kPoseCellView1Checksum = 2649687963133952415;

// The rows the hand-made run gives, in table order, each ending in its checksum as recorded from
// the store code before the table descriptions. meta's config row and the config table depend on
// every configuration key; they are checked against io/ini_config instead (golden_config_rows).
// Version 3 differs in meta's format_version row and the sessions table (one session); version
// 4 in format_version again, run_state (its pose_cell_views blob empty) and the pose_cell_views
// rows (sequence_frames stays empty: the raw front end keeps no frames).
std::map<std::string, std::vector<Row>> golden_rows(int version) {
  const double inf = std::numeric_limits<double>::infinity();
  const Blob empty;
  std::map<std::string, std::vector<Row>> g;
  g["meta"] = {
      {std::string("byte_order"), std::string("little"), i(5846134909909436038)},
      version == 2 ? Row{std::string("format_version"), std::string("2"), i(-3871868832708439792)}
      : version == 3
          ? Row{std::string("format_version"), std::string("3"), i(kFormatVersion3Checksum)}
          : Row{std::string("format_version"), std::string("4"), i(kFormatVersion4Checksum)},
      {std::string("front_end"), std::string("raw"), i(-8108369598116750726)},
      {std::string("front_end_settings"), std::string(""), i(7968649458299969614)},
      {std::string("program"), std::string("ratslam 0.1.0"), i(5598374284255292872)},
      {std::string("view_cell_kind"), std::string("templates"), i(-5464468661974231072)},
  };
  g["view_cells"] = {
      {i(0), Blob{{0, 255, 0, 0, 0, 0, 0, 0}}, 0.125, empty, i(-5131059511190343954)},
      {i(1), Blob{{255, 255, 0, 0, 0, 0, 0, 0}}, 0.25, empty, i(-3939092199243586082)},
  };
  g["experiences"] = {
      {i(0), 0.0, 0.0, 0.0, i(0), 0.0, 1.0, 2.0, 3.0, i(-5803604059199925015)},
      {i(1), 1.5, -2.25, 0.75, i(1), 2.5, 4.0, 5.0, 6.0, i(4099523759350758146)},
  };
  g["links"] = {{i(0), i(0), i(1), 2.5, -0.5, 0.75, 2.5, i(-10866634911734346)}};
  g["objects"] = {{i(0), i(1), std::string("person"), 0.875, i(2), 0.125, i(1), 3.5, 0.5,
                   i(-4270371519556404472)}};
  g["frames"] = {
      {i(0), std::string("f0.png"), 1.0, i(0), i(1), inf, 0.0, i(1), i(-1), i(0), 0.0, i(0), 1.0,
       2.0, 0.5, 0.25, -0.5, 0.125, i(525970719471964816)},
      {i(1), std::string("f1.png"), 2.0, i(1), i(1), 0.375, 0.0, i(1), i(0), i(1), 0.0, i(1), 2.0,
       4.0, 1.0, 0.5, -1.0, 0.25, i(-314428056769944059)},
      {i(2), std::string("f2.png"), 3.0, i(1), i(0), 0.0625, -0.25, i(0), i(1), i(1), 0.5, i(1),
       3.0, 6.0, 1.5, 0.75, -1.5, 0.375, i(-8280313858680745264)},
  };
  g["run_state"] = {{i(1),
                     i(3),
                     3.0,
                     doubles(activity()),
                     version < 4 ? doubles({1.0, 2.0, 3.0, 0.5, 4.0, 5.0, 6.0, 0.25}) : empty,
                     i(1),
                     -1.5,
                     3.5,
                     2.25,
                     6.0,
                     i(1),
                     i(1),
                     i(1),
                     0.25,
                     -0.125,
                     0.5,
                     0.75,
                     3.0,
                     i(64),
                     i(32),
                     i(1),
                     i(1),
                     i(64),
                     i(32),
                     doubles({0.5, 1.5}),
                     doubles({2.5}),
                     empty,
                     version < 4 ? i(3621142445411393432) : i(kVersion4RunStateChecksum)}};
  if (version >= 3)
    g["sessions"] = {{i(1), i(0), i(3), std::string(kHandInput), std::string(kHandStarted),
                      i(kHandSessionChecksum)}};
  if (version >= 4) {
    g["pose_cell_views"] = {{i(0), 1.0, 2.0, 3.0, 0.5, i(kPoseCellView0Checksum)},
                            {i(1), 4.0, 5.0, 6.0, 0.25, i(kPoseCellView1Checksum)}};
    g["sequence_frames"] = {};
  }
  return g;
}

// meta's config row and the config table: the configuration as io/ini_config writes it, each
// row's checksum over the table name and its values.
void add_config_rows(const SystemConfig& config, std::map<std::string, std::vector<Row>>& g) {
  const std::string ini = format_ini_config(config);
  g["meta"].push_back({std::string("config"), ini,
                       RowChecksum("meta").add(std::string("config")).add(ini).value()});
  for (const ConfigEntry& e : config_entries(config))
    g["config"].push_back({e.section, e.key, e.value,
                           RowChecksum("config").add(e.section).add(e.key).add(e.value).value()});
}

// Every table of the store at `path`, rows in key order.
std::map<std::string, std::vector<Row>> stored_rows(const std::string& path,
                                                    const std::vector<std::string>& tables) {
  RawDatabase db(path, SQLITE_OPEN_READONLY);
  std::map<std::string, std::vector<Row>> rows;
  for (const std::string& t : tables) {
    const std::string order = t == "meta"                               ? "key"
                              : t == "config"                           ? "section, key"
                              : t == "frames" || t == "sequence_frames" ? "frame"
                              : t == "sessions"                         ? "session"
                                                                        : "id";
    rows[t] = db.rows("SELECT * FROM " + t + " ORDER BY " + order);
  }
  return rows;
}

void expect_same_rows(const std::map<std::string, std::vector<Row>>& stored,
                      const std::map<std::string, std::vector<Row>>& golden,
                      const std::vector<std::string>& tables) {
  for (const std::string& table : tables) {
    SCOPED_TRACE("table " + table);
    const std::vector<Row>& s = stored.at(table);
    const std::vector<Row>& g = golden.at(table);
    ASSERT_EQ(s.size(), g.size());
    for (std::size_t r = 0; r < s.size(); ++r)
      EXPECT_TRUE(s[r] == g[r]) << "row " << r << "\n  stored: " << describe(s[r])
                                << "\n  golden: " << describe(g[r]);
  }
}

// golden_rows with the configuration's rows, each table in key order (as stored_rows reads).
std::map<std::string, std::vector<Row>> golden_with_config(const SystemConfig& config,
                                                           int version) {
  std::map<std::string, std::vector<Row>> g = golden_rows(version);
  add_config_rows(config, g);
  auto text = [](const Value& v) { return std::get<std::string>(v); };
  std::sort(g["meta"].begin(), g["meta"].end(),
            [&](const Row& a, const Row& b) { return text(a[0]) < text(b[0]); });
  std::sort(g["config"].begin(), g["config"].end(), [&](const Row& a, const Row& b) {
    return std::make_pair(text(a[0]), text(a[1])) < std::make_pair(text(b[0]), text(b[1]));
  });
  return g;
}

TEST(MapStoreFormat, ANewStoreHasTheVersion4SchemaAndTheGoldenRows) {
  TempDir dir("ratslam_store_format");
  const std::string path = dir.str("run.db");
  const SystemConfig config = small_config();
  {
    MapStore store = MapStore::create(path, config, "raw");
    store.begin_session(kHandInput, kHandStarted);
    RatSlamSystem system(config);
    system.restore(hand_state());
    store.save(system, hand_frames(), hand_progress());
  }
  RawDatabase db(path, SQLITE_OPEN_READONLY);
  EXPECT_TRUE(db.rows("PRAGMA application_id") == std::vector<Row>{{i(0x52534D53)}});
  EXPECT_TRUE(db.rows("PRAGMA user_version") == std::vector<Row>{{i(4)}});
  const std::vector<Row> master =
      db.rows("SELECT type, name, tbl_name, sql FROM sqlite_master ORDER BY rowid");
  const std::vector<std::string> expected = version4_statements();
  ASSERT_EQ(master.size(), expected.size());
  for (std::size_t t = 0; t < expected.size(); ++t) {
    SCOPED_TRACE(kVersion4Tables[t]);
    EXPECT_EQ(std::get<std::string>(master[t][0]), "table");
    EXPECT_EQ(std::get<std::string>(master[t][1]), kVersion4Tables[t]);
    EXPECT_EQ(canonical_sql(std::get<std::string>(master[t][3])), expected[t]);
  }
  expect_same_rows(stored_rows(path, kVersion4Tables), golden_with_config(config, 4),
                   kVersion4Tables);
  // The recorded checksums are the ones RowChecksum gives (so they were not recorded wrongly).
  EXPECT_EQ(kFormatVersion3Checksum,
            RowChecksum("meta").add(std::string("format_version")).add(std::string("3")).value());
  EXPECT_EQ(kFormatVersion4Checksum,
            RowChecksum("meta").add(std::string("format_version")).add(std::string("4")).value());
  EXPECT_EQ(kPoseCellView1Checksum, RowChecksum("pose_cell_views")
                                        .add(std::int64_t{1})
                                        .add(4.0)
                                        .add(5.0)
                                        .add(6.0)
                                        .add(0.25)
                                        .value());
  EXPECT_EQ(kHandSessionChecksum, RowChecksum("sessions")
                                      .add(std::int64_t{1})
                                      .add(std::int64_t{0})
                                      .add(std::int64_t{3})
                                      .add(std::string(kHandInput))
                                      .add(std::string(kHandStarted))
                                      .value());
}

// A version-2 store made by hand: the old schema text and the old rows.
void write_version2_store(const std::string& path, const SystemConfig& config) {
  RawDatabase db(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  db.exec(kVersion2Schema);
  db.exec("PRAGMA application_id = 1381190995; PRAGMA user_version = 2");
  for (const auto& [table, rows] : golden_with_config(config, 2))
    for (const Row& row : rows) db.insert(table, row);
}

// A version-3 store made by hand: version 3's schema text and rows (the pose-cell views in
// run_state's blob).
void write_version3_store(const std::string& path, const SystemConfig& config) {
  RawDatabase db(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  db.exec(kVersion2Schema);
  db.exec(kSessionsSchema);
  db.exec("PRAGMA application_id = 1381190995; PRAGMA user_version = 3");
  for (const auto& [table, rows] : golden_with_config(config, 3))
    for (const Row& row : rows) db.insert(table, row);
}

TEST(MapStoreFormat, AVersion3StoreLoadsAndBecomesVersion4WithItsFirstSave) {
  TempDir dir("ratslam_store_format");
  const std::string path = dir.str("run.db");
  const SystemConfig config = small_config();
  write_version3_store(path, config);
  expect_same_rows(stored_rows(path, kVersion3Tables), golden_with_config(config, 3),
                   kVersion3Tables);
  {
    const MapStore store = MapStore::open(path, false);
    EXPECT_EQ(store.format_version(), 3);
    ASSERT_EQ(store.sessions().size(), 1u);
    EXPECT_EQ(store.sessions()[0].input, kHandInput);
    const std::optional<SystemState> state = store.load_state();
    ASSERT_TRUE(state.has_value());
    test::expect_same_states(*state, hand_state());
  }
  {
    // Saved again with the same state and no new frame: version 4, the views become rows.
    MapStore store = MapStore::open(path, true);
    RatSlamSystem system(config);
    store.restore(system);
    store.save(system, {}, hand_progress());
  }
  RawDatabase db(path, SQLITE_OPEN_READONLY);
  EXPECT_TRUE(db.rows("PRAGMA user_version") == std::vector<Row>{{i(4)}});
  expect_same_rows(stored_rows(path, kVersion4Tables), golden_with_config(config, 4),
                   kVersion4Tables);
  const MapStore store = MapStore::open(path, false);
  EXPECT_EQ(store.format_version(), 4);
  test::expect_same_states(*store.load_state(), hand_state());
}

TEST(MapStoreFormat, AStoreWithTheVersion2SchemaTextAndGoldenRowsLoads) {
  TempDir dir("ratslam_store_format");
  const std::string path = dir.str("run.db");
  const SystemConfig config = small_config();
  write_version2_store(path, config);
  const MapStore store = MapStore::open(path, false);
  EXPECT_EQ(store.format_version(), 2);
  EXPECT_EQ(store.front_end(), "raw");
  EXPECT_EQ(store.frames(), 3u);
  // Before sessions were recorded a store held one run: one session, its input and start unknown.
  ASSERT_EQ(store.sessions().size(), 1u);
  EXPECT_EQ(store.sessions()[0].number, 1);
  EXPECT_EQ(store.sessions()[0].first_frame, 0u);
  EXPECT_EQ(store.sessions()[0].frames, 3u);
  EXPECT_EQ(store.sessions()[0].input, "");
  EXPECT_EQ(store.sessions()[0].started, "");
  const std::optional<SystemState> state = store.load_state();
  ASSERT_TRUE(state.has_value());
  test::expect_same_states(*state, hand_state());
  const std::vector<StoredFrame> frames = store.load_frames(), expected = hand_frames();
  ASSERT_EQ(frames.size(), expected.size());
  for (std::size_t f = 0; f < frames.size(); ++f) {
    EXPECT_EQ(frames[f].name, expected[f].name);
    test::expect_same_frames(frames[f].result, expected[f].result);
    EXPECT_EQ(frames[f].result.action.relative_rad, expected[f].result.action.relative_rad);
    EXPECT_EQ(frames[f].session, 1);
  }
  const SequenceProgress p = store.load_progress(), q = hand_progress();
  EXPECT_EQ(p.image_width, q.image_width);
  EXPECT_EQ(p.image_height, q.image_height);
  EXPECT_EQ(p.segment, q.segment);
  EXPECT_EQ(p.visual_odometry, q.visual_odometry);
  EXPECT_EQ(p.odometry.width, q.odometry.width);
  EXPECT_EQ(p.odometry.height, q.odometry.height);
  EXPECT_EQ(p.odometry.previous_trans, q.odometry.previous_trans);
  EXPECT_EQ(p.odometry.previous_rot, q.odometry.previous_rot);
  // The restored system is the hand-made one.
  RatSlamSystem system(config);
  store.restore(system);
  test::expect_same_states(system.state(), hand_state());
}

TEST(MapStoreFormat, AVersion2StoreBecomesVersion4WithItsFirstSaveKeepingItsRows) {
  TempDir dir("ratslam_store_format");
  const std::string path = dir.str("run.db");
  const SystemConfig config = small_config();
  write_version2_store(path, config);
  {
    // Opened for writing but not saved into: still version 2, byte for byte.
    std::ifstream before_file(path, std::ios::binary);
    const std::string before((std::istreambuf_iterator<char>(before_file)), {});
    { MapStore untouched = MapStore::open(path, true); }
    std::ifstream after_file(path, std::ios::binary);
    EXPECT_EQ(std::string((std::istreambuf_iterator<char>(after_file)), {}), before);
  }
  {
    // A second session of one frame (frame 3), as `run --extend` saves it.
    MapStore store = MapStore::open(path, true);
    store.begin_session("images second/images", "2026-12-18T09:00:00Z");
    SystemState state = hand_state();
    state.frames = 4;
    state.time = 4.0;
    RatSlamSystem system(config);
    system.restore(state);
    StoredFrame frame = hand_frames()[2];
    frame.result.frame = 3;
    frame.name = "g0.png";
    store.save(system, {frame}, hand_progress());
  }
  RawDatabase db(path, SQLITE_OPEN_READONLY);
  EXPECT_TRUE(db.rows("PRAGMA user_version") == std::vector<Row>{{i(4)}});
  std::map<std::string, std::vector<Row>> stored = stored_rows(path, kVersion4Tables);
  const std::map<std::string, std::vector<Row>> v2 = golden_with_config(config, 2),
                                                v3 = golden_with_config(config, 3),
                                                v4 = golden_with_config(config, 4);
  // meta as version 4 writes it; the old config, view cells and frames rows as they were; the
  // pose-cell views as rows.
  expect_same_rows(stored, v4,
                   {"meta", "config", "view_cells", "experiences", "links", "objects",
                    "pose_cell_views", "sequence_frames"});
  ASSERT_EQ(stored["frames"].size(), 4u);
  stored["frames"].pop_back();
  expect_same_rows(stored, v2, {"frames"});
  const std::vector<Row> sessions = {
      v3.at("sessions")[0],
      {i(2), i(3), i(1), std::string("images second/images"), std::string("2026-12-18T09:00:00Z"),
       RowChecksum("sessions")
           .add(std::int64_t{2})
           .add(std::int64_t{3})
           .add(std::int64_t{1})
           .add(std::string("images second/images"))
           .add(std::string("2026-12-18T09:00:00Z"))
           .value()}};
  // The old session's input and start stay unknown ("").
  Row old_session = {i(1),
                     i(0),
                     i(3),
                     std::string(""),
                     std::string(""),
                     RowChecksum("sessions")
                         .add(std::int64_t{1})
                         .add(std::int64_t{0})
                         .add(std::int64_t{3})
                         .add(std::string(""))
                         .add(std::string(""))
                         .value()};
  ASSERT_EQ(stored["sessions"].size(), 2u);
  EXPECT_TRUE(stored["sessions"][0] == old_session) << describe(stored["sessions"][0]);
  EXPECT_TRUE(stored["sessions"][1] == sessions[1]) << describe(stored["sessions"][1]);
  const MapStore store = MapStore::open(path, false);
  EXPECT_EQ(store.format_version(), 4);
  ASSERT_EQ(store.sessions().size(), 2u);
  EXPECT_EQ(store.sessions()[1].first_frame, 3u);
  const std::vector<StoredFrame> frames = store.load_frames();
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames[2].session, 1);
  EXPECT_EQ(frames[3].session, 2);
}

}  // namespace
}  // namespace ratslam
