// `ratslam run --bag run.db3` end to end: the generated demo route written into a ROS 2 bag
// (rosbag2's SQLite schema, CDR messages, lossless PNG frames, odometry stamped with the frames)
// must give exactly the run that the same frames and odometry give as an image folder plus CSV;
// a bad bag fails with one line naming the problem and leaves no outputs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "io/frame_source.hpp"
#include "io/odometry_csv.hpp"
#include "support/bag_cli_support.hpp"
#include "support/cdr_writer.hpp"
#include "support/cli_runner.hpp"
#include "support/rosbag2_writer.hpp"
#include "support/temp_dir.hpp"
#include "synth/demo_route.hpp"

namespace ratslam {
namespace {

using test::CommandResult;
using test::error_lines;
using test::nanoseconds;
using test::read_file;
using test::run_cli;
using test::TempDir;

bool holds_no_files(const std::string& folder) {
  if (!std::filesystem::exists(folder)) return true;
  return std::filesystem::is_empty(folder);
}

class RunRosbag2Cli : public ::testing::Test {
 protected:
  // Two laps of 60 frames: enough for the second lap to recognise the first and close loops.
  static void SetUpTestSuite() {
    dir_ = new TempDir("ratslam_rosbag2_cli");
    const test::BagDemoRoute route = test::make_bag_demo_route(*dir_);
    image_dir_ = route.image_dir;
    const std::vector<std::string>& images = route.images;
    const std::vector<OdometrySample>& rows = route.rows;
    ASSERT_EQ(images.size(), rows.size());
    frames_ = images.size();

    // Odometry message i is stamped with frame i. The CSV for the comparison run holds the
    // stamps as the bag stores them (sec + nanosec).
    std::ofstream csv = test::open_comparison_odometry_csv(dir_->str("odometry.csv"));
    test::Rosbag2Writer bag(dir_->str("demo.db3"));
    const std::int64_t camera =
        bag.topic("/demo/camera/image/compressed", "sensor_msgs/msg/CompressedImage");
    const std::int64_t odom = bag.topic("/demo/odom", "nav_msgs/msg/Odometry");
    bag.topic("/demo/imu", "sensor_msgs/msg/Imu");  // a topic the run does not read
    SqliteTransaction transaction(bag.database());
    for (std::size_t i = 0; i < images.size(); ++i) {
      const double stamp = test::bag_stamp(rows[i]);
      RosCompressedImage image;
      image.header = test::ros2_stamped(stamp);
      image.format = "png";
      const std::string bytes = read_file(images[i]);
      image.data.assign(bytes.begin(), bytes.end());
      bag.write(camera, nanoseconds(stamp), test::cdr_compressed_image(image));
      RosOdometry odometry;
      odometry.header = image.header;
      odometry.linear.x = rows[i].vtrans;
      odometry.angular.z = rows[i].vrot;
      bag.write(odom, nanoseconds(stamp), test::cdr_odometry(odometry));
      csv << image.header.stamp.seconds() << ',' << rows[i].vtrans << ',' << rows[i].vrot << '\n';
    }
    transaction.commit();
  }

  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }

