// Rosbag2Sequence on ROS 2 bags written here table by table in rosbag2's SQLite schema, with the
// messages serialised by Fast CDR: pixels, stamps and paired odometry read back exactly; a bag
// folder is read through its .db3; a missing table, a mistyped or missing topic, a truncated
// payload and out-of-order stamps are errors that name the problem.
#include "io/rosbag2_source.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "support/bag_test_support.hpp"
#include "support/cdr_writer.hpp"
#include "support/expect_error.hpp"
#include "support/rosbag2_writer.hpp"
#include "support/temp_dir.hpp"

namespace ratslam {
namespace {

using test::CdrByteOrder;
using test::expect_png_frames_paired_with_odometry;
using test::expect_raw_frames_decoded_to_grey_and_bgr;
using test::fill_raw_image;
using test::nanoseconds;
using test::random_image;
using test::read_all;
using test::Rosbag2Writer;
using test::same_pixels;
using test::TempDir;

std::vector<std::uint8_t> png_message(double stamp, const cv::Mat& image,
                                      CdrByteOrder order = CdrByteOrder::kLittle) {
  RosCompressedImage msg;
  msg.header = test::ros2_stamped(stamp);
  msg.format = "png";
  cv::imencode(".png", image, msg.data);
  return test::cdr_compressed_image(msg, order);
}

// An 8-bit image whose channels are already in `encoding`'s order; `padding` bytes end each row.
std::vector<std::uint8_t> raw_message(double stamp, const cv::Mat& image,
                                      const std::string& encoding, int padding = 0) {
  RosImage msg;
  msg.header = test::ros2_stamped(stamp);
  fill_raw_image(msg, image, encoding, padding);
  return test::cdr_image(msg);
}

std::vector<std::uint8_t> odometry_message(double stamp, double vtrans, double vrot,
                                           CdrByteOrder order = CdrByteOrder::kLittle) {
  RosOdometry msg;
  msg.header = test::ros2_stamped(stamp, "odom");
  msg.child_frame_id = "base_link";
  msg.linear = {vtrans, 99.0, 0.0};  // fields the reader must ignore hold something else
  msg.angular = {-99.0, 0.0, vrot};
  msg.position = {12.0, 0.0, 0.0};
  return test::cdr_odometry(msg, order);
}

// Odometry every 0.5 s from 1.0 to 4.0 s: message k at 1 + 0.5k with (k m/s, -k/10 rad/s).
void write_odometry(Rosbag2Writer& bag, const std::string& topic = "/irat_red/odom",
                    CdrByteOrder order = CdrByteOrder::kLittle) {
  const std::int64_t id = bag.topic(topic, "nav_msgs/msg/Odometry");
  for (int k = 0; k <= 6; ++k) {
    const double t = 1.0 + 0.5 * k;
    bag.write(id, nanoseconds(t), odometry_message(t, k, -k / 10.0, order));
  }
}

TEST(Rosbag2Sequence, CompressedPngFramesComeBackExactlyWithPairedOdometry) {
  TempDir dir;
  const std::string path = dir.str("png.db3");
  const cv::Mat grey = random_image(CV_8UC1, 1), colour = random_image(CV_8UC3, 2);
  {
    Rosbag2Writer bag(path);
    const std::int64_t camera =
        bag.topic("/irat_red/camera/image/compressed", "sensor_msgs/msg/CompressedImage");
    write_odometry(bag);
    for (const auto& [t, image] : std::vector<std::pair<double, cv::Mat>>{
             {0.5, colour}, {1.25, grey}, {2.0, colour}, {2.75, colour}, {4.5, grey}})
      bag.write(camera, nanoseconds(t), png_message(t, image));
  }
  Rosbag2Sequence bag(path, "irat_red");
  expect_png_frames_paired_with_odometry(bag, path, grey, colour);
}

TEST(Rosbag2Sequence, RawMono8Bgr8AndRgb8InBothByteOrdersDecodeToGreyAndBgr) {
  TempDir dir;
  const std::string path = dir.str("raw.db3");
  const cv::Mat grey = random_image(CV_8UC1, 3), bgr = random_image(CV_8UC3, 4);
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  {
    Rosbag2Writer bag(path);
    write_odometry(bag, "/stlucia/odom", CdrByteOrder::kBig);
    const std::int64_t camera = bag.topic("/stlucia/camera/image", "sensor_msgs/msg/Image");
    bag.write(camera, nanoseconds(1.5), raw_message(1.5, grey, "mono8"));
    bag.write(camera, nanoseconds(2.0), raw_message(2.0, grey, "mono8", /*padding=*/3));
    bag.write(camera, nanoseconds(2.5), raw_message(2.5, bgr, "bgr8"));
    bag.write(camera, nanoseconds(3.0), raw_message(3.0, rgb, "rgb8"));
    bag.write(camera, nanoseconds(3.5), raw_message(3.5, rgb, "rgb8", /*padding=*/5));
  }
  // The odometry is big-endian CDR, the frames little-endian.
  Rosbag2Sequence bag(path, "/stlucia/");
  expect_raw_frames_decoded_to_grey_and_bgr(bag, grey, bgr);
}

TEST(Rosbag2Sequence, MessagesAreReadInReceiveOrderNotInsertionOrder) {
  TempDir dir;
  const std::string path = dir.str("order.db3");
  const cv::Mat a = random_image(CV_8UC1, 5), b = random_image(CV_8UC1, 6);
  {
    Rosbag2Writer bag(path);
    write_odometry(bag);
    const std::int64_t camera =
        bag.topic("/irat_red/camera/image/compressed", "sensor_msgs/msg/CompressedImage");
    bag.write(camera, nanoseconds(2.0), png_message(2.0, b));  // inserted first, received later
    bag.write(camera, nanoseconds(1.5), png_message(1.5, a));
  }
  Rosbag2Sequence bag(path, "irat_red");
  std::vector<double> stamps;
  const std::vector<Frame> frames = read_all(bag, nullptr, &stamps);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_TRUE(same_pixels(frames[0].image, a));
  EXPECT_EQ(stamps, (std::vector<double>{1.5, 2.0}));
}

TEST(Rosbag2Sequence, PrefersCompressedImagesAndIgnoresTheOdometryWhenAskedTo) {
  TempDir dir;
  const std::string path = dir.str("both.db3");
  const cv::Mat a = random_image(CV_8UC1, 7), b = random_image(CV_8UC1, 8);
  {
    Rosbag2Writer bag(path);
    const std::int64_t raw = bag.topic("/demo/camera/image", "sensor_msgs/msg/Image");
    const std::int64_t png =
        bag.topic("/demo/camera/image/compressed", "sensor_msgs/msg/CompressedImage");
    for (double t : {0.5, 1.0, 1.75}) {
      bag.write(raw, nanoseconds(t), raw_message(t, a, "mono8"));
      bag.write(png, nanoseconds(t), png_message(t, b));
    }
  }
  Rosbag2Sequence bag(path, "demo", OdometryTopic::kIgnore);
  EXPECT_TRUE(bag.compressed());
  std::vector<Motion> motions;
  const std::vector<Frame> frames = read_all(bag, &motions);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_TRUE(same_pixels(frames[0].image, b));
  EXPECT_EQ(bag.odometry_messages(), 0u);
  EXPECT_EQ(motions[1].dt, 0.5);
  EXPECT_EQ(motions[2].dt, 0.75);
  EXPECT_EQ(motions[2].vtrans, 0.0);
}

TEST(Rosbag2Sequence, ABagFolderIsReadThroughItsOneDb3) {
  TempDir dir;
  std::filesystem::create_directories(dir.str("run"));
  std::ofstream(dir.str("run/metadata.yaml")) << "rosbag2_bagfile_information:\n  version: 5\n";
  const cv::Mat image = random_image(CV_8UC3, 9);
  {
    Rosbag2Writer bag(dir.str("run/run_0.db3"));
    write_odometry(bag);
    const std::int64_t camera =
        bag.topic("/irat_red/camera/image/compressed", "sensor_msgs/msg/CompressedImage");
    bag.write(camera, nanoseconds(1.5), png_message(1.5, image));
  }
  EXPECT_TRUE(is_rosbag2(dir.str("run")));
  Rosbag2Sequence bag(dir.str("run"), "irat_red");
  EXPECT_EQ(bag.database_path(), dir.str("run/run_0.db3"));
  const std::vector<Frame> frames = read_all(bag);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(same_pixels(frames[0].image, image));

  // Split bags and MCAP storage are named as not supported.
  { Rosbag2Writer second(dir.str("run/run_1.db3")); }
  EXPECT_ERROR_MENTIONING(InputError, Rosbag2Sequence(dir.str("run"), "irat_red"),
                          {"2 .db3 files", "split bag", "not supported"});
  std::filesystem::create_directories(dir.str("mcap"));
  std::ofstream(dir.str("mcap/mcap_0.mcap")) << "\x89MCAP0\r\n";
  EXPECT_ERROR_MENTIONING(InputError, Rosbag2Sequence(dir.str("mcap"), "irat_red"),
                          {"mcap_0.mcap", "MCAP", "not supported"});
  EXPECT_ERROR_MENTIONING(InputError, Rosbag2Sequence(dir.str("mcap/mcap_0.mcap"), "irat_red"),
                          {"MCAP", "not supported"});
}

TEST(Rosbag2Sequence, SqliteFilesAreRosbag2AndRos1BagsAreNot) {
  TempDir dir;
  { Rosbag2Writer bag(dir.str("no_extension")); }
  std::ofstream(dir.str("ros1.bag")) << "#ROSBAG V2.0\n";
  EXPECT_TRUE(is_rosbag2(dir.str("no_extension")));
  EXPECT_TRUE(is_rosbag2(dir.str("missing.db3")));
  EXPECT_FALSE(is_rosbag2(dir.str("ros1.bag")));
  EXPECT_FALSE(is_rosbag2(dir.str("missing.bag")));
}

TEST(Rosbag2Sequence, AMissingTableOrColumnIsNamed) {
  TempDir dir;
  const std::string path = dir.str("no_messages.db3");
  {
    SqliteDatabase db(path, SqliteDatabase::Mode::kCreate);
    db.exec(
        "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT, type TEXT,"
        " serialization_format TEXT, offered_qos_profiles TEXT)");
  }
  EXPECT_ERROR_MENTIONING(
      InputError, Rosbag2Sequence(path, "irat_red"),
      {"ROS 2 bag '" + path + "'", "no table 'messages'", "its tables: topics"});
  const std::string old = dir.str("no_column.db3");
  {
    SqliteDatabase db(old, SqliteDatabase::Mode::kCreate);
    db.exec(
        "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT, type TEXT);"
        "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER, timestamp INTEGER,"
        " data BLOB)");
  }
  EXPECT_ERROR_MENTIONING(InputError, Rosbag2Sequence(old, "irat_red"),
                          {"cannot read its topics table", "serialization_format"});
}

TEST(Rosbag2Sequence, MissingOrCorruptFilesAreNamed) {
  TempDir dir;
  EXPECT_ERROR_MENTIONING(InputError, Rosbag2Sequence(dir.str("none.db3"), "irat_red"),
                          {"cannot open ROS 2 bag", "none.db3", "no such file"});
  std::ofstream(dir.str("text.db3")) << "this is not a database, only some text in a file\n";
  EXPECT_ERROR_MENTIONING(InputError, Rosbag2Sequence(dir.str("text.db3"), "irat_red"),
                          {"text.db3", "is not an SQLite database"});
  std::filesystem::create_directories(dir.str("empty"));
  EXPECT_ERROR_MENTIONING(InputError, Rosbag2Sequence(dir.str("empty"), "irat_red"),
                          {"empty", "holds no .db3 file"});
}

TEST(Rosbag2Sequence, MissingTopicsAreNamedWithTheTopicsTheBagHas) {
  TempDir dir;
  const std::string path = dir.str("no_images.db3");
  {
    Rosbag2Writer bag(path);
    write_odometry(bag);
    bag.topic("/irat_red/imu", "sensor_msgs/msg/Imu");
  }
  EXPECT_ERROR_MENTIONING(InputError, Rosbag2Sequence(path, "irat_red"),
                          {path,
                           "no image topic /irat_red/camera/image/compressed or "
                           "/irat_red/camera/image",
                           "its topics: /irat_red/imu (sensor_msgs/msg/Imu), "
                           "/irat_red/odom (nav_msgs/msg/Odometry)"});
  const std::string camera_only = dir.str("camera.db3");
  {
    Rosbag2Writer bag(camera_only);
    bag.topic("/irat_red/camera/image", "sensor_msgs/msg/Image");
  }
  EXPECT_ERROR_MENTIONING(InputError, Rosbag2Sequence(camera_only, "irat_red"),
                          {"no odometry topic /irat_red/odom", "visual odometry",
                           "/irat_red/camera/image (sensor_msgs/msg/Image)"});
}

TEST(Rosbag2Sequence, AnUnknownMessageTypeOrSerialisationOnAChosenTopicIsNamed) {
  TempDir dir;
  const std::string path = dir.str("types.db3");
  {
    Rosbag2Writer bag(path);
    bag.topic("/irat_red/odom", "geometry_msgs/msg/TwistStamped");
    bag.topic("/irat_red/camera/image/compressed", "sensor_msgs/msg/CompressedImage");
  }
  EXPECT_ERROR_MENTIONING(
      InputError, Rosbag2Sequence(path, "irat_red"),
      {"/irat_red/odom holds geometry_msgs/msg/TwistStamped", "expected nav_msgs/msg/Odometry"});
  const std::string yaml = dir.str("yaml.db3");
  {
    Rosbag2Writer bag(yaml);
    write_odometry(bag);
    bag.topic("/irat_red/camera/image", "sensor_msgs/msg/Image", "yaml");
  }
  EXPECT_ERROR_MENTIONING(InputError, Rosbag2Sequence(yaml, "irat_red"),
                          {"/irat_red/camera/image is serialised as 'yaml'", "expected cdr"});
}

TEST(Rosbag2Sequence, ATruncatedPayloadIsNamedWithItsMessage) {
  TempDir dir;
  const std::string path = dir.str("truncated.db3");
  {
    Rosbag2Writer bag(path);
    write_odometry(bag);
    const std::int64_t camera =
        bag.topic("/irat_red/camera/image/compressed", "sensor_msgs/msg/CompressedImage");
    const cv::Mat image = random_image(CV_8UC1, 10);
    bag.write(camera, nanoseconds(1.5), png_message(1.5, image));
    std::vector<std::uint8_t> cut = png_message(2.0, image);
    cut.resize(cut.size() - 10);
    bag.write(camera, nanoseconds(2.0), cut);
  }
  Rosbag2Sequence bag(path, "irat_red");
  Frame frame;
  ASSERT_TRUE(bag.next(frame));
  EXPECT_ERROR_MENTIONING(InputError, bag.next(frame),
                          {path + ":/irat_red/camera/image/compressed#1",
                           "sensor_msgs/msg/CompressedImage", "truncated"});

  // A truncated odometry message fails the opening, naming its index.
  const std::string odom = dir.str("odom.db3");
  {
    Rosbag2Writer bag(odom);
    const std::int64_t id = bag.topic("/irat_red/odom", "nav_msgs/msg/Odometry");
    bag.write(id, nanoseconds(1.0), odometry_message(1.0, 0, 0));
    bag.write(id, nanoseconds(1.5), {0x00, 0x01, 0x00, 0x00, 0x01});
    bag.topic("/irat_red/camera/image", "sensor_msgs/msg/Image");
  }
  EXPECT_ERROR_MENTIONING(InputError, Rosbag2Sequence(odom, "irat_red"),
                          {odom + ":/irat_red/odom#1", "nav_msgs/msg/Odometry", "truncated"});
}

TEST(Rosbag2Sequence, OutOfOrderStampsAreNamed) {
  TempDir dir;
  const std::string images = dir.str("images.db3"), odom = dir.str("odom.db3");
  const cv::Mat image = random_image(CV_8UC1, 11);
  {
    Rosbag2Writer bag(images);
    write_odometry(bag);
    const std::int64_t camera =
        bag.topic("/irat_red/camera/image/compressed", "sensor_msgs/msg/CompressedImage");
    // Receive times in order, header stamps not: the reader goes by the header stamps.
    bag.write(camera, nanoseconds(1.5), png_message(1.5, image));
    bag.write(camera, nanoseconds(2.0), png_message(2.0, image));
    bag.write(camera, nanoseconds(2.5), png_message(1.75, image));
  }
  {
    Rosbag2Writer bag(odom);
    const std::int64_t id = bag.topic("/irat_red/odom", "nav_msgs/msg/Odometry");
    bag.write(id, nanoseconds(1.0), odometry_message(1.0, 0, 0));
    bag.write(id, nanoseconds(1.5), odometry_message(1.5, 0, 0));
    bag.write(id, nanoseconds(2.0), odometry_message(1.25, 0, 0));
    bag.topic("/irat_red/camera/image/compressed", "sensor_msgs/msg/CompressedImage");
  }
  Rosbag2Sequence bag(images, "irat_red");
  Frame frame;
  ASSERT_TRUE(bag.next(frame));
  ASSERT_TRUE(bag.next(frame));
  EXPECT_ERROR_MENTIONING(InputError, bag.next(frame),
                          {images + ":/irat_red/camera/image/compressed#2", "stamped 1.75",
                           "previous image's 2", "strictly increase"});
  EXPECT_ERROR_MENTIONING(InputError, Rosbag2Sequence(odom, "irat_red"),
                          {odom, "/irat_red/odom", "stamped 1.25", "strictly increase"});
}

TEST(Rosbag2Sequence, UnsupportedRawEncodingIsNamed) {
  TempDir dir;
  const std::string path = dir.str("bgra.db3");
  {
    Rosbag2Writer bag(path);
    write_odometry(bag);
    const std::int64_t camera = bag.topic("/irat_red/camera/image", "sensor_msgs/msg/Image");
    bag.write(camera, nanoseconds(1.5), raw_message(1.5, random_image(CV_8UC4, 12), "bgra8"));
  }
  Rosbag2Sequence bag(path, "irat_red");
  Frame frame;
  EXPECT_ERROR_MENTIONING(
      InputError, bag.next(frame),
      {path + ":/irat_red/camera/image#0", "encoding 'bgra8'", "mono8, bgr8, rgb8"});
}

}  // namespace
}  // namespace ratslam
