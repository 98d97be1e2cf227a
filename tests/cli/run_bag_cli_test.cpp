// `ratslam run --bag` end to end: the generated demo route written into a ROS 1 bag (lossless PNG
// frames, odometry stamped with the frames) must give exactly the run that the same frames and
// odometry give as an image folder plus CSV.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/frame_source.hpp"
#include "io/odometry_csv.hpp"
#include "support/bag_cli_support.hpp"
#include "support/bag_writer.hpp"
#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"
#include "synth/demo_route.hpp"

namespace ratslam {
namespace {

using test::CommandResult;
using test::read_file;
using test::run_cli;
using test::TempDir;

class RunBagCli : public ::testing::Test {
 protected:
  // Two laps of 60 frames: enough for the second lap to recognise the first and close loops.
  // Made once for the suite: demo.bag (images + odometry), camera.bag (images only),
  // odometry.csv and the route's image folder.
  static void SetUpTestSuite() {
    dir_ = new TempDir("ratslam_bag_cli");
    const test::BagDemoRoute route = test::make_bag_demo_route(*dir_);
    image_dir_ = route.image_dir;
    const std::vector<std::string>& images = route.images;
    const std::vector<OdometrySample>& rows = route.rows;
    ASSERT_EQ(images.size(), rows.size());
    frames_ = images.size();

    // Odometry message i is stamped with frame i, so frame i's interval is exactly message i's.
    // The CSV for the comparison run holds the stamps as the bag stores them (nanoseconds).
    std::ofstream csv = test::open_comparison_odometry_csv(dir_->str("odometry.csv"));
    rosbag::Bag bag(dir_->str("demo.bag"), rosbag::bagmode::Write);
    rosbag::Bag camera_only(dir_->str("camera.bag"), rosbag::bagmode::Write);
    for (std::size_t i = 0; i < images.size(); ++i) {
      const double stamp = test::bag_stamp(rows[i]);
      sensor_msgs::CompressedImage image;
      image.header = test::stamped(stamp);
      image.format = "png";
      const std::string bytes = read_file(images[i]);
      image.data.assign(bytes.begin(), bytes.end());
      test::write(bag, "/demo/camera/image/compressed", image);
      test::write(camera_only, "/demo/camera/image/compressed", image);
      test::write(bag, "/demo/odom", test::odometry(stamp, rows[i].vtrans, rows[i].vrot));
      csv << image.header.stamp.toSec() << ',' << rows[i].vtrans << ',' << rows[i].vrot << '\n';
    }
  }

  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }

  static TempDir* dir_;
  static std::string image_dir_;
  static std::size_t frames_;
};
TempDir* RunBagCli::dir_ = nullptr;
std::string RunBagCli::image_dir_;
std::size_t RunBagCli::frames_ = 0;

TEST_F(RunBagCli, BagRunEqualsTheImageFolderAndCsvRun) {
  test::expect_bag_run_equals_folder_run(*dir_, dir_->str("demo.bag"), image_dir_,
                                         dir_->str("odometry.csv"), frames_);
}

TEST_F(RunBagCli, TopicRootOptionOverridesTheConfigAndAWrongRootIsNamed) {
  const CommandResult wrong =
      run_cli("run --preset demo --no-progress --bag " + dir_->str("demo.bag") +
                  " --topic-root other --out " + dir_->str("wrong_out"),
              *dir_);
  EXPECT_NE(wrong.status, 0);
  EXPECT_NE(wrong.err.find("no image topic /other/camera/image/compressed"), std::string::npos)
      << wrong.err;
  EXPECT_NE(wrong.err.find("/demo/odom"), std::string::npos) << wrong.err;
  EXPECT_FALSE(std::filesystem::exists(dir_->str("wrong_out/frames.csv")));

  // The gardens_point preset's topic_root is "gardens_point"; --topic-root demo finds the topics.
  const CommandResult given =
      run_cli("run --preset gardens_point --no-progress --no-plots --bag " + dir_->str("demo.bag") +
                  " --topic-root /demo/ --out " + dir_->str("given_out"),
              *dir_);
  EXPECT_EQ(given.status, 0) << given.err;
  EXPECT_TRUE(std::filesystem::exists(dir_->str("given_out/summary.json")));
}

TEST_F(RunBagCli, CameraOnlyBagRunsWithVisualOdometryAndOtherwiseNamesTheMissingTopic) {
  const CommandResult refused =
      run_cli("run --preset demo --no-progress --bag " + dir_->str("camera.bag") + " --out " +
                  dir_->str("camera_refused"),
              *dir_);
  EXPECT_NE(refused.status, 0);
  EXPECT_NE(refused.err.find("no odometry topic /demo/odom"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("visual odometry"), std::string::npos) << refused.err;

  test::expect_visual_odometry_bag_run_equals_folder_run(*dir_, dir_->str("camera.bag"), image_dir_,
                                                         "camera_vo");
}

TEST_F(RunBagCli, BagWithAnOdometryCsvIsRefused) {
  const CommandResult r =
      run_cli("run --preset demo --bag " + dir_->str("demo.bag") + " --odometry " +
                  dir_->str("odometry.csv") + " --out " + dir_->str("out"),
              *dir_);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--odometry"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace ratslam
