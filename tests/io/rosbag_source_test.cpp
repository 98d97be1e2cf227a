// RosbagSequence on bags written here with rosbag_storage and the real message types: pixels,
// stamps and paired odometry read back exactly; missing topics, out-of-order stamps and unknown
// encodings are errors that name the problem.
#include "io/rosbag_source.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgproc.hpp>

#include "support/bag_test_support.hpp"
#include "support/bag_writer.hpp"
#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"

namespace ratslam {
namespace {

using test::compressed_image;
using test::expect_png_frames_paired_with_odometry;
using test::expect_raw_frames_decoded_to_grey_and_bgr;
using test::odometry;
using test::random_image;
using test::raw_image;
using test::read_all;
using test::same_pixels;
using test::TempDir;

// Odometry every 0.5 s from 1.0 to 4.0 s: message k at 1 + 0.5k with (k m/s, -k/10 rad/s).
void write_odometry(rosbag::Bag& bag, const std::string& topic = "/irat_red/odom") {
  for (int k = 0; k <= 6; ++k) test::write(bag, topic, odometry(1.0 + 0.5 * k, k, -k / 10.0));
}

TEST(RosbagTopics, RootsResolveLikeRosGlobalNames) {
  EXPECT_EQ(rosbag_topics("stlucia").compressed_image, "/stlucia/camera/image/compressed");
  EXPECT_EQ(rosbag_topics("irat_red").raw_image, "/irat_red/camera/image");
  EXPECT_EQ(rosbag_topics("/newcollege/").odometry, "/newcollege/odom");
  EXPECT_EQ(rosbag_topics("a//b/").odometry, "/a/b/odom");
  EXPECT_EQ(rosbag_topics("").compressed_image, "/camera/image/compressed");
  EXPECT_EQ(rosbag_topics("/").odometry, "/odom");
}

TEST(RosbagSequence, CompressedPngFramesComeBackExactlyWithPairedOdometry) {
  TempDir dir;
  const std::string path = dir.str("png.bag");
  const cv::Mat grey = random_image(CV_8UC1, 1), colour = random_image(CV_8UC3, 2);
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    write_odometry(bag);
    const std::string topic = "/irat_red/camera/image/compressed";
    test::write(bag, topic, compressed_image(0.5, colour, ".png"));  // before the odometry
    test::write(bag, topic, compressed_image(1.25, grey, ".png"));
    test::write(bag, topic, compressed_image(2.0, colour, ".png"));
    test::write(bag, topic, compressed_image(2.75, colour, ".png"));
    test::write(bag, topic, compressed_image(4.5, grey, ".png"));  // after it
  }
  RosbagSequence bag(path, "irat_red");
  expect_png_frames_paired_with_odometry(bag, path, grey, colour);
}

TEST(RosbagSequence, CompressedJpegDecodesAsOpenCvDecodesTheSameBytes) {
  TempDir dir;
  const std::string path = dir.str("jpeg.bag");
  cv::Mat smooth(48, 64, CV_8UC3);
  for (int y = 0; y < smooth.rows; ++y)
    for (int x = 0; x < smooth.cols; ++x)
      smooth.at<cv::Vec3b>(y, x) = cv::Vec3b(200, static_cast<uchar>(3 * x),  // B, G, R
                                             static_cast<uchar>(30 + y));
  const sensor_msgs::CompressedImage msg = compressed_image(1.5, smooth, ".jpg");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    write_odometry(bag);
    test::write(bag, "/irat_red/camera/image/compressed", msg);
  }
  RosbagSequence bag(path, "irat_red");
  const std::vector<Frame> frames = read_all(bag);
  ASSERT_EQ(frames.size(), 1u);
  const cv::Mat expected = cv::imdecode(msg.data, cv::IMREAD_ANYCOLOR);
  EXPECT_TRUE(same_pixels(frames[0].image, expected));
  // And it is the picture that was encoded (JPEG loses a little), channels in BGR order.
  EXPECT_LT(cv::norm(frames[0].image, smooth, cv::NORM_L1) / smooth.total() / 3, 3.0);
  const cv::Scalar mean = cv::mean(frames[0].image);
  EXPECT_NEAR(mean[0], 200.0, 5.0);
  EXPECT_NEAR(mean[2], 30.0 + 23.5, 5.0);
}

