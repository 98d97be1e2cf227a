// `ratslam run --map F.db --extend`: the demo route's lap 1 mapped, lap 2 added as a second
// session of the same store (recognised at lap 1's templates, on lap 1's experiences, recorded in
// the sessions table); an interrupted extension resumed; and the refusals (another
// configuration, front end or image size, no store), each one line naming the difference, with
// the store left byte for byte as it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "io/sqlite_database.hpp"
#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"
#include "support/text_file.hpp"
#include "synth/demo_route.hpp"

namespace fs = std::filesystem;
using ratslam::test::lines_of;
using ratslam::test::read_text;
using ratslam::test::run_cli;
using ratslam::test::TempDir;

namespace {

constexpr std::size_t kLap = 80;

// Frames [first, first + count) of a generated route as a route of their own: the images (their
// names kept) and the odometry rows.
void copy_part(const ratslam::DemoRoute& route, std::size_t first, std::size_t count,
               const fs::path& folder) {
  fs::create_directories(folder / "images");
  std::vector<fs::path> images;
  for (const auto& entry : fs::directory_iterator(route.image_dir)) images.push_back(entry.path());
  std::sort(images.begin(), images.end());
  for (std::size_t i = first; i < first + count; ++i)
    fs::copy_file(images.at(i), folder / "images" / images[i].filename());
  const std::vector<std::string> rows = lines_of(read_text(route.odometry_csv));
  std::ofstream odometry(folder / "odometry.csv");
  odometry << rows.at(0) << '\n';
  for (std::size_t i = first; i < first + count; ++i) odometry << rows.at(1 + i) << '\n';
}

// The rows of frames.csv, without the header.
std::vector<std::vector<std::string>> csv_rows(const fs::path& path) {
  std::vector<std::vector<std::string>> rows;
  const std::vector<std::string> lines = lines_of(read_text(path));
  for (std::size_t i = 1; i < lines.size(); ++i) {
    std::vector<std::string> fields;
    std::stringstream line(lines[i]);
    for (std::string f; std::getline(line, f, ',');) fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

struct SessionRow {
  long long session, first_frame, frames;
  std::string input, started;
};

std::vector<SessionRow> sessions_of(const std::string& path) {
  ratslam::SqliteDatabase db(path, ratslam::SqliteDatabase::Mode::kReadOnly);
  ratslam::SqliteStatement rows = db.prepare(
      "SELECT session, first_frame, frames, input, started FROM sessions ORDER BY session");
  std::vector<SessionRow> result;
  while (rows.step())
    result.push_back({rows.column_int(0), rows.column_int(1), rows.column_int(2),
                      rows.column_text(3), rows.column_text(4)});
  return result;
}

class MapExtendCli : public testing::Test {
 protected:
  void SetUp() override {
    ratslam::DemoRouteParams p;
    p.laps = 2;
    p.frames_per_lap = kLap;
    p.image_width = 160;
    p.image_height = 60;
    route_ = ratslam::generate_demo_route(p, dir_.str("route"));
    copy_part(route_, 0, kLap, lap1_);
    copy_part(route_, kLap, kLap, lap2_);
  }
  std::string run_args(const fs::path& part, const std::string& out,
                       const std::string& extra = "") const {
    return "run --images " + (part / "images").string() + " --odometry " +
           (part / "odometry.csv").string() + " --out " + dir_.str(out) +
           " --no-progress --no-plots --backend cpu --map " + store_ + " " + extra;
  }
  // Lap 1 mapped into store_.
  void map_lap1() {
    const auto r = run_cli(run_args(lap1_, "day1", "--preset demo"), dir_);
    ASSERT_EQ(r.status, 0) << r.err;
  }

  TempDir dir_{"ratslam_extend_cli"};
  ratslam::DemoRoute route_;
  fs::path lap1_ = dir_.path() / "lap1", lap2_ = dir_.path() / "lap2";
  std::string store_ = dir_.str("map.db");
};

TEST_F(MapExtendCli, Lap2AddedAsASecondSessionRunsOnLap1sMap) {
  map_lap1();
  const std::size_t lap1_templates = csv_rows(dir_.path() / "day1" / "frames.csv").size();
  const std::size_t lap1_experiences = csv_rows(dir_.path() / "day1" / "experiences.csv").size();
  ASSERT_EQ(lap1_templates, kLap);
  // No --preset: the map's own configuration and front end.
  const auto r = run_cli(run_args(lap2_, "day2", "--extend"), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("extending " + store_ + " (80 frames in 1 session"), std::string::npos)
      << r.err;

  // frames.csv: this session's frames, numbered on from the store's.
  const auto frames = csv_rows(dir_.path() / "day2" / "frames.csv");
  ASSERT_EQ(frames.size(), kLap);
  std::size_t recognised = 0, on_lap1 = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i][0], std::to_string(kLap + i));
    const long long template_id = std::stoll(frames[i][2]);
    const long long experience_id = std::stoll(frames[i][5]);
    // Recognised lap-1 places: a stored template (not new), on a lap-1 experience.
    if (frames[i][3] == "0" && template_id >= 0) ++recognised;
    if (experience_id >= 0 && experience_id < static_cast<long long>(lap1_experiences)) ++on_lap1;
  }
  EXPECT_GE(recognised, kLap * 8 / 10);
  EXPECT_GE(on_lap1, kLap * 8 / 10);
  // The map outputs show the whole map.
  EXPECT_GE(csv_rows(dir_.path() / "day2" / "experiences.csv").size(), lap1_experiences);

