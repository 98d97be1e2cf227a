#include "pipeline/trajectory_sink.hpp"

#include "eval/trajectory_csv.hpp"

namespace ratslam {

TrajectorySink::TrajectorySink(const std::string& ground_truth,
                               const eval::TrajectoryErrorParams& params, double time_origin)
    : ground_truth_name_(ground_truth), params_(params), recorder_(time_origin) {
  params_.validate();
  truth_ = eval::load_trajectory_ground_truth(ground_truth);
}

void TrajectorySink::add(const FrameEvent& event) {
  recorder_.add(event.motion, *event.mapped, event.system.experience_map());
}

void TrajectorySink::finish(const RatSlamSystem& system, const std::filesystem::path& out) {
  accuracy_ = recorder_.evaluate(system.experience_map(), truth_, ground_truth_name_, params_);
  eval::write_trajectory_csv(accuracy_->final_map, (out / "trajectory.csv").string());
}

std::vector<PlottedPoint> TrajectorySink::truth_in_map() const {
  std::vector<PlottedPoint> points;
  if (!accuracy_) return points;
  const eval::RigidAlignment to_map = eval::inverse_alignment(accuracy_->final_map.alignment);
  for (const eval::ComparedPosition& p : accuracy_->final_map.compared) {
    const eval::TimedPosition q = eval::apply_alignment(to_map, {p.time, p.truth_x, p.truth_y});
    points.push_back({q.x, q.y});
  }
  return points;
}

}  // namespace ratslam
