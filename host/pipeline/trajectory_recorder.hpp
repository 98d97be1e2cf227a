// TrajectoryRecorder: the three trajectories a run is judged by against metric ground truth
// (--trajectory-gt), collected frame by frame:
//  * final map: each frame's experience at its position in the final, relaxed map, plus where the
//    robot was relative to that experience at the time (in the experience's own heading), so
//    that frames between experiences are not snapped onto them (what the map says, in
//    hindsight, about where the robot was);
//  * online: the robot pose the system reported at that frame (map_x, map_y);
//  * dead reckoning: the frames' motions integrated as the experience map integrates them (turn,
//    then move), the baseline without any loop closure.
#pragma once

#include <string>
#include <vector>

#include "eval/trajectory_error.hpp"
#include "slam/experience_map.hpp"
#include "slam/motion.hpp"
#include "slam/system.hpp"

namespace ratslam {

struct TrajectoryAccuracy {
  eval::TrajectoryError final_map;
  eval::TrajectoryError online;
  eval::TrajectoryError dead_reckoning;
};

class TrajectoryRecorder {
 public:
  //! time_origin: the input's clock at the first frame (s), so that frame times match the
  //! ground truth's (FrameResult::time starts at 0).
  explicit TrajectoryRecorder(double time_origin) : time_origin_(time_origin) {}

  //! One frame, in order: its motion, what the system made of it, and the map after it.
  void add(const Motion& motion, const FrameResult& result, const ExperienceMap& map);

  //! The three errors against `truth` (named `truth_name` in messages); see
  //! eval::absolute_trajectory_error for what it throws.
  TrajectoryAccuracy evaluate(const ExperienceMap& map,
                              const std::vector<eval::TimedPosition>& truth,
                              const std::string& truth_name,
                              const eval::TrajectoryErrorParams& params) const;

 private:
  double time_origin_;
  std::vector<double> times_;
  std::vector<int> experience_ids_;
  std::vector<double> offset_x_, offset_y_;  //!< robot from its experience, experience frame, m
  std::vector<eval::TimedPosition> online_, dead_reckoning_;
  double x_ = 0.0, y_ = 0.0, th_ = 0.0;
};

}  // namespace ratslam
