// Bad messages on the live topics of `ratslam run --ros2`: a wrong encoding, an image of another
// size, odometry time going backwards or not finite, payloads of the right type name but the
// wrong layout (or not plain CDR). Each kind gets one clear log line however often it comes, is
// counted in summary.json, and never stops the run; SIGTERM then ends it cleanly (exit 0, map
// store and outputs written). The bad messages are sent as raw CDR over Fast DDS (ros2/dds_node),
// so that they can be as wrong as a test needs. Loopback only, domain 22.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "ratslam_child.hpp"
#include "ros2/dds_node.hpp"
#include "ros2/ros2_messages.hpp"
#include "support/cdr_writer.hpp"
#include "support/temp_dir.hpp"

namespace ratslam {
namespace {

constexpr int kDomain = 22;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

RosImage mono_image(double seconds, int width, int height, const std::string& encoding = "mono8") {
  RosImage msg;
  msg.header = test::ros2_stamped(seconds);
  msg.width = static_cast<std::uint32_t>(width);
  msg.height = static_cast<std::uint32_t>(height);
  msg.encoding = encoding;
  msg.step = static_cast<std::uint32_t>(width);
  msg.data.resize(static_cast<std::size_t>(width * height));
  for (std::size_t i = 0; i < msg.data.size(); ++i)
    msg.data[i] = static_cast<std::uint8_t>((i * 7 + static_cast<std::size_t>(seconds * 10)) % 251);
  return msg;
}

RosOdometry odometry(double seconds, double vtrans, double vrot) {
  RosOdometry msg;
  msg.header = test::ros2_stamped(seconds, "odom");
  msg.linear.x = vtrans;
  msg.angular.z = vrot;
  msg.orientation[3] = 1.0;
  return msg;
}

TEST(Ros2BadInputTest, EachKindIsLoggedOnceCountedAndTheRunEndsCleanlyOnSigterm) {
  setenv("ROS_LOCALHOST_ONLY", "1", 1);
  test::TempDir dir("ratslam_ros2_bad_input");
  ros2::DdsNodeOptions options;
  options.domain = kDomain;
  options.localhost_only = true;
  options.name = "bad_input_test";
  ros2::DdsNode node(options);
  ros2::DdsNode::Writer& images = node.advertise("/camera/image", ros2::kImageDdsType, 4096);
  ros2::DdsNode::Writer& odom = node.advertise("/odom", ros2::kOdometryDdsType, 1024);
  int poses = 0;
  node.subscribe("/ratslam/pose", ros2::kPoseStampedDdsType, false,
                 [&poses](const std::vector<std::uint8_t>&) { ++poses; });

  test::RatslamChild run({"run", "--preset", "demo", "--ros2", "--domain", std::to_string(kDomain),
                          "--topic-root", "/", "--queue", "100", "--map", dir.str("map.db"),
                          "--out", dir.str("out"), "--no-plots", "--no-progress"},
                         dir.str("stderr.txt"));
  for (int i = 0; i < 1000 && (node.matched_readers("/camera/image") == 0 ||
                               node.matched_readers("/odom") == 0);
       ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GT(node.matched_readers("/camera/image"), 0) << run.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the run's pose writer too

  const auto pause = [] { std::this_thread::sleep_for(std::chrono::milliseconds(100)); };
  // Good odometry 10.0 .. 12.0 s, then the first good image fixes the run's size (64 x 32).
  for (int k = 0; k <= 20; ++k) odom.write(test::cdr_odometry(odometry(10.0 + 0.1 * k, 1.0, 0.1)));
  images.write(test::cdr_image(mono_image(10.05, 64, 32)));
  pause();
  for (int twice = 0; twice < 2; ++twice) {
    images.write(test::cdr_image(mono_image(10.1 + 0.01 * twice, 64, 32, "yuv422")));
    images.write(test::cdr_image(mono_image(10.2 + 0.01 * twice, 32, 16)));
    odom.write(test::cdr_odometry(odometry(5.0, 1.0, 0.0)));  // time going backwards
    // Not plain CDR: an XCDR2 encapsulation header.
    std::vector<std::uint8_t> xcdr2 = test::cdr_image(mono_image(10.4, 64, 32));
    xcdr2[1] = 0x07;
    images.write(xcdr2);
    // The right type name, another layout: an Odometry's bytes on the image topic.
    images.write(test::cdr_odometry(odometry(10.3, 1.0, 0.0)));
  }
  pause();
  for (int k = 1; k <= 7; ++k) images.write(test::cdr_image(mono_image(10.05 + 0.2 * k, 64, 32)));
  for (int i = 0; i < 500 && poses < 8; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(poses, 8) << run.err();
  run.terminate();
  ASSERT_EQ(run.wait(std::chrono::seconds(120)), 0) << run.err();  // ASan: slow

  const std::string err = run.err();
  EXPECT_EQ(count_of(err, "yuv422"), 1u) << err;
  EXPECT_EQ(count_of(err, "is 32x16"), 1u) << err;
  EXPECT_EQ(count_of(err, "time going backwards"), 1u) << err;
  EXPECT_EQ(count_of(err, "is not plain CDR"), 1u) << err;  // the first undecodable one logged
  EXPECT_EQ(count_of(err, "stop requested after 8 frames"), 1u) << err;
  const nlohmann::json summary = nlohmann::json::parse(read_text(dir.str("out/summary.json")));
  EXPECT_EQ(summary["frames"], 8);
  const nlohmann::json& live = summary["live_input"];
  EXPECT_EQ(live["processed_frames"], 8);
  EXPECT_EQ(live["dropped_frames"], 0);
  EXPECT_EQ(live["refused_image_encoding"], 2);
  EXPECT_EQ(live["refused_image_size"], 2);
  EXPECT_EQ(live["refused_odometry_backwards"], 2);
  EXPECT_EQ(live["refused_undecodable"], 4);
  EXPECT_TRUE(std::filesystem::exists(dir.str("out/frames.csv")));
  EXPECT_TRUE(std::filesystem::exists(dir.str("map.db")));
}

}  // namespace
}  // namespace ratslam
