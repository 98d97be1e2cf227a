// LiveFrameQueue (host/ros2/live_frame_queue.hpp): live images paired with odometry as a bag's
// are, the newest frame winning a full queue, bad messages refused and counted by kind. No DDS.
#include "ros2/live_frame_queue.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "io/odometry_track.hpp"

namespace ratslam::ros2 {
namespace {

using std::chrono::milliseconds;

RosTime at(double seconds) {
  RosTime t;
  t.sec = static_cast<std::int32_t>(seconds);
  t.nanosec = static_cast<std::uint32_t>(std::llround((seconds - t.sec) * 1e9));
  return t;
}

LiveImage image(double seconds, int value = 0, cv::Size size = {8, 4}) {
  return {at(seconds), cv::Mat(size, CV_8UC1, cv::Scalar(value))};
}

TEST(LiveFrameQueueTest, FrameWaitsForOdometryStampedAtOrAfterIt) {
  InputProblems problems;
  LiveFrameQueue queue(4, true, problems);
  LiveFrame frame;
  queue.push_odometry(at(1.0), 1.0, 0.0);
  queue.push_image(image(1.5));
  EXPECT_FALSE(queue.pop(frame, milliseconds(0)));  // no odometry at or after the image yet
  queue.push_odometry(at(1.4), 1.0, 0.0);
  EXPECT_FALSE(queue.pop(frame, milliseconds(0)));  // odometry still ends before the image
  queue.push_odometry(at(2.0), 2.0, 0.5);
  ASSERT_TRUE(queue.pop(frame, milliseconds(0)));
  EXPECT_EQ(frame.image.stamp.seconds(), 1.5);
  EXPECT_EQ(frame.motion.dt, 0.0);  // the first frame
}

TEST(LiveFrameQueueTest, FirstImageAtTheFirstOdometryStampNeedsNoOther) {
  InputProblems problems;
  LiveFrameQueue queue(1, true, problems);
  queue.push_odometry(at(3.0), 0.5, 0.25);
  queue.push_image(image(3.0));
  LiveFrame frame;
  ASSERT_TRUE(queue.pop(frame, milliseconds(0)));
  EXPECT_EQ(frame.motion.dt, 0.0);
  queue.push_image(image(3.2));  // waits for odometry at or after 3.2
  EXPECT_FALSE(queue.pop(frame, milliseconds(0)));
  queue.push_odometry(at(3.2), 1.5, 0.0);
  ASSERT_TRUE(queue.pop(frame, milliseconds(0)));
  EXPECT_DOUBLE_EQ(frame.motion.dt, 3.2 - 3.0);
  EXPECT_EQ(frame.motion.vtrans, 1.5);
  EXPECT_EQ(queue.dropped_images(), 0u);
}

TEST(LiveFrameQueueTest, MotionIsTheOdometryTracksOverTheFrameInterval) {
  InputProblems problems;
  LiveFrameQueue queue(10, true, problems);
  const std::vector<OdometrySample> samples = {
      {1.0, 1.0, 0.1}, {1.2, 2.0, 0.2}, {1.4, 3.0, -0.3}, {1.6, 4.0, 0.4}, {1.8, 5.0, 0.0}};
  for (const OdometrySample& s : samples) queue.push_odometry(at(s.time), s.vtrans, s.vrot);
  const OdometryTrack track(samples, "reference");
  queue.push_image(image(1.1));
  queue.push_image(image(1.5));
  queue.push_image(image(1.75));
  LiveFrame a, b, c;
  ASSERT_TRUE(queue.pop(a, milliseconds(0)));
  ASSERT_TRUE(queue.pop(b, milliseconds(0)));
  ASSERT_TRUE(queue.pop(c, milliseconds(0)));
  const Motion ab = track.motion_between(1.1, 1.5), bc = track.motion_between(1.5, 1.75);
  EXPECT_DOUBLE_EQ(b.motion.dt, ab.dt);
  EXPECT_DOUBLE_EQ(b.motion.vtrans, ab.vtrans);
  EXPECT_DOUBLE_EQ(b.motion.vrot, ab.vrot);
  EXPECT_DOUBLE_EQ(c.motion.vtrans, bc.vtrans);
  EXPECT_DOUBLE_EQ(c.motion.vrot, bc.vrot);
  // By hand: (1.5 - 1.1) covers 0.1 s of message 1.2 (2.0), 0.2 s of 1.4 (3.0), 0.1 s of 1.6.
  EXPECT_NEAR(b.motion.vtrans, (0.1 * 2.0 + 0.2 * 3.0 + 0.1 * 4.0) / 0.4, 1e-12);
}

TEST(LiveFrameQueueTest, NewestFrameWinsAndDropsAreCountedExactly) {
  InputProblems problems;
  LiveFrameQueue queue(1, false, problems);
  for (int k = 0; k < 10; ++k) queue.push_image(image(1.0 + 0.1 * k, k));
  LiveFrame frame;
  ASSERT_TRUE(queue.pop(frame, milliseconds(0)));
  EXPECT_EQ(frame.image.image.at<std::uint8_t>(0, 0), 9);  // the newest
  EXPECT_FALSE(queue.pop(frame, milliseconds(0)));
  EXPECT_EQ(queue.received_images(), 10u);
  EXPECT_EQ(queue.dropped_images(), 9u);

  LiveFrameQueue deep(3, false, problems);
  for (int k = 0; k < 10; ++k) deep.push_image(image(1.0 + 0.1 * k, k));
  for (int expected : {7, 8, 9}) {
    ASSERT_TRUE(deep.pop(frame, milliseconds(0)));
    EXPECT_EQ(frame.image.image.at<std::uint8_t>(0, 0), expected);
  }
  EXPECT_EQ(deep.dropped_images(), 7u);
  EXPECT_EQ(problems.total(), 0u);
}

TEST(LiveFrameQueueTest, WithoutOdometryDtComesFromTheStamps) {
  InputProblems problems;
  LiveFrameQueue queue(4, false, problems);
  queue.push_image(image(2.0));
  queue.push_image(image(2.25));
  LiveFrame a, b;
  ASSERT_TRUE(queue.pop(a, milliseconds(0)));
  ASSERT_TRUE(queue.pop(b, milliseconds(0)));
  EXPECT_EQ(a.motion.dt, 0.0);
  EXPECT_DOUBLE_EQ(b.motion.dt, 0.25);
  EXPECT_EQ(b.motion.vtrans, 0.0);
}

TEST(LiveFrameQueueTest, BadMessagesAreRefusedAndCountedByKind) {
  InputProblems problems;
  LiveFrameQueue queue(8, true, problems);
  queue.push_odometry(at(1.0), 1.0, 0.0);
  queue.push_odometry(at(0.5), 1.0, 0.0);  // backwards
  queue.push_odometry(at(1.0), 1.0, 0.0);  // not after
  queue.push_odometry(at(1.1), std::numeric_limits<double>::quiet_NaN(), 0.0);
  queue.push_odometry(at(2.0), 1.0, 0.0);
  queue.push_image(image(0.5));              // before the odometry: skipped
  queue.push_image(image(1.2));              // kept
  queue.push_image(image(1.3, 0, {16, 4}));  // another size
  queue.push_image(image(1.2));              // stamp not after the previous
  queue.push_image(image(1.5));              // kept
  LiveFrame frame;
  ASSERT_TRUE(queue.pop(frame, milliseconds(0)));
  EXPECT_EQ(frame.image.stamp.seconds(), 1.2);
  ASSERT_TRUE(queue.pop(frame, milliseconds(0)));
  EXPECT_EQ(frame.image.stamp.seconds(), 1.5);
  EXPECT_FALSE(queue.pop(frame, milliseconds(0)));
  const auto counts = problems.counts();
  EXPECT_EQ(counts.at(InputProblem::kOdometryBackwards), 2u);
  EXPECT_EQ(counts.at(InputProblem::kOdometryValue), 1u);
  EXPECT_EQ(counts.at(InputProblem::kBeforeOdometry), 1u);
  EXPECT_EQ(counts.at(InputProblem::kImageSize), 1u);
  EXPECT_EQ(counts.at(InputProblem::kImageStamp), 1u);
  EXPECT_EQ(problems.total(), 6u);
}

}  // namespace
}  // namespace ratslam::ros2
