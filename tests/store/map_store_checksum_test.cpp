// The map store's row checksums: FNV-1a itself against the specification's test vectors, the
// row framing, and a store with one byte changed in a template blob, an experience, a frame,
// the run state or the stored configuration: each is refused naming the table and row, while
// the unmodified store loads. Bytes are changed with SQLite's C API, as damage inside a value
// (which SQLite's own integrity check cannot see) would change them.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>

#include "pipeline/sequence_runner.hpp"
#include "store/map_store.hpp"
#include "store/row_checksum.hpp"
#include "store/store_test_support.hpp"
#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"

namespace ratslam {
namespace {

using store::MapStore;
using store::MapStoreError;
using store::RowChecksum;
using test::TempDir;

TEST(Fnv1a64, MatchesTheSpecificationsTestVectors) {
  EXPECT_EQ(store::fnv1a_64("", 0), 0xcbf29ce484222325ULL);
  EXPECT_EQ(store::fnv1a_64("a", 1), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(store::fnv1a_64("foobar", 6), 0x85944171f73967e8ULL);
  // Continuing a hash is hashing the concatenation.
  EXPECT_EQ(store::fnv1a_64("bar", 3, store::fnv1a_64("foo", 3)), store::fnv1a_64("foobar", 6));
}

TEST(RowChecksum, FramesEveryValueSoDifferentRowsDiffer) {
  auto row = [](const char* table) { return RowChecksum(table); };
  // Boundaries between values count, as do the kind of a value and the table.
  EXPECT_NE(row("t").add(std::string("ab")).add(std::string("c")).value(),
            row("t").add(std::string("a")).add(std::string("bc")).value());
  EXPECT_NE(row("t").add(std::int64_t{1}).value(), row("t").add(1.0).value());
  EXPECT_NE(row("t").add(std::string("x")).value(),
            row("t").add_blob(reinterpret_cast<const std::uint8_t*>("x"), 1).value());
  EXPECT_NE(row("experiences").add(std::int64_t{4}).value(),
            row("links").add(std::int64_t{4}).value());
  EXPECT_NE(row("t").add(std::int64_t{4}).value(), row("t").add(std::int64_t{5}).value());
  // Hashed as SQLite gives the values back: NaN is stored as NULL, -0.0 as the integer 0.
  EXPECT_EQ(row("t").add(std::numeric_limits<double>::quiet_NaN()).value(),
            row("t").add_null().value());
  EXPECT_EQ(row("t").add(-0.0).value(), row("t").add(0.0).value());
  // One value's hash, by hand: FNV-1a over the framed bytes.
  std::string framed;
  auto put_u64 = [&](std::uint64_t v) {
    for (int i = 0; i < 8; ++i) framed += static_cast<char>(v >> (8 * i));
  };
  framed += '\x03';  // text tag: the table name
  put_u64(1);
  framed += 't';
  framed += '\x01';  // integer tag
  put_u64(static_cast<std::uint64_t>(std::int64_t{-2}));
  const std::uint64_t expected = store::fnv1a_64(framed.data(), framed.size());
  std::int64_t expected_signed = 0;
  std::memcpy(&expected_signed, &expected, sizeof expected);
  EXPECT_EQ(row("t").add(std::int64_t{-2}).value(), expected_signed);
}

// A finished 80-frame run's store; each test damages its own copy.
class StoreChecksums : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("ratslam_checksums");
    const DemoRoute route = generate_demo_route(test::small_route_params(), dir_->str("route"));
    SequenceInput input;
    input.image_folders = {route.image_dir};
    input.odometry_csv = route.odometry_csv;
    RunOptions o;
    o.out_dir = dir_->str("out");
    o.progress = false;
    o.plots = false;
    o.map_store = dir_->str("mapped.db");
    o.map_save_interval = 9;
    run_sequence(preset_config("demo"), input, o);
  }
  static void TearDownTestSuite() { delete dir_; }

  //! A fresh copy of the store, opened with SQLite's C API for writing.
  std::string copy(const std::string& name) {
    const std::string path = tmp_.str(name);
    std::filesystem::copy_file(dir_->str("mapped.db"), path);
    return path;
  }
  static void check(int rc, sqlite3* db) { ASSERT_EQ(rc, SQLITE_OK) << sqlite3_errmsg(db); }

  //! Flips one bit of byte `offset` of blob column `column` in row `rowid` of `table`.
  static void flip_blob_byte(const std::string& path, const char* table, const char* column,
                             std::int64_t rowid, int offset) {
    sqlite3* db = nullptr;
    check(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr), db);
    sqlite3_blob* blob = nullptr;
    check(sqlite3_blob_open(db, "main", table, column, rowid, 1, &blob), db);
    unsigned char byte = 0;
    check(sqlite3_blob_read(blob, &byte, 1, offset), db);
    byte ^= 0x10;
    check(sqlite3_blob_write(blob, &byte, 1, offset), db);
    check(sqlite3_blob_close(blob), db);
    sqlite3_close(db);
  }

