// `--ros2` keeps a map store as a recorded run does: a run stopped by --frames saves its map;
// `--resume` continues it, numbering the new live frames on from the store's (the old ones
// cannot be sent again); `--extend` adds a session; `localise --ros2` matches live frames
// against the map. Loopback only, domain 23.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "ratslam_child.hpp"
#include "raw_ros2_publisher.hpp"
#include "support/temp_dir.hpp"

namespace ratslam {
namespace {

constexpr int kDomain = 23;

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

nlohmann::json json_of(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// Runs `ratslam args` while the publisher plays frames [first, first + count) from t0.
void live_run(test::RawRos2Publisher& publisher, const std::vector<std::string>& args,
              const test::TempDir& dir, int first, int count, double t0) {
  const int poses = publisher.poses();
  test::RatslamChild run(args, dir.str("stderr.txt"));
  ASSERT_TRUE(publisher.wait_for_run()) << run.err();
  publisher.play(first, count, t0);
  ASSERT_EQ(run.wait(std::chrono::seconds(120)), 0) << run.err();  // ASan: slow
  if (args[0] == "run") {
    EXPECT_EQ(publisher.poses() - poses, count);
  }
}

TEST(Ros2MapStoreTest, RunResumeExtendAndLocaliseLive) {
  setenv("ROS_LOCALHOST_ONLY", "1", 1);
  test::TempDir dir("ratslam_ros2_map_store");
  test::RawRos2Publisher publisher(kDomain, "/bot");
  const std::string map = dir.str("map.db");
  const std::vector<std::string> common = {
      "--preset", "demo", "--ros2",  "--domain", std::to_string(kDomain), "--topic-root", "/bot",
      "--frames", "6",    "--queue", "50",       "--no-progress"};
  auto with = [&](std::vector<std::string> head, std::vector<std::string> tail) {
    head.insert(head.end(), common.begin(), common.end());
    head.insert(head.end(), tail.begin(), tail.end());
    return head;
  };
  live_run(publisher, with({"run"}, {"--map", map, "--out", dir.str("a"), "--no-plots"}), dir, 0, 6,
           10.0);
  EXPECT_EQ(json_of(dir.str("a/summary.json"))["frames"], 6);

  live_run(publisher,
           with({"run"}, {"--map", map, "--resume", "--out", dir.str("a"), "--no-plots"}), dir, 6,
           6, 10.0);
  // The resumed run's outputs cover the whole sequence: 6 saved + 6 new frames, numbered on.
  const std::vector<std::string> frames = lines_of(dir.str("a/frames.csv"));
  ASSERT_EQ(frames.size(), 13u);  // header + 12
  EXPECT_EQ(frames[7].substr(0, 2), "6,");
  EXPECT_EQ(frames[12].substr(0, 3), "11,");
  EXPECT_EQ(json_of(dir.str("a/summary.json"))["frames"], 12);

  live_run(publisher,
           with({"run"}, {"--map", map, "--extend", "--out", dir.str("b"), "--no-plots"}), dir, 0,
           6, 50.0);
  const std::vector<std::string> extended = lines_of(dir.str("b/frames.csv"));
  ASSERT_EQ(extended.size(), 7u);
  EXPECT_EQ(extended[1].substr(0, 3), "12,");  // numbered on from the store's 12 frames

  live_run(publisher, with({"localise", "--map", map}, {"--out", dir.str("c")}), dir, 0, 6, 90.0);
  EXPECT_EQ(lines_of(dir.str("c/localisation.csv")).size(), 7u);
  const nlohmann::json loc = json_of(dir.str("c/localisation_summary.json"));
  EXPECT_EQ(loc["frames"], 6);
  EXPECT_EQ(loc["recognised_frames"], 6);  // the same six images the map was made from
  EXPECT_EQ(loc["live_input"]["processed_frames"], 6);
}

}  // namespace
}  // namespace ratslam
