// Bad sequence input through run_sequence and RatSlamSystem: an image that changes size within a
// traversal, NaN or negative time steps, an empty folder. Each is an error naming the problem,
// and a failed run leaves no complete-looking output.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>

#include "config/ini_config.hpp"
#include "io/frame_source.hpp"
#include "pipeline/sequence_runner.hpp"
#include "slam/system.hpp"
#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"

namespace ratslam {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

void write_images(const fs::path& folder, int first, int count, int width, int height) {
  fs::create_directories(folder);
  for (int i = first; i < first + count; ++i) {
    cv::Mat image(height, width, CV_8UC3);
    cv::randu(image, 0, 255);
    cv::imwrite((folder / ("img_" + std::to_string(100 + i) + ".png")).string(), image);
  }
}

SystemConfig small_config() {
  return parse_ini_config(
      "[ratslam]\ntemplate_x_size=20\ntemplate_y_size=5\nvt_shift_match=2\nvt_step_match=1\n",
      "small");
}

RunOptions quiet(const TempDir& dir) {
  RunOptions o;
  o.out_dir = dir.str("out");
  o.progress = false;
  o.plots = false;
  return o;
}

void expect_no_outputs(const TempDir& dir) {
  for (const char* name : {"frames.csv", "experience_map.json", "summary.json"})
    EXPECT_FALSE(fs::exists(dir.path() / "out" / name)) << name;
}

TEST(InputErrors, ImageSizeChangeWithinAFolderNamesTheImageAndBothSizes) {
  TempDir dir;
  write_images(dir.path() / "images", 0, 4, 160, 120);
  write_images(dir.path() / "images", 4, 1, 200, 100);  // img_104.png
  write_images(dir.path() / "images", 5, 2, 160, 120);
  SequenceInput in;
  in.image_folders = {dir.str("images")};
  EXPECT_ERROR_MENTIONING(InputError, run_sequence(small_config(), in, quiet(dir)),
                          {"img_104.png", "200x100", "160x120"});
  expect_no_outputs(dir);
}

TEST(InputErrors, AnotherSizeInTheNextFolderIsANewTraversal) {
  TempDir dir;
  write_images(dir.path() / "day", 0, 4, 160, 120);
  write_images(dir.path() / "night", 0, 4, 120, 80);
  SequenceInput in;
  in.image_folders = {dir.str("day"), dir.str("night")};
  EXPECT_EQ(run_sequence(small_config(), in, quiet(dir)).frames, 8u);
}

TEST(InputErrors, EmptyFolderIsNamed) {
  TempDir dir;
  fs::create_directories(dir.path() / "empty");
  std::ofstream(dir.path() / "empty" / "notes.txt") << "no images here\n";
  SequenceInput in;
  in.image_folders = {dir.str("empty")};
  EXPECT_ERROR_MENTIONING(InputError, run_sequence(small_config(), in, quiet(dir)),
                          {dir.str("empty"), "no images"});
  expect_no_outputs(dir);
}

TEST(InputErrors, OdometryWithNanOrTimeGoingBackIsNamedWithItsLine) {
  TempDir dir;
  write_images(dir.path() / "images", 0, 3, 160, 120);
  SequenceInput in;
  in.image_folders = {dir.str("images")};
  in.odometry_csv = dir.str("odo.csv");
  std::ofstream(in.odometry_csv) << "time,vtrans,vrot\n0,1,0\n0.1,nan,0\n0.2,1,0\n";
  EXPECT_ERROR_MENTIONING(std::runtime_error, run_sequence(small_config(), in, quiet(dir)),
                          {"odo.csv:3", "vtrans"});
  std::ofstream(in.odometry_csv) << "time,vtrans,vrot\n0,1,0\n0.2,1,0\n0.1,1,0\n";
  EXPECT_ERROR_MENTIONING(std::runtime_error, run_sequence(small_config(), in, quiet(dir)),
                          {"odo.csv:4", "negative time step"});
  expect_no_outputs(dir);
}

TEST(InputErrors, SystemRejectsNanAndNegativeTimeStepsNamingTheFrame) {
  RatSlamSystem system(small_config());
  cv::Mat image(120, 160, CV_8UC1, cv::Scalar(90));
  system.step(image, ChannelOrder::kBGR, {0.0, 0.0, 0.0});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_ERROR_MENTIONING(std::invalid_argument,
                          system.step(image, ChannelOrder::kBGR, {1.0, 0.0, nan}),
                          {"frame 1", "not finite"});
  EXPECT_ERROR_MENTIONING(std::invalid_argument,
                          system.step(image, ChannelOrder::kBGR, {nan, 0.0, 0.1}),
                          {"frame 1", "not finite"});
  EXPECT_ERROR_MENTIONING(std::invalid_argument,
                          system.step(image, ChannelOrder::kBGR, {1.0, 0.0, -0.1}),
                          {"frame 1", "negative time step"});
  // A rejected frame changes nothing: the next good frame is frame 1.
  EXPECT_EQ(system.step(image, ChannelOrder::kBGR, {1.0, 0.0, 0.1}).frame, 1u);
  EXPECT_ERROR_MENTIONING(std::invalid_argument,
                          system.localise(image, ChannelOrder::kBGR, {1.0, 0.0, -1.0}, 7),
                          {"frame 7", "negative time step"});
}

}  // namespace
}  // namespace ratslam
