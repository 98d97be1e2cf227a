// trajectory.csv of a run with --trajectory-gt: the final map's trajectory beside the ground truth
// at every ground-truth time compared, so that users can plot or re-judge it themselves. Columns:
// time (s), gt_x, gt_y (m, ground-truth frame), map_x, map_y (m, the map's position after the
// best rigid alignment, so in the ground-truth frame too), error_m (their distance; the ATE is the
// RMSE of this column).
#pragma once

#include <string>

#include "eval/trajectory_error.hpp"

namespace ratslam::eval {

//! The CSV text (header + one row per compared ground-truth time).
std::string trajectory_csv(const TrajectoryError& error);

//! trajectory_csv written atomically to `path`. Throws std::runtime_error if it cannot be written.
void write_trajectory_csv(const TrajectoryError& error, const std::string& path);

}  // namespace ratslam::eval
