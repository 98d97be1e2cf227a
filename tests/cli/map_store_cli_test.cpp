// `ratslam run --map` killed with SIGKILL at random moments, many times: every store it leaves
// opens, passes SQLite's integrity check and resumes, and the finished map equals an
// uninterrupted run's byte for byte. Plus `ratslam localise` and the store errors as a user
// sees them (exit status 1, one line naming the problem).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "io/sqlite_database.hpp"
#include "store/map_store.hpp"
#include "support/temp_dir.hpp"
#include "support/text_file.hpp"
#include "synth/demo_route.hpp"

namespace fs = std::filesystem;
using ratslam::test::TempDir;

using ratslam::test::read_text;

namespace {

constexpr std::size_t kFrames = 300;

//! Starts `ratslam args...` with stdout and stderr to `log`; returns its pid.
pid_t start_cli(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string program = RATSLAM_CLI_PATH;
    argv.push_back(program.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (!freopen(log.c_str(), "w", stdout) || !freopen(log.c_str(), "a", stderr)) _exit(126);
    execv(program.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

//! Waits for pid; its exit status, or -signal if a signal ended it.
int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

int run_cli(const std::vector<std::string>& args, const std::string& log) {
  return wait_for(start_cli(args, log));
}

std::string integrity(const std::string& path) {
  ratslam::SqliteDatabase db(path, ratslam::SqliteDatabase::Mode::kReadOnly);
  ratslam::SqliteStatement check = db.prepare("PRAGMA integrity_check");
  std::string result;
  while (check.step()) result += check.column_text(0);
  return result;
}

class MapStoreCli : public testing::Test {
 protected:
  void SetUp() override {
    ratslam::DemoRouteParams p;
    p.laps = 2;
    p.frames_per_lap = kFrames / 2;
    p.image_width = 160;
    p.image_height = 60;
    route_ = ratslam::generate_demo_route(p, dir_.str("route"));
  }
  std::vector<std::string> run_args(const std::string& out) const {
    return {"run",        "--preset",          "demo",  "--images",    route_.image_dir,
            "--odometry", route_.odometry_csv, "--out", dir_.str(out), "--no-progress",
            "--no-plots", "--backend",         "cpu"};
  }

  TempDir dir_{"ratslam_store_cli"};
  ratslam::DemoRoute route_;
};

// Frames saved in `path` so far (0 while it does not exist yet), read as a concurrent reader.
std::size_t saved_frames(const std::string& path) {
  if (!fs::exists(path)) return 0;
  try {
    ratslam::SqliteDatabase db(path, ratslam::SqliteDatabase::Mode::kReadOnly);
    return static_cast<std::size_t>(db.query_int("SELECT COUNT(*) FROM frames"));
  } catch (const ratslam::SqliteError&) {
    return 0;  // caught between the writer's steps; ask again
  }
}

TEST_F(MapStoreCli, KilledRunsLeaveStoresThatOpenAndResumeToTheSameMap) {
  ASSERT_EQ(run_cli(run_args("reference"), dir_.str("reference.log")), 0)
      << read_text(dir_.str("reference.log"));

  const std::string store = dir_.str("map.db");
  std::vector<std::string> args = run_args("resumed");
  args.insert(args.end(), {"--map", store, "--resume", "--map-save-interval", "7"});
  // 20 kill frames drawn with a fixed seed; each run is killed once its store holds that many
  // frames, plus 0-40 ms, so kills land both just after a commit and inside the next one. The
  // last target leaves 40 frames to run: on an idle machine 10 frames took under 40 ms, and a
  // run that ends before its kill is not a kill mid-run.
  std::mt19937 rng(20261215);
  std::uniform_int_distribution<std::size_t> frame(1, kFrames - 40);
  std::uniform_int_distribution<int> extra_ms(0, 40);
  std::vector<std::size_t> targets;
  for (int i = 0; i < 20; ++i) targets.push_back(frame(rng));
  std::sort(targets.begin(), targets.end());

  std::set<std::size_t> frames_at_kills;
  std::size_t previous = 0, killed_mid_run = 0;
  for (std::size_t kill = 0; kill < targets.size(); ++kill) {
    SCOPED_TRACE("kill " + std::to_string(kill) + " at frame " + std::to_string(targets[kill]));
    const pid_t pid = start_cli(args, dir_.str("kill.log"));
    int status = 0;
    bool exited = false;
    while (saved_frames(store) < targets[kill]) {
      if (waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ASSERT_FALSE(exited) << "the run ended before frame " << targets[kill] << ": "
                         << read_text(dir_.str("kill.log"));
    std::this_thread::sleep_for(std::chrono::milliseconds(extra_ms(rng)));
    ::kill(pid, SIGKILL);
    status = wait_for(pid);
    ASSERT_TRUE(status == -SIGKILL || status == 0) << status << read_text(dir_.str("kill.log"));
    ASSERT_TRUE(fs::exists(store));
    EXPECT_EQ(integrity(store), "ok");
    const ratslam::store::MapStore opened = ratslam::store::MapStore::open(store, false);
    EXPECT_GE(opened.frames(), previous);  // a committed save is never lost
    EXPECT_GE(opened.frames(), targets[kill]);
    previous = opened.frames();
    if (status == -SIGKILL && opened.frames() < kFrames) {
      ++killed_mid_run;
      frames_at_kills.insert(opened.frames());
    }
  }
  EXPECT_GE(killed_mid_run, 18u);
  // The kills hit many different points of the run. Saves land every 7 frames, so there are
  // only about a dozen possible stop points, and on a loaded machine several kills can land on
  // the same one: ask for half of them.
  EXPECT_GE(frames_at_kills.size(), 6u);

  ASSERT_EQ(run_cli(args, dir_.str("final.log")), 0) << read_text(dir_.str("final.log"));
  EXPECT_EQ(ratslam::store::MapStore::open(store, false).frames(), kFrames);
  for (const char* file : {"experience_map.json", "experiences.csv", "links.csv", "frames.csv"})
    EXPECT_EQ(read_text(dir_.path() / "resumed" / file),
              read_text(dir_.path() / "reference" / file))
        << file;
}

// What a kill left of store `path`: nothing, the store being created (its `.creating-` file),
// a store with no frame saved yet, or saved frames.
enum class KillPhase { kNoStore, kCreating, kNothingSaved, kSaved };

KillPhase phase_of(const std::string& path) {
  for (const fs::directory_entry& e : fs::directory_iterator(fs::path(path).parent_path()))
    if (e.path().filename().string().rfind(fs::path(path).filename().string() + ".creating-", 0) ==
        0)
      return KillPhase::kCreating;
  if (!fs::exists(path)) return KillPhase::kNoStore;
  return saved_frames(path) == 0 ? KillPhase::kNothingSaved : KillPhase::kSaved;
}

// Kills spread over a run's first save, --sequence on: before the store exists, while it is
// created, before its first save, during it and after it. Each store left resumes (a store with
// nothing saved from frame 0) to the uninterrupted run's map, and the resume removes what a
// killed creation left. A short route (60 frames, first save at frame 10) keeps it to seconds.
TEST_F(MapStoreCli, KillsSpreadOverTheFirstSaveResumeToTheSameMap) {
  ratslam::DemoRouteParams p;
  p.laps = 2;
  p.frames_per_lap = 30;
  p.image_width = 96;
  p.image_height = 36;
  const ratslam::DemoRoute route = ratslam::generate_demo_route(p, dir_.str("short"));
  auto args = [&route, this](const std::string& out) {
    return std::vector<std::string>{
        "run",         "--preset",      "demo",       "--sequence",       "5",
        "--images",    route.image_dir, "--odometry", route.odometry_csv, "--out",
        dir_.str(out), "--no-progress", "--no-plots", "--backend",        "cpu"};
  };
  // With a store, saves every 10 frames.
  auto map_args = [&args](const std::string& out, const std::string& store) {
    std::vector<std::string> a = args(out);
    a.insert(a.end(), {"--map", store, "--map-save-interval", "10"});
    return a;
  };
  ASSERT_EQ(run_cli(args("reference"), dir_.str("reference.log")), 0)
      << read_text(dir_.str("reference.log"));

  // How long this machine, now, takes to the first save: the kills are spread over 0 to 1.6
  // times that.
  const std::vector<std::string> probe = map_args("probe", dir_.str("probe.db"));
  const auto start = std::chrono::steady_clock::now();
  const pid_t probe_pid = start_cli(probe, dir_.str("probe.log"));
  int probe_status = 0;
  bool probe_exited = false;
  while (saved_frames(dir_.str("probe.db")) == 0 && !probe_exited) {
    probe_exited = waitpid(probe_pid, &probe_status, WNOHANG) == probe_pid;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  const double first_save_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!probe_exited) wait_for(probe_pid);
  ASSERT_GT(saved_frames(dir_.str("probe.db")), 0u) << read_text(dir_.str("probe.log"));

  // Five kills at 0, 1/4, ..., 4/4 of 1.6 times that; two more once the store holds its first
  // save (polled, as the first test does), so that "after" happens whatever the load.
  constexpr int kTimed = 5, kKills = 7;
  std::set<KillPhase> phases;
  for (int k = 0; k < kKills; ++k) {
    const double delay_ms =
        k < kTimed ? 1.6 * first_save_ms * k / (kTimed - 1) : 2.0 * (k - kTimed);
    SCOPED_TRACE(testing::Message()
                 << "kill " << k << (k < kTimed ? " after " : " after the first save + ")
                 << delay_ms << " ms (first save " << first_save_ms << " ms)");
    const std::string store = dir_.str("kill" + std::to_string(k) + ".db");
    std::vector<std::string> run = map_args("kill" + std::to_string(k), store);
    run.push_back("--resume");
    const pid_t pid = start_cli(run, dir_.str("kill.log"));
    if (k >= kTimed)
      while (saved_frames(store) == 0) std::this_thread::sleep_for(std::chrono::microseconds(500));
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(delay_ms));
    ::kill(pid, SIGKILL);
    const int status = wait_for(pid);
    ASSERT_TRUE(status == -SIGKILL || status == 0) << status << read_text(dir_.str("kill.log"));
    const KillPhase phase = phase_of(store);
    phases.insert(phase);
    if (phase == KillPhase::kNothingSaved || phase == KillPhase::kSaved) {
      EXPECT_EQ(integrity(store), "ok");
    }

    ASSERT_EQ(run_cli(run, dir_.str("resume.log")), 0) << read_text(dir_.str("resume.log"));
    EXPECT_NE(phase_of(store), KillPhase::kCreating);  // the leftovers went with the resume
    for (const char* file : {"experience_map.json", "experiences.csv", "links.csv", "frames.csv"})
      EXPECT_EQ(read_text(dir_.path() / ("kill" + std::to_string(k)) / file),
                read_text(dir_.path() / "reference" / file))
          << file;
    if (phase == KillPhase::kNothingSaved) {
      EXPECT_NE(read_text(dir_.str("resume.log")).find("resuming from frame 0"), std::string::npos)
          << read_text(dir_.str("resume.log"));
    }
  }
  // The kills landed both before the first save and after it.
  EXPECT_TRUE(phases.count(KillPhase::kSaved));
  EXPECT_TRUE(phases.count(KillPhase::kNoStore) || phases.count(KillPhase::kCreating) ||
              phases.count(KillPhase::kNothingSaved));
}

TEST_F(MapStoreCli, LocaliseReportsEveryFrameAndStoreErrorsAreOneLine) {
  const std::string store = dir_.str("map.db");
  std::vector<std::string> args = run_args("mapped");
  args.insert(args.end(), {"--map", store});
  ASSERT_EQ(run_cli(args, dir_.str("run.log")), 0) << read_text(dir_.str("run.log"));

  // Running again onto the same store without --resume would overwrite it: refused, even with
  // --overwrite (that is for the output folder's files, not the store).
  std::vector<std::string> again = args;
  again.push_back("--overwrite");
  EXPECT_EQ(run_cli(again, dir_.str("again.log")), 1);
  EXPECT_NE(read_text(dir_.str("again.log")).find("already exists"), std::string::npos)
      << read_text(dir_.str("again.log"));

  ASSERT_EQ(run_cli({"localise", "--map", store, "--images", route_.image_dir, "--odometry",
                     route_.odometry_csv, "--out", dir_.str("localised"), "--no-progress",
                     "--backend", "cpu"},
                    dir_.str("localise.log")),
            0)
      << read_text(dir_.str("localise.log"));
  const std::string csv = read_text(dir_.path() / "localised" / "localisation.csv");
  EXPECT_EQ(csv.rfind("frame,time,template_id,match_error,experience_id,", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(kFrames) + 1);

  // A store of a newer format version: refused, naming the file and the version.
  {
    ratslam::SqliteDatabase db(store, ratslam::SqliteDatabase::Mode::kReadWrite);
    db.exec("PRAGMA user_version = 7");
  }
  EXPECT_EQ(run_cli({"localise", "--map", store, "--images", route_.image_dir, "--out",
                     dir_.str("localised2")},
                    dir_.str("newer.log")),
            1);
  const std::string err = read_text(dir_.str("newer.log"));
  EXPECT_NE(err.find("ratslam: error: " + store + ": map-store format version 7 is newer"),
            std::string::npos)
      << err;
}

}  // namespace
