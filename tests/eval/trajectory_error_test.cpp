// Tests of the absolute trajectory error: hand-made trajectories with known answers, the demo
// route's own ground truth, and the ground-truth readers' errors.
#include "eval/trajectory_error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "io/frame_source.hpp"
#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"
#include "synth/demo_route.hpp"

namespace ratslam::eval {
namespace {

std::vector<TimedPosition> moved(const std::vector<TimedPosition>& in, double rad, double tx,
                                 double ty) {
  std::vector<TimedPosition> out;
  for (const TimedPosition& p : in)
    out.push_back({p.time, std::cos(rad) * p.x - std::sin(rad) * p.y + tx,
                   std::sin(rad) * p.x + std::cos(rad) * p.y + ty});
  return out;
}

const std::vector<TimedPosition> kSquare = {{0, 0, 0}, {1, 4, 0}, {2, 4, 3}, {3, 0, 3}, {4, -1, 1}};

TEST(TrajectoryError, RotatedAndTranslatedCopyHasZeroError) {
  const auto estimate = moved(kSquare, 0.7, -12.0, 5.5);
  const TrajectoryError e = absolute_trajectory_error(estimate, kSquare, "gt");
  EXPECT_NEAR(e.rmse_m, 0.0, 1e-12);
  EXPECT_NEAR(e.max_m, 0.0, 1e-12);
  EXPECT_EQ(e.points, 5u);
  EXPECT_NEAR(e.alignment.rotation_rad, -0.7, 1e-12);  // undoes the rotation
  // A half turn too: the closed form has no branch problem there.
  EXPECT_NEAR(absolute_trajectory_error(moved(kSquare, M_PI, 3, 3), kSquare, "gt").rmse_m, 0.0,
              1e-12);
}

TEST(TrajectoryError, OffsetsNoRigidMotionCanRemoveGiveTheirRms) {
  // Truth along x; the estimate off by +e, -e, -e, +e sideways: symmetric, so the best
  // alignment is the identity and every point is e away.
  const double e = 0.3;
  const std::vector<TimedPosition> truth = {{0, 0, 0}, {1, 1, 0}, {2, 2, 0}, {3, 3, 0}};
  const std::vector<TimedPosition> estimate = {{0, 0, e}, {1, 1, -e}, {2, 2, -e}, {3, 3, e}};
  const TrajectoryError err = absolute_trajectory_error(estimate, truth, "gt");
  EXPECT_NEAR(err.rmse_m, e, 1e-12);
  EXPECT_NEAR(err.max_m, e, 1e-12);
  EXPECT_NEAR(err.alignment.rotation_rad, 0.0, 1e-12);
}

TEST(TrajectoryError, InterpolatesTheTrajectoryAtGroundTruthTimes) {
  // The trajectory at 0 s and 2 s; ground truth at 0, 1, 2 s: the middle is interpolated.
  const std::vector<TimedPosition> trajectory = {{0, 0, 0}, {2, 2, 0}};
  const std::vector<TimedPosition> truth = {{0, 0, 0}, {1, 1, 0}, {2, 2, 0}};
  const TrajectoryError e = absolute_trajectory_error(trajectory, truth, "gt");
  EXPECT_EQ(e.points, 3u);
  EXPECT_NEAR(e.rmse_m, 0.0, 1e-12);
  // Ground truth off the straight line in the middle: 1 m at one of three points; the
  // alignment can only shift it by 1/3 sideways (rotation stays 0 by symmetry):
  // residuals 1/3, 2/3, 1/3 -> RMSE sqrt((1/9 + 4/9 + 1/9) / 3) = sqrt(2) / 3.
  const std::vector<TimedPosition> bent = {{0, 0, 0}, {1, 1, 1}, {2, 2, 0}};
  EXPECT_NEAR(absolute_trajectory_error(trajectory, bent, "gt").rmse_m, std::sqrt(2.0) / 3.0,
              1e-12);
}

TEST(TrajectoryError, GroundTruthMustCoverTheRun) {
  const std::vector<TimedPosition> trajectory = {{0, 0, 0}, {10, 1, 0}};
  test::expect_error_mentioning<InputError>(
      [&] {
        absolute_trajectory_error(trajectory, {{0, 0, 0}, {5, 0, 0}}, "gt.csv");
      },
      {"gt.csv", "does not cover the run"});
  test::expect_error_mentioning<InputError>(
      [&] {
        absolute_trajectory_error(trajectory, {{3, 0, 0}, {10, 0, 0}}, "gt.csv");
      },
      {"gt.csv", "does not cover"});
  // Within the tolerance (1 s by default) it does.
  EXPECT_EQ(absolute_trajectory_error(trajectory, {{0.5, 0, 0}, {9.5, 1, 0}}, "gt").points, 2u);
  EXPECT_THROW(absolute_trajectory_error({{1, 0, 0}, {0, 0, 0}}, kSquare, "gt"),
               std::invalid_argument);
  EXPECT_THROW(absolute_trajectory_error({{0, NAN, 0}}, kSquare, "gt"), std::invalid_argument);
}

TEST(TrajectoryError, DemoRouteDeadReckoningAgainstItsOwnGroundTruth) {
  test::TempDir dir;
  DemoRouteParams params;
  params.laps = 1;
  params.frames_per_lap = 120;
  params.image_width = 32;
  params.image_height = 12;
  params.odometry_noise = 0.0;
  const DemoRoute route = generate_demo_route(params, dir.path().string());
  std::vector<TimedPosition> truth, dead_reckoning;
  double x = 0, y = 0, th = route.th[0];
  const double dt = 1.0 / params.camera_hz;
  for (std::size_t k = 0; k < route.x.size(); ++k) {
    truth.push_back({k * dt, route.x[k], route.y[k]});
    if (k > 0) {  // the experience map's dead reckoning: turn, then move (speeds as written)
      const double step = params.lap_length_m / params.frames_per_lap;
      th += std::remainder(route.th[k] - route.th[k - 1], 2 * M_PI);
      x += step * std::cos(th);
      y += step * std::sin(th);
    }
    dead_reckoning.push_back({k * dt, x, y});
  }
  EXPECT_NEAR(absolute_trajectory_error(moved(truth, 1.0, 7, -2), truth, "gt").rmse_m, 0.0, 1e-9);
  // Noise-free odometry: only the chord-vs-arc and turn-then-move discretisation remains, well
  // under a metre on a 96 m lap of 0.8 m steps.
  const double ate = absolute_trajectory_error(dead_reckoning, truth, "gt").rmse_m;
  EXPECT_GT(ate, 0.0);
  EXPECT_LT(ate, 1.0);
}

TEST(TrajectoryGroundTruth, ReadsCsvAndTucPoints) {
  const auto csv = parse_trajectory_ground_truth("time,x,y,th\n0,1,2,0.5\n0.5,1.5,2,0\n", "g.csv");
  ASSERT_EQ(csv.size(), 2u);
  EXPECT_DOUBLE_EQ(csv[1].time, 0.5);
  EXPECT_DOUBLE_EQ(csv[1].x, 1.5);
  EXPECT_EQ(parse_trajectory_ground_truth("0,1,2\n1,1,2\n", "g.csv").size(), 2u);
  const auto tuc = parse_trajectory_ground_truth(
      "point2 0 -4.5 0.25 0 0 0 0\npoint2 0.2 -4 0.5 0 0 0 0\nangle 0 1 0\n", "GT.txt");
  ASSERT_EQ(tuc.size(), 2u);
  EXPECT_DOUBLE_EQ(tuc[1].y, 0.5);
}

TEST(TrajectoryGroundTruth, BadInputNamesFileAndLine) {
  auto bad = [](const std::string& text, std::initializer_list<std::string> fragments) {
    test::expect_error_mentioning<InputError>([&] { parse_trajectory_ground_truth(text, "g.csv"); },
                                              fragments);
  };
  bad("time,x,y\n0,0,0\n0,1,1\n", {"g.csv:3", "increase"});
  bad("0,0,0\n1,nan,0\n", {"g.csv:2", "'x'", "not finite"});
  bad("0,0,0\n1,0\n", {"g.csv:2", "3 or 4 columns"});
  bad("0,0,0\n1,0,zero\n", {"g.csv:2", "zero"});
  bad("", {"g.csv", "no ground-truth rows"});
  bad("angle 0 1 0\n", {"g.csv", "no point2"});
  bad("point2 1 0 0 0 0 0 0\npoint2 0.5 0 0 0 0 0 0\n", {"g.csv:2"});
  test::expect_error_mentioning<InputError>([] { load_trajectory_ground_truth("/no/such/gt.csv"); },
                                            {"/no/such/gt.csv"});
}

}  // namespace
}  // namespace ratslam::eval
