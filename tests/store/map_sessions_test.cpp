// Sessions in the map store: numbered, covering the frames, continued by a resume and begun by an
// extension; a store opened for writing and not saved into stays as it was; and the demo route
// mapped in two sessions (lap 1, then lap 2 as a second session of the saved map) closes onto the
// first session about as well as the one-session run of both laps.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/place_recognition_check.hpp"
#include "store/map_store.hpp"
#include "store/store_test_support.hpp"
#include "support/temp_dir.hpp"

namespace ratslam {
namespace {

namespace fs = std::filesystem;
using store::MapSession;
using store::MapStore;
using store::MapStoreError;
using store::StoredFrame;
using test::RouteFrame;
using test::TempDir;

// Steps frames [begin, end) of `route`; the first of them runs no odometry step when `first`.
std::vector<StoredFrame> step(RatSlamSystem& system, const std::vector<RouteFrame>& route,
                              std::size_t begin, std::size_t end, bool first) {
  std::vector<StoredFrame> frames;
  for (std::size_t f = begin; f < end; ++f) {
    Motion m = route[f].motion;
    if (first && f == begin) m.dt = 0.0;
    frames.push_back(
        {system.step(route[f].image, ChannelOrder::kBGR, m), "f" + std::to_string(f) + ".png"});
  }
  return frames;
}

store::SequenceProgress progress_of(const std::vector<RouteFrame>& route) {
  store::SequenceProgress p;
  p.image_width = route.front().image.cols;
  p.image_height = route.front().image.rows;
  return p;
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void expect_session(const MapSession& s, int number, std::size_t first, std::size_t frames,
                    const std::string& input, const std::string& started) {
  SCOPED_TRACE("session " + std::to_string(number));
  EXPECT_EQ(s.number, number);
  EXPECT_EQ(s.first_frame, first);
  EXPECT_EQ(s.frames, frames);
  EXPECT_EQ(s.input, input);
  EXPECT_EQ(s.started, started);
}

class MapSessions : public ::testing::Test {
 protected:
  void SetUp() override {
    route_ = test::load_route(test::small_route_params(), dir_.str("route"));
    config_ = preset_config("demo");
  }
  TempDir dir_{"ratslam_map_sessions"};
  std::vector<RouteFrame> route_;
  SystemConfig config_;
};

TEST_F(MapSessions, AreNumberedCoverTheFramesAndAreContinuedByAResume) {
  const std::string path = dir_.str("map.db");
  {
    MapStore store = MapStore::create(path, config_, "raw");
    EXPECT_TRUE(store.sessions().empty());
    store.begin_session("images a", "2026-01-01T00:00:00Z");
    RatSlamSystem system(config_);
    store.save(system, step(system, route_, 0, 10, true), progress_of(route_));
    system.begin_session();
    store.begin_session("images b", "2026-01-02T00:00:00Z");
    store.save(system, step(system, route_, 10, 13, true), progress_of(route_));
    store.save(system, step(system, route_, 13, 15, false), progress_of(route_));
  }
  {
    const MapStore store = MapStore::open(path, false);
    EXPECT_EQ(store.format_version(), store::kMapStoreFormatVersion);
    ASSERT_EQ(store.sessions().size(), 2u);
    expect_session(store.sessions()[0], 1, 0, 10, "images a", "2026-01-01T00:00:00Z");
    expect_session(store.sessions()[1], 2, 10, 5, "images b", "2026-01-02T00:00:00Z");
    const std::vector<StoredFrame> frames = store.load_frames();
    ASSERT_EQ(frames.size(), 15u);
    for (const StoredFrame& f : frames) EXPECT_EQ(f.session, f.result.frame < 10 ? 1 : 2);
  }
  {
    // A resume continues the last session: no begin_session.
    MapStore store = MapStore::open(path, true);
    RatSlamSystem system(config_);
    store.restore(system);
    store.save(system, step(system, route_, 15, 17, false), progress_of(route_));
  }
  const MapStore store = MapStore::open(path, false);
  ASSERT_EQ(store.sessions().size(), 2u);
  expect_session(store.sessions()[1], 2, 10, 7, "images b", "2026-01-02T00:00:00Z");
}

TEST_F(MapSessions, ASaveWithoutASessionBeginsOneAndABegunEmptySessionIsReplaced) {
  const std::string path = dir_.str("map.db");
  MapStore store = MapStore::create(path, config_, "raw");
  RatSlamSystem system(config_);
  store.save(system, step(system, route_, 0, 4, true), progress_of(route_));
  ASSERT_EQ(store.sessions().size(), 1u);
  expect_session(store.sessions()[0], 1, 0, 4, "", "");
  store.begin_session("first try", "t1");
  store.begin_session("images c", "t2");  // nothing saved into the first try: replaced
  store.save(system, step(system, route_, 4, 6, false), progress_of(route_));
  ASSERT_EQ(store.sessions().size(), 2u);
  expect_session(store.sessions()[1], 2, 4, 2, "images c", "t2");
  // Saved frames cannot start a session.
  EXPECT_THROW(store.begin_session("late", "t3", 5), MapStoreError);
  try {
    store.begin_session("late", "t3", 2);
    FAIL() << "began a session inside the saved frames";
  } catch (const MapStoreError& e) {
    EXPECT_NE(std::string(e.what()).find("frames 0 to 5 are saved"), std::string::npos) << e.what();
  }
}

TEST_F(MapSessions, AStoreOpenedForWritingAndNotSavedIntoIsUnchanged) {
  const std::string path = dir_.str("map.db");
  {
    MapStore store = MapStore::create(path, config_, "raw");
    RatSlamSystem system(config_);
    store.save(system, step(system, route_, 0, 5, true), progress_of(route_));
  }
  const std::string before = file_bytes(path);
  {
    MapStore store = MapStore::open(path, true);
    EXPECT_THROW(store.check_same_image_size(320, 120), MapStoreError);
    store.begin_session("images d", "t");
  }
  EXPECT_EQ(file_bytes(path), before);
  for (const char* suffix : {"-wal", "-shm", "-journal"}) EXPECT_FALSE(fs::exists(path + suffix));
}

TEST_F(MapSessions, AnotherImageSizeIsRefusedNamingBothSizes) {
  const std::string path = dir_.str("map.db");
  MapStore store = MapStore::create(path, config_, "raw");
  store.check_same_image_size(320, 120);  // never saved into: any size
  RatSlamSystem system(config_);
  store.save(system, step(system, route_, 0, 3, true), progress_of(route_));
  store.check_same_image_size(160, 60);
  try {
    store.check_same_image_size(320, 120);
    FAIL() << "another image size was accepted";
  } catch (const MapStoreError& e) {
    EXPECT_NE(std::string(e.what()).find("map.db: made from 160x60 images, not 320x120"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(MapSessions, ASessionsTableThatDoesNotCoverTheFramesIsRefused) {
  const std::string path = dir_.str("map.db");
  {
    MapStore store = MapStore::create(path, config_, "raw");
    RatSlamSystem system(config_);
    store.begin_session("a", "t");
    store.save(system, step(system, route_, 0, 3, true), progress_of(route_));
    system.begin_session();
    store.begin_session("b", "t");
    store.save(system, step(system, route_, 3, 5, true), progress_of(route_));
  }
  auto remove_session = [&](int number) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
    const std::string sql = "DELETE FROM sessions WHERE session = " + std::to_string(number);
    EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  };
  auto open_error = [&]() -> std::string {
    try {
      MapStore::open(path, false);
    } catch (const MapStoreError& e) {
      return e.what();
    }
    return "";
  };
  remove_session(2);
  EXPECT_NE(open_error().find("table sessions covers 3 frames but table frames holds 5"),
            std::string::npos)
      << open_error();
  remove_session(1);
  EXPECT_NE(open_error().find("table frames holds 5"), std::string::npos) << open_error();
}

// A run over the demo route split at frame `split`: in one session, or in two (the frames
// before `split` saved, the rest a second session of the restored map).
struct SplitRun {
  std::vector<FrameResult> results;
  std::unique_ptr<RatSlamSystem> system;
  std::size_t first_experiences = 0, first_links = 0;  //!< the map at the split
  std::vector<MapSession> sessions;                    //!< two sessions: as stored
};

SplitRun run_in_one_session(const SystemConfig& config, const std::vector<RouteFrame>& route,
                            std::size_t split) {
  SplitRun run;
  run.system = std::make_unique<RatSlamSystem>(config);
  for (const StoredFrame& f : step(*run.system, route, 0, split, true))
    run.results.push_back(f.result);
  run.first_experiences = run.system->experience_map().experiences().size();
  run.first_links = run.system->experience_map().links().size();
  for (const StoredFrame& f : step(*run.system, route, split, route.size(), false))
    run.results.push_back(f.result);
  return run;
}

SplitRun run_in_two_sessions(const SystemConfig& config, const std::vector<RouteFrame>& route,
                             std::size_t split, const std::string& path) {
  SplitRun run;
  {
    MapStore store = MapStore::create(path, config, "raw");
    store.begin_session("first", "t1");
    RatSlamSystem system(config);
    const std::vector<StoredFrame> frames = step(system, route, 0, split, true);
    store.save(system, frames, progress_of(route));
    for (const StoredFrame& f : frames) run.results.push_back(f.result);
  }
  MapStore store = MapStore::open(path, true);
  run.system = std::make_unique<RatSlamSystem>(config);
  store.restore(*run.system);
  run.first_experiences = run.system->experience_map().experiences().size();
  run.first_links = run.system->experience_map().links().size();
  run.system->begin_session();
  store.begin_session("second", "t2");
  const std::vector<StoredFrame> frames = step(*run.system, route, split, route.size(), true);
  store.save(*run.system, frames, progress_of(route));
  for (const StoredFrame& f : frames) run.results.push_back(f.result);
  run.sessions = MapStore::open(path, false).sessions();
  return run;
}

// How the part after the split sits on the map made before it.
struct SplitFigures {
  PlaceRecognitionCount lap2;            //!< lap-2 frames that recognised a lap-1 template
  std::size_t at_first_experiences = 0;  //!< frames after the split at an earlier experience
  std::size_t first_experiences = 0, second_experiences = 0;  //!< made before / after
  std::size_t second_links = 0;                               //!< links made after the split
  std::size_t crossing_links = 0;  //!< links between an earlier and a later experience
};

SplitFigures figures(const SplitRun& run, std::size_t split, std::size_t frames_per_lap) {
  SplitFigures f;
  f.lap2 = count_lap_recognitions(run.results, frames_per_lap, 3);
  for (std::size_t i = split; i < run.results.size(); ++i)
    if (run.results[i].experience_id >= 0 &&
        static_cast<std::size_t>(run.results[i].experience_id) < run.first_experiences)
      ++f.at_first_experiences;
  const ExperienceMap& map = run.system->experience_map();
  f.first_experiences = run.first_experiences;
  f.second_experiences = map.experiences().size() - run.first_experiences;
  f.second_links = map.links().size() - run.first_links;
  for (const ExperienceLink& l : map.links())
    if ((static_cast<std::size_t>(l.from) < run.first_experiences) !=
        (static_cast<std::size_t>(l.to) < run.first_experiences))
      ++f.crossing_links;
  return f;
}

void print(const std::string& what, const SplitFigures& f, std::size_t split) {
  std::cout << what << ": lap 2 recognised " << f.lap2.recognised << " of " << f.lap2.frames
            << " frames at lap-1 templates (" << f.lap2.correct << " at the right place); of the "
            << "frames from " << split << " on, " << f.at_first_experiences
            << " at experiences made before; experiences " << f.first_experiences << " + "
            << f.second_experiences << ", " << f.second_links << " links made from frame " << split
            << ", " << f.crossing_links << " links between experiences made before and after\n";
}

class MapSessionsDemo : public ::testing::Test {
 protected:
  // `ratslam demo`'s route and preset: two laps of 240 frames.
  void SetUp() override {
    route_ = test::load_route(params_, dir_.str("route"));
    ASSERT_EQ(route_.size(), 2 * lap_);
  }
  TempDir dir_{"ratslam_map_sessions_demo"};
  const DemoRouteParams params_{};
  const std::size_t lap_ = static_cast<std::size_t>(params_.frames_per_lap);
  const SystemConfig config_ = preset_config("demo");
  std::vector<RouteFrame> route_;
};

TEST_F(MapSessionsDemo, Lap2AsASecondSessionRunsOnLap1sMapLikeOneRun) {
  const SplitRun one_run = run_in_one_session(config_, route_, lap_);
  const SplitRun two_runs = run_in_two_sessions(config_, route_, lap_, dir_.str("map.db"));
  const SplitFigures one = figures(one_run, lap_, lap_), two = figures(two_runs, lap_, lap_);
  print("one session", one, lap_);
  print("two sessions", two, lap_);
  // Most lap-2 frames are recognised at lap-1 templates, at the right place, as in one session.
  EXPECT_GE(two.lap2.recognised, two.lap2.frames * 8 / 10);
  EXPECT_GE(two.lap2.correct, two.lap2.recognised * 9 / 10);
  EXPECT_GE(two.lap2.recognised + 10, one.lap2.recognised);
  // Session 2 began at no experience (no link on from where lap 1 ended), switched onto lap 1's
  // map at its first, recognised, place and stayed there about as much as lap 2 of one run does.
  const FrameResult& first = two_runs.results[lap_];
  EXPECT_EQ(first.action.src_id, -1);
  EXPECT_EQ(first.action.type, ExperienceActionType::kSetNode);
  EXPECT_LT(first.experience_id, static_cast<int>(two.first_experiences));
  EXPECT_GE(two.at_first_experiences, two.lap2.frames * 8 / 10);
  EXPECT_GE(two.at_first_experiences + 10, one.at_first_experiences);
  EXPECT_LE(two.second_experiences, one.second_experiences + 10);
  // The store holds both sessions.
  ASSERT_EQ(two_runs.sessions.size(), 2u);
  expect_session(two_runs.sessions[0], 1, 0, lap_, "first", "t1");
  expect_session(two_runs.sessions[1], 2, lap_, lap_, "second", "t2");
}

TEST_F(MapSessionsDemo, ASecondSessionStartingOffTheMapIsLinkedOntoItWhereItArrives) {
  // Session 1 maps three quarters of lap 1; session 2 drives the last quarter, which the map
  // lacks, so it makes experiences of its own, and is linked onto the map where it reaches the
  // mapped part (and where lap 2 leaves the mapped part for its own quarter).
  const std::size_t split = lap_ * 3 / 4;
  const SplitRun one_run = run_in_one_session(config_, route_, split);
  const SplitRun two_runs = run_in_two_sessions(config_, route_, split, dir_.str("map.db"));
  const SplitFigures one = figures(one_run, split, lap_), two = figures(two_runs, split, lap_);
  print("one session, split at " + std::to_string(split), one, split);
  print("two sessions, split at " + std::to_string(split), two, split);
  // (Its first frame, next to the last mapped place, may recognise that place: a kSetNode.)
  EXPECT_EQ(two_runs.results[split].action.src_id, -1);
  EXPECT_GE(two.second_experiences, (lap_ - split) / 2);  // the unmapped quarter
  EXPECT_GE(two.crossing_links, 2u);
  EXPECT_GE(two.lap2.recognised, two.lap2.frames * 8 / 10);
  EXPECT_GE(two.lap2.recognised + 10, one.lap2.recognised);
}

}  // namespace
}  // namespace ratslam
