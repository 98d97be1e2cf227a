// OdometryTrack against hand-integrated odometry: message k's speeds hold over (t_{k-1}, t_k].
#include "io/odometry_track.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "io/frame_source.hpp"
#include "support/expect_error.hpp"

namespace ratslam {
namespace {

// (1, 2]: 1 m/s, 0.1 rad/s; (2, 4]: 3 m/s, -0.2 rad/s; (4, 5]: 2 m/s, 0 rad/s. The first
// message's speeds (9, 9) only start the clock and must never be used.
OdometryTrack three_segments() {
  return OdometryTrack({{1.0, 9.0, 9.0}, {2.0, 1.0, 0.1}, {4.0, 3.0, -0.2}, {5.0, 2.0, 0.0}},
                       "test odometry");
}

TEST(OdometryTrack, SpanIsFirstToLastStamp) {
  const OdometryTrack track = three_segments();
  EXPECT_EQ(track.start_time(), 1.0);
  EXPECT_EQ(track.end_time(), 5.0);
  EXPECT_TRUE(track.covers(1.0));
  EXPECT_TRUE(track.covers(5.0));
  EXPECT_FALSE(track.covers(0.999));
  EXPECT_FALSE(track.covers(5.001));
}

TEST(OdometryTrack, IntervalOfOneMessagePassesItsSpeedsThroughExactly) {
  const OdometryTrack track = three_segments();
  const Motion m = track.motion_between(2.0, 4.0);
  EXPECT_EQ(m.vtrans, 3.0);
  EXPECT_EQ(m.vrot, -0.2);
  EXPECT_EQ(m.dt, 2.0);
  const Motion inner = track.motion_between(2.5, 3.0);  // inside (2, 4]
  EXPECT_EQ(inner.vtrans, 3.0);
  EXPECT_EQ(inner.vrot, -0.2);
  EXPECT_EQ(inner.dt, 0.5);
}

TEST(OdometryTrack, IntervalAcrossMessagesAveragesByTimeCovered) {
  const OdometryTrack track = three_segments();
  // (1.5, 3]: 0.5 s at 1 m/s + 1 s at 3 m/s = 3.5 m in 1.5 s; 0.05 - 0.2 = -0.15 rad.
  const Motion m = track.motion_between(1.5, 3.0);
  EXPECT_DOUBLE_EQ(m.vtrans, 3.5 / 1.5);
  EXPECT_DOUBLE_EQ(m.vrot, -0.15 / 1.5);
  EXPECT_DOUBLE_EQ(m.dt, 1.5);
  // The whole span: 1 + 6 + 2 = 9 m and 0.1 - 0.4 = -0.3 rad in 4 s.
  const Motion all = track.motion_between(1.0, 5.0);
  EXPECT_DOUBLE_EQ(all.vtrans, 9.0 / 4.0);
  EXPECT_DOUBLE_EQ(all.vrot, -0.3 / 4.0);
}

TEST(OdometryTrack, FramesAtAnyStampsTravelTheMessagesDistance) {
  const OdometryTrack track = three_segments();
  const double frames[] = {1.0, 1.3, 2.7, 2.71, 4.0, 4.5, 5.0};
  double distance = 0.0, turn = 0.0;
  for (std::size_t i = 1; i < std::size(frames); ++i) {
    const Motion m = track.motion_between(frames[i - 1], frames[i]);
    EXPECT_DOUBLE_EQ(m.dt, frames[i] - frames[i - 1]);
    distance += m.vtrans * m.dt;
    turn += m.vrot * m.dt;
  }
  EXPECT_NEAR(distance, 9.0, 1e-12);
  EXPECT_NEAR(turn, -0.3, 1e-12);
}

TEST(OdometryTrack, FirstMotionHasNoDurationAndTheSpeedsAtItsStamp) {
  const OdometryTrack track = three_segments();
  const Motion at_start = track.first_motion(1.0);
  EXPECT_EQ(at_start.dt, 0.0);
  EXPECT_EQ(at_start.vtrans, 1.0);  // the interval (1, 2], not the clock-starting message
  const Motion later = track.first_motion(3.0);
  EXPECT_EQ(later.vtrans, 3.0);
  EXPECT_EQ(later.vrot, -0.2);
  EXPECT_EQ(track.first_motion(4.0).vtrans, 3.0);  // 4 lies in (2, 4]
}

TEST(OdometryTrack, IntervalsOutsideTheSpanOrBackwardsAreRejected) {
  const OdometryTrack track = three_segments();
  EXPECT_THROW(track.motion_between(0.5, 2.0), std::invalid_argument);
  EXPECT_THROW(track.motion_between(4.0, 5.5), std::invalid_argument);
  EXPECT_THROW(track.motion_between(3.0, 3.0), std::invalid_argument);
  EXPECT_THROW(track.motion_between(3.0, 2.0), std::invalid_argument);
  EXPECT_THROW(track.first_motion(6.0), std::invalid_argument);
}

TEST(OdometryTrack, BadMessagesAreNamed) {
  EXPECT_ERROR_MENTIONING(InputError, OdometryTrack({{1.0, 0, 0}}, "bag x"),
                          {"bag x", "1 odometry messages", "at least 2"});
  EXPECT_ERROR_MENTIONING(InputError,
                          OdometryTrack({{1.0, 0, 0}, {2.0, 0, 0}, {2.0, 0, 0}}, "bag x"),
                          {"bag x", "odometry message 2", "strictly increase"});
  EXPECT_ERROR_MENTIONING(InputError,
                          OdometryTrack({{1.0, 0, 0}, {3.0, 0, 0}, {2.0, 0, 0}}, "bag x"),
                          {"odometry message 2", "not after message 1"});
  EXPECT_ERROR_MENTIONING(
      InputError,
      OdometryTrack({{1.0, 0, 0}, {2.0, std::numeric_limits<double>::quiet_NaN(), 0}}, "bag x"),
      {"odometry message 1", "not finite"});
}

}  // namespace
}  // namespace ratslam