TEST(RosbagSequence, RawMono8Bgr8AndRgb8DecodeToGreyAndBgr) {
  TempDir dir;
  const std::string path = dir.str("raw.bag");
  const cv::Mat grey = random_image(CV_8UC1, 3), bgr = random_image(CV_8UC3, 4);
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    write_odometry(bag, "/stlucia/odom");
    const std::string topic = "/stlucia/camera/image";
    test::write(bag, topic, raw_image(1.5, grey, "mono8"));
    test::write(bag, topic, raw_image(2.0, grey, "mono8", /*padding=*/3));
    test::write(bag, topic, raw_image(2.5, bgr, "bgr8"));
    test::write(bag, topic, raw_image(3.0, rgb, "rgb8"));
    test::write(bag, topic, raw_image(3.5, rgb, "rgb8", /*padding=*/5));
  }
  RosbagSequence bag(path, "/stlucia/");
  expect_raw_frames_decoded_to_grey_and_bgr(bag, grey, bgr);
}

TEST(RosbagSequence, PrefersCompressedImagesWhenTheBagHasBoth) {
  TempDir dir;
  const std::string path = dir.str("both.bag");
  const cv::Mat a = random_image(CV_8UC1, 5), b = random_image(CV_8UC1, 6);
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    write_odometry(bag);
    test::write(bag, "/irat_red/camera/image", raw_image(1.5, a, "mono8"));
    test::write(bag, "/irat_red/camera/image/compressed", compressed_image(1.5, b, ".png"));
  }
  RosbagSequence bag(path, "irat_red");
  EXPECT_TRUE(bag.compressed());
  const std::vector<Frame> frames = read_all(bag);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(same_pixels(frames[0].image, b));
}

TEST(RosbagSequence, MissingTopicsAreNamedWithTheTopicsTheBagHas) {
  TempDir dir;
  const std::string no_odom = dir.str("no_odom.bag"), no_images = dir.str("no_images.bag");
  {
    rosbag::Bag bag(no_odom, rosbag::bagmode::Write);
    test::write(bag, "/irat_red/camera/image/compressed",
                compressed_image(1.5, random_image(CV_8UC1, 7), ".png"));
  }
  {
    rosbag::Bag bag(no_images, rosbag::bagmode::Write);
    write_odometry(bag);
  }
  EXPECT_ERROR_MENTIONING(InputError, RosbagSequence(no_odom, "irat_red"),
                          {no_odom, "no odometry topic /irat_red/odom",
                           "/irat_red/camera/image/compressed (sensor_msgs/CompressedImage)"});
  EXPECT_ERROR_MENTIONING(InputError, RosbagSequence(no_images, "irat_red"),
                          {"no image topic /irat_red/camera/image/compressed or "
                           "/irat_red/camera/image",
                           "/irat_red/odom (nav_msgs/Odometry)"});
  // The right bag under the wrong root.
  EXPECT_ERROR_MENTIONING(InputError, RosbagSequence(no_images, "stlucia"),
                          {"topic root 'stlucia'", "/irat_red/odom"});
}

TEST(RosbagSequence, IgnoringTheOdometryTopicGivesEveryFrameWithStampIntervals) {
  TempDir dir;
  const std::string path = dir.str("camera.bag");
  const cv::Mat image = random_image(CV_8UC1, 14);
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    for (double t : {0.5, 1.0, 1.75})
      test::write(bag, "/stlucia/camera/image/compressed", compressed_image(t, image, ".png"));
  }
  RosbagSequence bag(path, "stlucia", OdometryTopic::kIgnore);
  std::vector<Motion> motions;
  const std::vector<Frame> frames = read_all(bag, &motions);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(bag.skipped_frames(), 0u);
  EXPECT_EQ(bag.odometry_messages(), 0u);
  EXPECT_EQ(motions[0].dt, 0.0);
  EXPECT_EQ(motions[1].dt, 0.5);
  EXPECT_EQ(motions[2].dt, 0.75);
  EXPECT_EQ(motions[2].vtrans, 0.0);
}

TEST(RosbagSequence, AnotherMessageTypeOnATopicIsNamed) {
  TempDir dir;
  const std::string path = dir.str("types.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    test::write(bag, "/irat_red/odom", raw_image(1.0, random_image(CV_8UC1, 8), "mono8"));
    test::write(bag, "/irat_red/camera/image/compressed",
                compressed_image(1.5, random_image(CV_8UC1, 9), ".png"));
  }
  EXPECT_ERROR_MENTIONING(InputError, RosbagSequence(path, "irat_red"),
                          {"/irat_red/odom holds sensor_msgs/Image", "expected nav_msgs/Odometry"});
}

