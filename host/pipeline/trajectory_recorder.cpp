#include "pipeline/trajectory_recorder.hpp"

#include <cmath>
#include <stdexcept>

namespace ratslam {

void TrajectoryRecorder::add(const Motion& motion, const FrameResult& result,
                             const ExperienceMap& map) {
  th_ += motion.vrot * motion.dt;
  x_ += motion.vtrans * motion.dt * std::cos(th_);
  y_ += motion.vtrans * motion.dt * std::sin(th_);
  const double t = time_origin_ + result.time;
  times_.push_back(t);
  experience_ids_.push_back(result.experience_id);
  double ox = 0.0, oy = 0.0;
  if (result.experience_id >= 0) {
    const Experience& e = map.experiences()[result.experience_id];
    const double dx = result.map_x - e.x, dy = result.map_y - e.y;
    ox = std::cos(e.th) * dx + std::sin(e.th) * dy;
    oy = -std::sin(e.th) * dx + std::cos(e.th) * dy;
  }
  offset_x_.push_back(ox);
  offset_y_.push_back(oy);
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
    const Experience& e = map.experiences()[id];
    const double c = std::cos(e.th), s = std::sin(e.th);
    final_map.push_back({times_[i], e.x + c * offset_x_[i] - s * offset_y_[i],
                         e.y + s * offset_x_[i] + c * offset_y_[i]});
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