  static TempDir* dir_;
  static std::string image_dir_;
  static std::size_t frames_;
};
TempDir* RunRosbag2Cli::dir_ = nullptr;
std::string RunRosbag2Cli::image_dir_;
std::size_t RunRosbag2Cli::frames_ = 0;

TEST_F(RunRosbag2Cli, Db3RunEqualsTheImageFolderAndCsvRun) {
  test::expect_bag_run_equals_folder_run(*dir_, dir_->str("demo.db3"), image_dir_,
                                         dir_->str("odometry.csv"), frames_);
}

TEST_F(RunRosbag2Cli, ABagFolderRunsAsItsDb3AndVisualOdometryMatchesTheFolderRun) {
  std::filesystem::create_directories(dir_->str("bag_folder"));
  std::filesystem::copy_file(dir_->str("demo.db3"), dir_->str("bag_folder/bag_folder_0.db3"));
  std::ofstream(dir_->str("bag_folder/metadata.yaml")) << "rosbag2_bagfile_information:\n";
  test::expect_visual_odometry_bag_run_equals_folder_run(*dir_, dir_->str("bag_folder"), image_dir_,
                                                         "folder_vo");
}

TEST_F(RunRosbag2Cli, AWrongTopicRootListsTheTopicsPresentInOneLine) {
  const CommandResult wrong =
      run_cli("run --preset demo --no-progress --bag " + dir_->str("demo.db3") +
                  " --topic-root other --out " + dir_->str("wrong_out"),
              *dir_);
  EXPECT_NE(wrong.status, 0);
  const std::vector<std::string> lines = error_lines(wrong.err);
  ASSERT_EQ(lines.size(), 1u) << wrong.err;
  EXPECT_NE(lines[0].find("no image topic /other/camera/image/compressed"), std::string::npos);
  EXPECT_NE(lines[0].find("its topics: /demo/camera/image/compressed "
                          "(sensor_msgs/msg/CompressedImage), /demo/imu (sensor_msgs/msg/Imu), "
                          "/demo/odom (nav_msgs/msg/Odometry)"),
            std::string::npos)
      << lines[0];
  EXPECT_TRUE(holds_no_files(dir_->str("wrong_out")));
}

TEST_F(RunRosbag2Cli, BadBagsFailInOneLineAndLeaveNoOutputs) {
  // A .db3 without the messages table.
  const std::string no_table = dir_->str("no_table.db3");
  {
    SqliteDatabase db(no_table, SqliteDatabase::Mode::kCreate);
    db.exec(
        "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT, type TEXT,"
        " serialization_format TEXT, offered_qos_profiles TEXT)");
  }
  // The demo bag with its 31st frame cut short.
  const std::string truncated = dir_->str("truncated.db3");
  std::filesystem::copy_file(dir_->str("demo.db3"), truncated);
  {
    SqliteDatabase db(truncated, SqliteDatabase::Mode::kReadWrite);
    db.exec(
        "UPDATE messages SET data = substr(data, 1, 40) WHERE id = (SELECT id FROM messages"
        " WHERE topic_id = 1 ORDER BY timestamp LIMIT 1 OFFSET 30)");
  }
  // The demo bag with its image topic's type changed to one the reader does not know.
  const std::string unknown_type = dir_->str("unknown_type.db3");
  std::filesystem::copy_file(dir_->str("demo.db3"), unknown_type);
  {
    SqliteDatabase db(unknown_type, SqliteDatabase::Mode::kReadWrite);
    db.exec("UPDATE topics SET type = 'sensor_msgs/msg/Foo' WHERE id = 1");
  }
  // The demo bag with frame 40 received last: after 119 frames its header stamp goes back.
  const std::string out_of_order = dir_->str("out_of_order.db3");
  std::filesystem::copy_file(dir_->str("demo.db3"), out_of_order);
  {
    SqliteDatabase db(out_of_order, SqliteDatabase::Mode::kReadWrite);
    db.exec(
        "UPDATE messages SET timestamp = 9000000000000000000 WHERE id = (SELECT id FROM"
        " messages WHERE topic_id = 1 ORDER BY timestamp LIMIT 1 OFFSET 40)");
  }
  const std::vector<std::pair<std::string, std::string>> cases = {
      {no_table, "has no table 'messages'"},
      {truncated, "demo/camera/image/compressed#30: sensor_msgs/msg/CompressedImage: truncated"},
      {unknown_type,
       "topic /demo/camera/image/compressed holds sensor_msgs/msg/Foo, expected "
       "sensor_msgs/msg/CompressedImage"},
      {out_of_order, "demo/camera/image/compressed#119: stamped"},
  };
  for (const auto& [bag, needle] : cases) {
    SCOPED_TRACE(bag);
    const std::string out = dir_->str("bad_out");
    const CommandResult r =
        run_cli("run --preset demo --no-progress --bag " + bag + " --out " + out, *dir_);
    EXPECT_NE(r.status, 0);
    const std::vector<std::string> lines = error_lines(r.err);
    ASSERT_EQ(lines.size(), 1u) << r.err;
    EXPECT_NE(lines[0].find(needle), std::string::npos) << lines[0];
    EXPECT_NE(lines[0].find(bag), std::string::npos) << lines[0];
    EXPECT_TRUE(holds_no_files(out)) << r.err;
  }
}

}  // namespace
}  // namespace ratslam
