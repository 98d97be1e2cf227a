// `ratslam run --bag` end to end: the generated demo route written into a ROS 1 bag (lossless PNG
// frames, odometry stamped with the frames) must give exactly the run that the same frames and
// odometry give as an image folder plus CSV.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>

#include "io/frame_source.hpp"
#include "io/odometry_csv.hpp"
#include "support/bag_writer.hpp"
#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"
#include "synth/demo_route.hpp"

namespace ratslam {
namespace {

using test::CommandResult;
using test::run_cli;
using test::TempDir;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class RunBagCli : public ::testing::Test {
 protected:
  // Two laps of 60 frames: enough for the second lap to recognise the first and close loops.
  // Made once for the suite: demo.bag (images + odometry), camera.bag (images only),
  // odometry.csv and the route's image folder.
  static void SetUpTestSuite() {
    dir_ = new TempDir("ratslam_bag_cli");
    DemoRouteParams params;
    params.frames_per_lap = 60;
    const DemoRoute route = generate_demo_route(params, dir_->str("route"));
    image_dir_ = route.image_dir;
    const std::vector<std::string> images = list_image_folder(route.image_dir);
    const std::vector<OdometrySample> rows = load_odometry_csv(route.odometry_csv);
    ASSERT_EQ(images.size(), rows.size());
    frames_ = images.size();

    // Odometry message i is stamped with frame i, so frame i's interval is exactly message i's.
    // The CSV for the comparison run holds the stamps as the bag stores them (nanoseconds).
    std::ofstream csv(dir_->str("odometry.csv"));
    csv << "time,vtrans,vrot\n" << std::setprecision(std::numeric_limits<double>::max_digits10);
    rosbag::Bag bag(dir_->str("demo.bag"), rosbag::bagmode::Write);
    rosbag::Bag camera_only(dir_->str("camera.bag"), rosbag::bagmode::Write);
    for (std::size_t i = 0; i < images.size(); ++i) {
      const double stamp = 1000.0 + rows[i].time;  // a bag clock that does not start at 0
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
  // The demo preset's topic_root is "demo": no --topic-root needed.
  const CommandResult bag_run =
      run_cli("run --preset demo --no-progress --bag " + dir_->str("demo.bag") + " --out " +
                  dir_->str("bag_out"),
              *dir_);
  ASSERT_EQ(bag_run.status, 0) << bag_run.err;
  EXPECT_NE(bag_run.err.find("/demo/camera/image/compressed"), std::string::npos) << bag_run.err;
  const CommandResult csv_run =
      run_cli("run --preset demo --no-progress --images " + image_dir_ + " --odometry " +
                  dir_->str("odometry.csv") + " --out " + dir_->str("csv_out"),
              *dir_);
  ASSERT_EQ(csv_run.status, 0) << csv_run.err;

  for (const char* name : {"frames.csv", "experiences.csv", "links.csv", "experience_map.json"})
    EXPECT_EQ(read_file(dir_->str(std::string("bag_out/") + name)),
              read_file(dir_->str(std::string("csv_out/") + name)))
        << name;
  // A run that did something: every frame, a map with loops closed.
  const std::string frames_csv = read_file(dir_->str("bag_out/frames.csv"));
  EXPECT_EQ(static_cast<std::size_t>(std::count(frames_csv.begin(), frames_csv.end(), '\n')),
            frames_ + 1);
  const std::string links = read_file(dir_->str("bag_out/links.csv"));
  EXPECT_GT(std::count(links.begin(), links.end(), '\n'), 60);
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

  const CommandResult vo =
      run_cli("run --preset demo --no-progress --no-plots --visual-odometry --bag " +
                  dir_->str("camera.bag") + " --out " + dir_->str("camera_vo"),
              *dir_);
  ASSERT_EQ(vo.status, 0) << vo.err;
  // Visual odometry on the same frames as an image folder gives the same run.
  const CommandResult folder = run_cli("run --preset demo --no-progress --no-plots --images " +
                                           image_dir_ + " --out " + dir_->str("folder_vo"),
                                       *dir_);
  ASSERT_EQ(folder.status, 0) << folder.err;
  EXPECT_EQ(read_file(dir_->str("camera_vo/experiences.csv")),
            read_file(dir_->str("folder_vo/experiences.csv")));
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