  // The sessions table.
  const std::vector<SessionRow> sessions = sessions_of(store_);
  ASSERT_EQ(sessions.size(), 2u);
  EXPECT_EQ(sessions[0].session, 1);
  EXPECT_EQ(sessions[0].first_frame, 0);
  EXPECT_EQ(sessions[0].frames, static_cast<long long>(kLap));
  EXPECT_EQ(sessions[0].input, "images " + (lap1_ / "images").string() + "; odometry " +
                                   (lap1_ / "odometry.csv").string());
  EXPECT_EQ(sessions[1].session, 2);
  EXPECT_EQ(sessions[1].first_frame, static_cast<long long>(kLap));
  EXPECT_EQ(sessions[1].frames, static_cast<long long>(kLap));
  EXPECT_EQ(sessions[1].input, "images " + (lap2_ / "images").string() + "; odometry " +
                                   (lap2_ / "odometry.csv").string());
  const std::regex iso("\\d{4}-\\d\\d-\\d\\dT\\d\\d:\\d\\d:\\d\\dZ");
  EXPECT_TRUE(std::regex_match(sessions[0].started, iso)) << sessions[0].started;
  EXPECT_TRUE(std::regex_match(sessions[1].started, iso)) << sessions[1].started;

  // Localising in the extended map works as in any map.
  const auto l = run_cli("localise --map " + store_ + " --images " + (lap2_ / "images").string() +
                             " --odometry " + (lap2_ / "odometry.csv").string() + " --out " +
                             dir_.str("here") + " --no-progress --backend cpu",
                         dir_);
  EXPECT_EQ(l.status, 0) << l.err;
}

TEST_F(MapExtendCli, AnInterruptedExtensionResumesItsSession) {
  map_lap1();
  // The uninterrupted extension, into a copy of the store.
  const std::string whole = dir_.str("whole.db");
  fs::copy_file(store_, whole);
  const auto w = run_cli("run --images " + (lap2_ / "images").string() + " --odometry " +
                             (lap2_ / "odometry.csv").string() + " --out " + dir_.str("whole") +
                             " --no-progress --no-plots --backend cpu --map " + whole + " --extend",
                         dir_);
  ASSERT_EQ(w.status, 0) << w.err;
  // The same extension stopped after 30 frames (as a run killed after a save there), then
  // resumed over the whole of lap 2.
  const fs::path part = dir_.path() / "lap2_part";
  copy_part(route_, kLap, 30, part);
  ASSERT_EQ(run_cli(run_args(part, "day2", "--extend"), dir_).status, 0);
  const auto r = run_cli(run_args(lap2_, "day2", "--preset demo --resume"), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("resuming session 2 of " + store_ + " after its 30 saved frames"),
            std::string::npos)
      << r.err;
  for (const char* file : {"frames.csv", "experiences.csv", "links.csv", "experience_map.json"})
    EXPECT_EQ(read_text(dir_.path() / "day2" / file), read_text(dir_.path() / "whole" / file))
        << file;
  const std::vector<SessionRow> sessions = sessions_of(store_);
  ASSERT_EQ(sessions.size(), 2u);
  EXPECT_EQ(sessions[1].frames, static_cast<long long>(kLap));
}

TEST_F(MapExtendCli, RefusalsNameTheDifferenceAndLeaveTheStoreAsItWas) {
  map_lap1();
  const std::string before = read_text(store_);
  // Images of another size: the same lap at 80x30.
  ratslam::DemoRouteParams small;
  small.laps = 1;
  small.frames_per_lap = 10;
  small.image_width = 80;
  small.image_height = 30;
  const ratslam::DemoRoute other = ratslam::generate_demo_route(small, dir_.str("small"));
  const std::string other_args =
      "run --images " + other.image_dir + " --odometry " + other.odometry_csv + " --out " +
      dir_.str("refused") + " --no-progress --no-plots --backend cpu --map " + store_ + " --extend";
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {run_args(lap2_, "refused", "--extend --preset demo --set ratslam.vt_match_threshold=0.5"),
       store_ + ": made with a different configuration: [ratslam] vt_match_threshold is"},
      {run_args(lap2_, "refused", "--extend --frontend hsi"),
       store_ + ": made with front end 'raw', not 'hsi'"},
      {other_args, store_ + ": made from 160x60 images, not 80x30"},
      {run_args(lap2_, "refused", "--extend --preset irat"),
       store_ + ": made with a different configuration"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const auto r = run_cli(c.args, dir_);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(read_text(store_), before);
    for (const char* suffix : {"-wal", "-shm", "-journal"})
      EXPECT_FALSE(fs::exists(store_ + suffix)) << suffix;
    EXPECT_FALSE(fs::exists(dir_.path() / "refused")) << "an output folder was left";
  }
  // No store to extend; --extend without --map; --extend with --resume.
  const std::string missing = dir_.str("nothing.db");
  const auto none =
      run_cli("run --images " + (lap2_ / "images").string() + " --odometry " +
                  (lap2_ / "odometry.csv").string() + " --out " + dir_.str("refused") +
                  " --no-progress --map " + missing + " --extend",
              dir_);
  EXPECT_EQ(none.status, 1);
  EXPECT_NE(none.err.find(missing + ": no such map store"), std::string::npos) << none.err;
  EXPECT_FALSE(fs::exists(missing));
  EXPECT_NE(run_cli(run_args(lap2_, "refused", "--extend --resume"), dir_).status, 0);
  EXPECT_NE(run_cli("run --images " + (lap2_ / "images").string() + " --out " +
                        dir_.str("refused") + " --extend",
                    dir_)
                .status,
            0);
  EXPECT_EQ(read_text(store_), before);
}

}  // namespace