TEST(RosbagSequence, OutOfOrderStampsAreNamed) {
  TempDir dir;
  const std::string images = dir.str("images.bag"), odom = dir.str("odom.bag");
  {
    rosbag::Bag bag(images, rosbag::bagmode::Write);
    write_odometry(bag);
    const cv::Mat image = random_image(CV_8UC1, 10);
    // Receive times in order, header stamps not: the reader goes by the header stamps.
    sensor_msgs::CompressedImage late = compressed_image(2.0, image, ".png");
    sensor_msgs::CompressedImage early = compressed_image(1.75, image, ".png");
    bag.write("/irat_red/camera/image/compressed", ros::Time(1.5),
              compressed_image(1.5, image, ".png"));
    bag.write("/irat_red/camera/image/compressed", ros::Time(2.0), late);
    bag.write("/irat_red/camera/image/compressed", ros::Time(2.5), early);
  }
  {
    rosbag::Bag bag(odom, rosbag::bagmode::Write);
    bag.write("/irat_red/odom", ros::Time(1.0), odometry(1.0, 0, 0));
    bag.write("/irat_red/odom", ros::Time(1.5), odometry(1.5, 0, 0));
    bag.write("/irat_red/odom", ros::Time(2.0), odometry(1.25, 0, 0));
    test::write(bag, "/irat_red/camera/image/compressed",
                compressed_image(1.5, random_image(CV_8UC1, 11), ".png"));
  }
  RosbagSequence bag(images, "irat_red");
  Frame frame;
  ASSERT_TRUE(bag.next(frame));
  ASSERT_TRUE(bag.next(frame));
  EXPECT_ERROR_MENTIONING(InputError, bag.next(frame),
                          {images + ":/irat_red/camera/image/compressed#2", "stamped 1.75",
                           "previous image's 2", "strictly increase"});
  EXPECT_ERROR_MENTIONING(
      InputError, RosbagSequence(odom, "irat_red"),
      {odom, "/irat_red/odom", "odometry message 2", "stamped 1.25", "strictly increase"});
}

TEST(RosbagSequence, UnsupportedRawEncodingIsNamed) {
  TempDir dir;
  const std::string path = dir.str("bgra.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    write_odometry(bag);
    test::write(bag, "/irat_red/camera/image", raw_image(1.5, random_image(CV_8UC4, 12), "bgra8"));
  }
  RosbagSequence bag(path, "irat_red");
  Frame frame;
  EXPECT_ERROR_MENTIONING(
      InputError, bag.next(frame),
      {path + ":/irat_red/camera/image#0", "encoding 'bgra8'", "mono8, bgr8, rgb8"});
}

TEST(RosbagSequence, RawImageOfTheWrongSizeIsNamed) {
  TempDir dir;
  const std::string path = dir.str("short.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    write_odometry(bag);
    sensor_msgs::Image msg = raw_image(1.5, random_image(CV_8UC3, 13), "bgr8");
    msg.data.resize(msg.data.size() - 1);
    test::write(bag, "/irat_red/camera/image", msg);
  }
  RosbagSequence bag(path, "irat_red");
  Frame frame;
  EXPECT_ERROR_MENTIONING(InputError, bag.next(frame),
                          {"#0", "2879 bytes", "step 120 x height 24 = 2880"});
}

TEST(RosbagSequence, UndecodableCompressedImageIsNamed) {
  TempDir dir;
  const std::string path = dir.str("garbage.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    write_odometry(bag);
    sensor_msgs::CompressedImage msg;
    msg.header = test::stamped(1.5);
    msg.format = "jpeg";
    msg.data = {1, 2, 3, 4, 5};
    test::write(bag, "/irat_red/camera/image/compressed", msg);
  }
  RosbagSequence bag(path, "irat_red");
  Frame frame;
  EXPECT_ERROR_MENTIONING(InputError, bag.next(frame),
                          {"#0", "cannot decode compressed image", "'jpeg'"});
}

TEST(RosbagSequence, MissingOrCorruptBagFileIsNamed) {
  TempDir dir;
  EXPECT_ERROR_MENTIONING(InputError, RosbagSequence(dir.str("none.bag"), "irat_red"),
                          {"cannot open ROS bag", "none.bag"});
  std::ofstream(dir.str("text.bag")) << "this is not a bag\n";
  EXPECT_ERROR_MENTIONING(InputError, RosbagSequence(dir.str("text.bag"), "irat_red"),
                          {"cannot open ROS bag", "text.bag"});
}

}  // namespace
}  // namespace ratslam
