// `ratslam run --frontend semantic` as a user runs it: boxes from a detections file, depth from
// an aligned folder of 16-bit PNGs, objects in experience_map.json; and the errors a bad
// detections file or a short depth folder give.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>

#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"

namespace fs = std::filesystem;
using ratslam::test::CommandResult;
using ratslam::test::run_cli;
using ratslam::test::TempDir;

namespace {

// 4 colour frames 160x120 and depth frames with a 1.5 m box (columns 100..119) on 4 m.
void write_sequence(const TempDir& dir, int depth_frames) {
  fs::create_directories(dir.path() / "rgb");
  fs::create_directories(dir.path() / "depth");
  for (int i = 0; i < 4; ++i) {
    cv::Mat image(120, 160, CV_8UC3);
    cv::randu(image, 0, 255);
    cv::imwrite(dir.str("rgb/" + std::to_string(i) + ".png"), image);
  }
  for (int i = 0; i < depth_frames; ++i) {
    cv::Mat depth(120, 160, CV_16U, cv::Scalar(4000));
    depth(cv::Rect(100, 40, 20, 20)).setTo(cv::Scalar(1500));
    cv::imwrite(dir.str("depth/" + std::to_string(i) + ".png"), depth);
  }
  std::ofstream(dir.str("boxes.csv")) << "frame,label,x,y,width,height,score\n"
                                         "1,chair,110,50,20,20,0.9\n"
                                         "3,chair,110,50,20,20,0.8\n"
                                         "3,person,30,60,16,40,0.6\n";
  std::ofstream(dir.str("config.txt"))
      << "[ratslam]\ntemplate_x_size=20\ntemplate_y_size=5\nvt_shift_match=2\nvt_step_match=1\n";
}

std::string base_args(const TempDir& dir) {
  return "run --no-progress --no-plots --config " + dir.str("config.txt") + " --images " +
         dir.str("rgb") + " --frontend semantic --detector file --detections " +
         dir.str("boxes.csv") + " --hfov 90 --out " + dir.str("out");
}

}  // namespace

TEST(SemanticRunCli, DetectionsWithDepthBecomeRangedObjects) {
  TempDir dir;
  write_sequence(dir, 4);
  const CommandResult r = run_cli(base_args(dir) + " --depth " + dir.str("depth"), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(dir.str("out/experience_map.json"));
  const nlohmann::json map = nlohmann::json::parse(in);
  const nlohmann::json& objects = map.at("objects");
  ASSERT_EQ(objects.size(), 3u);
  EXPECT_EQ(objects[0]["label"], "chair");
  EXPECT_EQ(objects[0]["frame"], 1);
  ASSERT_TRUE(objects[0]["has_range"].get<bool>());
  // f = 80 px (hfov 90, 160 wide); centroid 30 px right of centre at 1.5 m: x = 0.5625 m.
  EXPECT_NEAR(objects[0]["range"].get<double>(), std::hypot(0.5625, 1.5), 1e-9);
  EXPECT_NEAR(objects[0]["bearing"].get<double>(), std::atan2(-0.5625, 1.5), 1e-9);
  EXPECT_EQ(objects[2]["label"], "person");
  EXPECT_EQ(objects[2]["frame"], 3);
}

TEST(SemanticRunCli, WithoutDepthObjectsAreBearings) {
  TempDir dir;
  write_sequence(dir, 0);
  const CommandResult r = run_cli(base_args(dir), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(dir.str("out/experience_map.json"));
  const nlohmann::json objects = nlohmann::json::parse(in).at("objects");
  ASSERT_EQ(objects.size(), 3u);
  EXPECT_FALSE(objects[0]["has_range"].get<bool>());
  EXPECT_NEAR(objects[0]["bearing"].get<double>(), std::atan((80.0 - 110.0) / 80.0), 1e-9);
}

TEST(SemanticRunCli, ShortDepthFolderAndBadDetectionsAreNamed) {
  TempDir dir;
  write_sequence(dir, 2);
  CommandResult r = run_cli(base_args(dir) + " --depth " + dir.str("depth"), dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("has 2 images but frame 2 needs one"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "summary.json"));
  std::ofstream(dir.str("boxes.csv")) << "frame,label,x,y,width,height\n1,chair,110,50,-3,20\n";
  r = run_cli(base_args(dir), dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("line 2: width and height"), std::string::npos) << r.err;
}