  //! Flips one bit of the lowest byte of REAL column `column` in row `id` of `table`.
  static void flip_real_byte(const std::string& path, const std::string& table,
                             const std::string& column, const std::string& key, std::int64_t id) {
    sqlite3* db = nullptr;
    check(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr), db);
    sqlite3_stmt* read = nullptr;
    const std::string where = " WHERE " + key + " = " + std::to_string(id);
    check(sqlite3_prepare_v2(db, ("SELECT " + column + " FROM " + table + where).c_str(), -1, &read,
                             nullptr),
          db);
    ASSERT_EQ(sqlite3_step(read), SQLITE_ROW);
    double value = sqlite3_column_double(read, 0);
    sqlite3_finalize(read);
    unsigned char bytes[sizeof value];
    std::memcpy(bytes, &value, sizeof value);
    bytes[1] ^= 0x01;  // a tiny change in the mantissa: a plausible, wrong number
    std::memcpy(&value, bytes, sizeof value);
    sqlite3_stmt* write = nullptr;
    check(sqlite3_prepare_v2(db, ("UPDATE " + table + " SET " + column + " = ?" + where).c_str(),
                             -1, &write, nullptr),
          db);
    sqlite3_bind_double(write, 1, value);
    ASSERT_EQ(sqlite3_step(write), SQLITE_DONE) << sqlite3_errmsg(db);
    sqlite3_finalize(write);
    sqlite3_close(db);
  }

  //! Opens and loads everything, as `ratslam run --resume` does.
  static void load_all(const std::string& path) {
    const MapStore store = MapStore::open(path, false);
    RatSlamSystem system(store.config());
    store.restore(system);
    store.load_frames();
    store.load_progress();
  }

  static TempDir* dir_;
  TempDir tmp_{"ratslam_checksums_case"};
};
TempDir* StoreChecksums::dir_ = nullptr;

TEST_F(StoreChecksums, AnUnmodifiedStoreLoads) {
  const std::string path = copy("intact.db");
  EXPECT_NO_THROW(load_all(path));
  const MapStore store = MapStore::open(path, false);
  EXPECT_EQ(store.load_frames().size(), 80u);
  EXPECT_GT(store.load_state()->view_cells.records.size(), 12u);
}

TEST_F(StoreChecksums, AByteFlippedInATemplateIsNamed) {
  const std::string path = copy("template.db");
  flip_blob_byte(path, "view_cells", "data", 12, 37);
  EXPECT_ERROR_MENTIONING(MapStoreError, load_all(path),
                          {path, "table view_cells, row 12", "checksum mismatch"});
}

TEST_F(StoreChecksums, AByteFlippedInAnExperienceIsNamed) {
  const std::string path = copy("experience.db");
  flip_real_byte(path, "experiences", "x", "id", 5);
  EXPECT_ERROR_MENTIONING(MapStoreError, load_all(path),
                          {path, "table experiences, row 5", "checksum mismatch"});
}

TEST_F(StoreChecksums, AByteFlippedInAFrameIsNamed) {
  const std::string path = copy("frame.db");
  flip_real_byte(path, "frames", "map_x", "frame", 40);
  const MapStore store = MapStore::open(path, false);
  EXPECT_ERROR_MENTIONING(MapStoreError, store.load_frames(),
                          {path, "table frames, row 40", "checksum mismatch"});
}

TEST_F(StoreChecksums, AByteFlippedInThePoseCellsIsNamed) {
  const std::string path = copy("pose_cells.db");
  flip_blob_byte(path, "run_state", "pose_cells", 1, 1000);
  EXPECT_ERROR_MENTIONING(MapStoreError, load_all(path),
                          {path, "table run_state, row 1", "checksum mismatch"});
}

TEST_F(StoreChecksums, AChangedConfigurationIsNamedOnOpen) {
  const std::string path = copy("config.db");
  {
    SqliteDatabase db(path, SqliteDatabase::Mode::kReadWrite);
    SqliteStatement read = db.prepare("SELECT value FROM meta WHERE key = 'config'");
    ASSERT_TRUE(read.step());
    std::string config = read.column_text(0);
    // One digit of a number changed: still a valid configuration, a different map.
    const std::size_t digit = config.find_first_of("123456789");
    ASSERT_NE(digit, std::string::npos);
    config[digit] = config[digit] == '9' ? '8' : static_cast<char>(config[digit] + 1);
    SqliteStatement write = db.prepare("UPDATE meta SET value = ? WHERE key = 'config'");
    write.bind(1, config).run();
  }
  EXPECT_ERROR_MENTIONING(MapStoreError, MapStore::open(path, false),
                          {path, "table meta, key 'config'", "checksum mismatch"});
}

TEST_F(StoreChecksums, ARowCopiedOverAnotherIsNamed) {
  // Row 4's values and checksum under id 5: every value is one a save wrote, but the key is not.
  const std::string path = copy("copied.db");
  {
    SqliteDatabase db(path, SqliteDatabase::Mode::kReadWrite);
    db.exec(
        "UPDATE experiences SET (x, y, th, view_id, time, pc_x, pc_y, pc_th, checksum) = "
        "(SELECT x, y, th, view_id, time, pc_x, pc_y, pc_th, checksum FROM experiences "
        "WHERE id = 4) WHERE id = 5");
  }
  EXPECT_ERROR_MENTIONING(MapStoreError, load_all(path),
                          {path, "table experiences, row 5", "checksum mismatch"});
}

TEST_F(StoreChecksums, AVersionOneStoreIsRefusedNamingItsVersion) {
  const std::string path = copy("v1.db");
  {
    SqliteDatabase db(path, SqliteDatabase::Mode::kReadWrite);
    db.exec("PRAGMA user_version = 1");
  }
  EXPECT_ERROR_MENTIONING(MapStoreError, MapStore::open(path, true),
                          {path, "format version 1", "older", "version 2", "checksums"});
}

}  // namespace
}  // namespace ratslam
