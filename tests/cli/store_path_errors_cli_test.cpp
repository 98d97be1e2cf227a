// Path errors of `ratslam run --map`, `ratslam localise` and `ratslam report` as a user sees
// them: exit status 1, one line naming the path and what is wrong, and nothing left behind (no
// temporary store, no `.partial` file, no `-shm`/`-wal` files beside a store that is only read).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "io/sqlite_database.hpp"
#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"
#include "support/text_file.hpp"
#include "synth/demo_route.hpp"

namespace fs = std::filesystem;
using ratslam::test::error_lines;
using ratslam::test::read_text;
using ratslam::test::run_cli;
using ratslam::test::TempDir;

namespace {

using Lines = std::vector<std::string>;

// The names in a folder (not recursive).
std::set<std::string> names_in(const fs::path& folder) {
  std::set<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder))
    names.insert(entry.path().filename().string());
  return names;
}

class StorePathErrorsCli : public testing::Test {
 protected:
  void SetUp() override {
    ratslam::DemoRouteParams p;
    p.laps = 1;
    p.frames_per_lap = 40;
    p.image_width = 160;
    p.image_height = 60;
    route_ = ratslam::generate_demo_route(p, dir_.str("route"));
    fs::create_directories(stores_);
  }
  std::string run_args(const std::string& out, const std::string& map) const {
    return "run --preset demo --images " + route_.image_dir + " --odometry " + route_.odometry_csv +
           " --out " + dir_.str(out) + " --no-progress --no-plots --backend cpu --map " + map;
  }
  std::string localise_args(const std::string& out, const std::string& map) const {
    return "localise --map " + map + " --images " + route_.image_dir + " --odometry " +
           route_.odometry_csv + " --out " + dir_.str(out) + " --no-progress --backend cpu";
  }
  // A finished 40-frame store, alone in its folder.
  std::string make_store() const {
    const std::string store = (stores_ / "map.db").string();
    const auto r = run_cli(run_args("mapped", store), dir_);
    EXPECT_EQ(r.status, 0) << r.err;
    return store;
  }

  TempDir dir_{"ratslam_store_paths"};
  fs::path stores_ = dir_.path() / "stores";
  ratslam::DemoRoute route_;
};

TEST_F(StorePathErrorsCli, MapNamingAFolderSaysItIsAFolder) {
  const std::string folder = (stores_ / "a_folder").string();
  fs::create_directories(folder);
  for (const std::string extra : {"", " --resume"}) {
    const auto r = run_cli(run_args("out", folder) + extra, dir_);
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(error_lines(r.err),
              Lines{"ratslam: error: " + folder + ": is a folder, not a map store file"})
        << extra;
    EXPECT_TRUE(fs::is_empty(folder));
    EXPECT_EQ(names_in(stores_), std::set<std::string>{"a_folder"});
  }
}

TEST_F(StorePathErrorsCli, MapInAMissingFolderNamesTheFolder) {
  const std::string missing = (stores_ / "nodir").string();
  const std::string store = missing + "/x.db";
  const auto r = run_cli(run_args("out", store), dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(error_lines(r.err),
            Lines{"ratslam: error: " + store + ": the folder " + missing + " does not exist"});
  EXPECT_TRUE(fs::is_empty(stores_));  // no temporary store, no folder made

  // A file where the folder should be.
  const std::string file = (stores_ / "plain").string();
  std::ofstream(file) << "x";
  const auto f = run_cli(run_args("out", file + "/x.db"), dir_);
  EXPECT_EQ(f.status, 1);
  EXPECT_EQ(error_lines(f.err),
            Lines{"ratslam: error: " + file + "/x.db: " + file + " is not a folder"});
  EXPECT_EQ(names_in(stores_), std::set<std::string>{"plain"});
}

TEST_F(StorePathErrorsCli, ReportOutNamingAFolderSaysItIsAFolder) {
  const std::string eval = dir_.str("eval");
  fs::create_directories(eval);
  const std::string folder = dir_.str("report_here");
  fs::create_directories(folder);
  const auto r = run_cli("report --eval " + eval + " --out " + folder, dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(error_lines(r.err),
            Lines{"ratslam: error: " + folder + ": is a folder (expected an HTML file path)"});
  EXPECT_TRUE(fs::is_empty(folder));
  EXPECT_FALSE(fs::exists(folder + ".partial"));
}

TEST_F(StorePathErrorsCli, LocaliseCreatesNothingBesideTheStore) {
  const std::string store = make_store();
  // The finished run switched the store back to a rollback journal: one file.
  EXPECT_EQ(names_in(stores_), std::set<std::string>{"map.db"});
  const auto r = run_cli(localise_args("localised", store), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(names_in(stores_), std::set<std::string>{"map.db"});

  // A store left in WAL mode by an earlier program (no -wal file: all its content is in the
  // file) is read as immutable: still nothing beside it.
  {
    ratslam::SqliteDatabase db(store, ratslam::SqliteDatabase::Mode::kReadWrite);
    db.exec("PRAGMA journal_mode = WAL");
  }
  ASSERT_EQ(names_in(stores_), std::set<std::string>{"map.db"});
  const auto wal = run_cli(localise_args("localised_wal", store), dir_);
  ASSERT_EQ(wal.status, 0) << wal.err;
  EXPECT_EQ(names_in(stores_), std::set<std::string>{"map.db"});
  EXPECT_EQ(read_text(dir_.path() / "localised" / "localisation.csv"),
            read_text(dir_.path() / "localised_wal" / "localisation.csv"));
}

TEST_F(StorePathErrorsCli, TruncatedStoreGivesTheDamagedStoreMessage) {
  const std::string store = make_store();
  const auto size = fs::file_size(store);
  ASSERT_GT(size, 4096u * 4);
  fs::resize_file(store, size / 2);
  const std::string expected =
      "ratslam: error: " + store + ": the map store is damaged: database disk image is malformed";
  const auto loc = run_cli(localise_args("localised", store), dir_);
  EXPECT_EQ(loc.status, 1);
  EXPECT_EQ(error_lines(loc.err), Lines{expected});
  EXPECT_EQ(names_in(stores_), std::set<std::string>{"map.db"});
  const auto resume = run_cli(run_args("resumed", store) + " --resume", dir_);
  EXPECT_EQ(resume.status, 1);
  EXPECT_EQ(error_lines(resume.err), Lines{expected});
  EXPECT_EQ(fs::file_size(store), size / 2);  // not changed
}

}  // namespace
