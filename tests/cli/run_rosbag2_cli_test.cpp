// `ratslam run --bag run.db3` end to end: the generated demo route written into a ROS 2 bag
// (rosbag2's SQLite schema, CDR messages, lossless PNG frames, odometry stamped with the frames)
// must give exactly the run that the same frames and odometry give as an image folder plus CSV;
// a bad bag fails with one line naming the problem and leaves no outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>

#include "io/frame_source.hpp"
#include "io/odometry_csv.hpp"
#include "support/cdr_writer.hpp"
#include "support/cli_runner.hpp"
#include "support/rosbag2_writer.hpp"
#include "support/temp_dir.hpp"
#include "synth/demo_route.hpp"

namespace ratslam {
namespace {

using test::CommandResult;
using test::nanoseconds;
using test::run_cli;
using test::TempDir;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The lines of stderr that report the failure ("ratslam: error: ...").
std::vector<std::string> error_lines(const std::string& err) {
  std::vector<std::string> lines;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);)
    if (line.find("error") != std::string::npos) lines.push_back(line);
  return lines;
}

bool holds_no_files(const std::string& folder) {
  if (!std::filesystem::exists(folder)) return true;
  return std::filesystem::is_empty(folder);
}

class RunRosbag2Cli : public ::testing::Test {
 protected:
  // Two laps of 60 frames: enough for the second lap to recognise the first and close loops.
  static void SetUpTestSuite() {
    dir_ = new TempDir("ratslam_rosbag2_cli");
    DemoRouteParams params;
    params.frames_per_lap = 60;
    const DemoRoute route = generate_demo_route(params, dir_->str("route"));
    image_dir_ = route.image_dir;
    const std::vector<std::string> images = list_image_folder(route.image_dir);
    const std::vector<OdometrySample> rows = load_odometry_csv(route.odometry_csv);
    ASSERT_EQ(images.size(), rows.size());
    frames_ = images.size();

    // Odometry message i is stamped with frame i. The CSV for the comparison run holds the
    // stamps as the bag stores them (sec + nanosec).
    std::ofstream csv(dir_->str("odometry.csv"));
    csv << "time,vtrans,vrot\n" << std::setprecision(std::numeric_limits<double>::max_digits10);
    test::Rosbag2Writer bag(dir_->str("demo.db3"));
    const std::int64_t camera =
        bag.topic("/demo/camera/image/compressed", "sensor_msgs/msg/CompressedImage");
    const std::int64_t odom = bag.topic("/demo/odom", "nav_msgs/msg/Odometry");
    bag.topic("/demo/imu", "sensor_msgs/msg/Imu");  // a topic the run does not read
    SqliteTransaction transaction(bag.database());
    for (std::size_t i = 0; i < images.size(); ++i) {
      const double stamp = 1000.0 + rows[i].time;  // a bag clock that does not start at 0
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
  const CommandResult bag_run =
      run_cli("run --preset demo --no-progress --bag " + dir_->str("demo.db3") + " --out " +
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

TEST_F(RunRosbag2Cli, ABagFolderRunsAsItsDb3AndVisualOdometryMatchesTheFolderRun) {
  std::filesystem::create_directories(dir_->str("bag_folder"));
  std::filesystem::copy_file(dir_->str("demo.db3"), dir_->str("bag_folder/bag_folder_0.db3"));
  std::ofstream(dir_->str("bag_folder/metadata.yaml")) << "rosbag2_bagfile_information:\n";
  const CommandResult vo =
      run_cli("run --preset demo --no-progress --no-plots --visual-odometry --bag " +
                  dir_->str("bag_folder") + " --out " + dir_->str("folder_vo"),
              *dir_);
  ASSERT_EQ(vo.status, 0) << vo.err;
  const CommandResult images = run_cli("run --preset demo --no-progress --no-plots --images " +
                                           image_dir_ + " --out " + dir_->str("images_vo"),
                                       *dir_);
  ASSERT_EQ(images.status, 0) << images.err;
  EXPECT_EQ(read_file(dir_->str("folder_vo/experiences.csv")),
            read_file(dir_->str("images_vo/experiences.csv")));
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
