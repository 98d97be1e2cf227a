#include "pipeline/trajectory_recorder.hpp"

#include <cmath>
#include <stdexcept>

namespace ratslam {

void TrajectoryRecorder::add(const Motion& motion, const FrameResult& result) {
  th_ += motion.vrot * motion.dt;
  x_ += motion.vtrans * motion.dt * std::cos(th_);
  y_ += motion.vtrans * motion.dt * std::sin(th_);
  const double t = time_origin_ + result.time;
  times_.push_back(t);
  experience_ids_.push_back(result.experience_id);
  online_.push_back({t, result.map_x, result.map_y});
  dead_reckoning_.push_back({t, x_, y_});
}

TrajectoryAccuracy TrajectoryRecorder::evaluate(const ExperienceMap& map,
                                                const std::vector<eval::TimedPosition>& truth,
                                                const std::string& truth_name,
                                                const eval::TrajectoryErrorParams& params) const {
  std::vector<eval::TimedPosition> final_map;
  for (std::size_t i = 0; i < times_.size(); ++i) {
    const int id = experience_ids_[i];
    if (id < 0) continue;  // before the first experience: no map position to judge
    final_map.push_back({times_[i], map.experiences()[id].x, map.experiences()[id].y});
  }
  if (final_map.empty()) throw std::invalid_argument("the run made no experience to judge");
  TrajectoryAccuracy accuracy;
  accuracy.final_map = eval::absolute_trajectory_error(final_map, truth, truth_name, params);
  accuracy.online = eval::absolute_trajectory_error(online_, truth, truth_name, params);
  accuracy.dead_reckoning =
      eval::absolute_trajectory_error(dead_reckoning_, truth, truth_name, params);
  return accuracy;
}

}  // namespace ratslam
