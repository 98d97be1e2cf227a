// trajectory.csv: the compared positions of an ATE, on hand-computed cases.
#include "eval/trajectory_csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

using ratslam::eval::absolute_trajectory_error;
using ratslam::eval::TimedPosition;

namespace {

std::vector<std::vector<double>> rows_of(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "time,gt_x,gt_y,map_x,map_y,error_m");
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) row.push_back(std::stod(f));
    EXPECT_EQ(row.size(), 6u) << line;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

// A unit square, and the truth the same square turned 90 degrees and moved by (5, -2): the
// alignment undoes that exactly, so every aligned map position is its truth and every error 0.
TEST(TrajectoryCsv, RotatedAndMovedSquareHasZeroErrors) {
  const std::vector<TimedPosition> map = {{0, 0, 0}, {1, 1, 0}, {2, 1, 1}, {3, 0, 1}};
  const std::vector<TimedPosition> truth = {{0, 5, -2}, {1, 5, -1}, {2, 4, -1}, {3, 4, -2}};
  const auto error = absolute_trajectory_error(map, truth, "gt");
  const auto rows = rows_of(ratslam::eval::trajectory_csv(error));
  ASSERT_EQ(rows.size(), 4u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_DOUBLE_EQ(rows[i][0], truth[i].time);
    EXPECT_DOUBLE_EQ(rows[i][1], truth[i].x);
    EXPECT_DOUBLE_EQ(rows[i][2], truth[i].y);
    EXPECT_NEAR(rows[i][3], truth[i].x, 1e-9);
    EXPECT_NEAR(rows[i][4], truth[i].y, 1e-9);
    EXPECT_NEAR(rows[i][5], 0.0, 1e-9);
  }
  // The inverse takes the truth back onto the map (what map.png draws).
  const auto to_map = ratslam::eval::inverse_alignment(error.alignment);
  for (std::size_t i = 0; i < map.size(); ++i) {
    const TimedPosition p = ratslam::eval::apply_alignment(to_map, truth[i]);
    EXPECT_NEAR(p.x, map[i].x, 1e-9);
    EXPECT_NEAR(p.y, map[i].y, 1e-9);
  }
}

// Map (0,0)-(2,0), truth (0,1)-(2,-1): both centred on (1, 0); the best turn is -45 degrees
// (atan2(sum p x q = -2, sum p . q = 2)), which leaves each end sqrt(2) - 1 from its truth.
TEST(TrajectoryCsv, TwoPointsTurnedHalfWayHaveTheHandComputedError) {
  const std::vector<TimedPosition> map = {{0, 0, 0}, {1, 2, 0}};
  const std::vector<TimedPosition> truth = {{0, 0, 1}, {1, 2, -1}};
  const auto error = absolute_trajectory_error(map, truth, "gt");
  EXPECT_NEAR(error.alignment.rotation_rad, -M_PI / 4, 1e-12);
  const auto rows = rows_of(ratslam::eval::trajectory_csv(error));
  ASSERT_EQ(rows.size(), 2u);
  const double h = std::sqrt(0.5);
  EXPECT_NEAR(rows[0][3], 1 - h, 1e-9);
  EXPECT_NEAR(rows[0][4], h, 1e-9);
  EXPECT_NEAR(rows[1][3], 1 + h, 1e-9);
  EXPECT_NEAR(rows[1][4], -h, 1e-9);
  EXPECT_NEAR(rows[0][5], std::sqrt(2.0) - 1, 1e-9);
  EXPECT_NEAR(rows[1][5], std::sqrt(2.0) - 1, 1e-9);
  EXPECT_NEAR(error.rmse_m, std::sqrt(2.0) - 1, 1e-9);
}
