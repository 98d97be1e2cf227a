// OdometryTrack: timed odometry messages turned into one Motion per camera frame, the way
// OpenRatSLAM consumes them. There every odometry message k (but the first) runs the pose cells
// and dead reckoning with its own speeds over dt = t_k - t_{k-1}; this engine steps once per frame,
// so a frame's Motion carries the same distance and turn: the messages' speeds averaged over the
// frame interval, each weighted by how much of its (t_{k-1}, t_k] the interval covers.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "io/odometry_csv.hpp"
#include "slam/motion.hpp"

namespace ratslam {

class OdometryTrack {
 public:
  //! `samples` in time order (s, m/s, rad/s). Throws InputError naming `source_name` and the
  //! message index if there are fewer than two samples, a value is not finite, or a time does
  //! not strictly increase.
  OdometryTrack(std::vector<OdometrySample> samples, std::string source_name);

  //! The span the speeds cover: from the first message's time (which only starts the clock) to
  //! the last message's.
  double start_time() const { return samples_.front().time; }
  double end_time() const { return samples_.back().time; }
  bool covers(double t) const { return t >= start_time() && t <= end_time(); }

  //! The Motion of a frame at `t1` whose previous frame was at `t0`: dt = t1 - t0 and the speeds
  //! that move and turn the robot as far as the messages do over (t0, t1]. Where one message
  //! spans the whole interval its speeds come back unchanged. Throws std::invalid_argument
  //! unless start_time() <= t0 < t1 <= end_time().
  Motion motion_between(double t0, double t1) const;
  //! The first frame's Motion (dt = 0; speeds of the message whose interval holds t, for the
  //! record: with dt = 0 nothing moves). Throws std::invalid_argument unless covers(t).
  Motion first_motion(double t) const;

  const std::vector<OdometrySample>& samples() const { return samples_; }

 private:
  //! Index k >= 1 of the message whose interval (t_{k-1}, t_k] holds t (1 for t == start).
  std::size_t segment_at(double t) const;

  std::vector<OdometrySample> samples_;
  std::string source_name_;
};

}  // namespace ratslam
