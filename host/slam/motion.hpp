// Motion: the odometry of one frame, as the pose cells and the experience map consume it.
// Produced by VisualOdometry or read from an odometry CSV (host/io/odometry_csv.hpp).
#pragma once

namespace ratslam {

//! Speeds over one frame interval.
struct Motion {
  double vtrans = 0.0;  //!< translational speed, m/s (negative: reversing)
  double vrot = 0.0;    //!< rotational speed, rad/s (positive: counter-clockwise)
  double dt = 0.0;      //!< time since the previous frame, s (0 on the first frame)
};

}  // namespace ratslam
