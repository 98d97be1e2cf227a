// Absolute trajectory error (ATE): how far a trajectory is from metric ground truth after the best
// rigid 2-D alignment (rotation + translation, no scale), as RMSE over the ground-truth times the
// trajectory covers. The alignment is the closed-form least-squares solution (Umeyama 1991 without
// the scale; in 2-D the rotation angle is one atan2 of the centred cross-covariance).
//
// Ground truth is read from a `time,x,y[,th]` CSV (header optional) or from TUC `point2` lines
// (io/tuc_dataset.hpp), told apart by the first token of the first non-blank line.
#pragma once

#include <string>
#include <vector>

namespace ratslam::eval {

struct TimedPosition {
  double time = 0.0;        //!< s
  double x = 0.0, y = 0.0;  //!< m
};

struct TrajectoryErrorParams {
  //! How far the ground truth may start after the trajectory's first time, or end before its
  //! last, and still count as covering it, s (one ground-truth period or so: TUC's ground truth at
  //! 5 Hz ends 0.2 s before its odometry). >= 0.
  double coverage_tolerance_s = 1.0;
  void validate() const;  //!< throws ParameterError
};

struct RigidAlignment {
  double rotation_rad = 0.0;  //!< applied to the estimate first
  double tx = 0.0, ty = 0.0;  //!< m, then this translation
};

//! `alignment` applied to (x, y).
TimedPosition apply_alignment(const RigidAlignment& alignment, const TimedPosition& p);
//! The transform that undoes `alignment` (ground-truth frame back into the estimate's).
RigidAlignment inverse_alignment(const RigidAlignment& alignment);

//! One ground-truth time as compared: the truth and the estimate there, after alignment.
struct ComparedPosition {
  double time = 0.0;                        //!< s
  double truth_x = 0.0, truth_y = 0.0;      //!< m, ground-truth frame
  double aligned_x = 0.0, aligned_y = 0.0;  //!< m, the estimate aligned into that frame
  double error_m = 0.0;                     //!< distance between the two
};

struct TrajectoryError {
  double rmse_m = 0.0;
  double max_m = 0.0;
  std::size_t points = 0;  //!< ground-truth times compared
  RigidAlignment alignment;
  std::vector<ComparedPosition> compared;  //!< one per ground-truth time compared, in order
};

//! Reads ground truth (CSV or TUC, see above). Throws InputError naming the file and line for a
//! malformed row, NaN or infinity, times that do not strictly increase, or no rows at all.
std::vector<TimedPosition> load_trajectory_ground_truth(const std::string& path);
//! The same from text; `source_name` names it in messages.
std::vector<TimedPosition> parse_trajectory_ground_truth(const std::string& text,
                                                         const std::string& source_name);

//! The rigid transform taking `estimate` onto `truth` (pairwise, same length >= 1) with least
//! squared distance. Throws std::invalid_argument for different lengths or none.
RigidAlignment align_rigid_2d(const std::vector<TimedPosition>& estimate,
                              const std::vector<TimedPosition>& truth);

//! `trajectory` (strictly increasing times, >= 1 pose) interpolated linearly at every
//! ground-truth time within its span, aligned, and compared. Throws InputError naming
//! `truth_name` when the ground truth does not cover the trajectory's span (see
//! TrajectoryErrorParams) or leaves no time inside it, std::invalid_argument when the trajectory's
//! times are out of order or a value is not finite.
TrajectoryError absolute_trajectory_error(const std::vector<TimedPosition>& trajectory,
                                          const std::vector<TimedPosition>& truth,
                                          const std::string& truth_name,
                                          const TrajectoryErrorParams& params = {});

}  // namespace ratslam::eval
