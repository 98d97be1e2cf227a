#include "slam/system.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace ratslam {

namespace {
std::shared_ptr<engine::ComputeBackend> or_cpu(std::shared_ptr<engine::ComputeBackend> backend) {
  return backend ? std::move(backend) : engine::create_backend(engine::BackendKind::kCpu);
}
}  // namespace

RatSlamSystem::RatSlamSystem(const SystemConfig& config,
                             std::shared_ptr<engine::ComputeBackend> backend)
    : RatSlamSystem(config, nullptr, or_cpu(std::move(backend))) {}

RatSlamSystem::RatSlamSystem(const SystemConfig& config, std::unique_ptr<ViewCells> view_cells,
                             std::shared_ptr<engine::ComputeBackend> backend)
    : config_((config.validate(), config)),
      backend_(or_cpu(std::move(backend))),
      view_cells_(view_cells ? std::move(view_cells)
                             : std::make_unique<TemplateViewCells>(config.view, backend_)),
      pose_cells_(config.pose_cells, backend_),
      selector_(config.pose_cells),
      map_(config.experience_map) {}

FrameResult RatSlamSystem::step(const cv::Mat& image, ChannelOrder order, const Motion& motion) {
  if (!std::isfinite(motion.vtrans) || !std::isfinite(motion.vrot) || !std::isfinite(motion.dt))
    throw std::invalid_argument("odometry of frame " + std::to_string(frames_) + " is not finite");
  if (motion.dt < 0)
    throw std::invalid_argument("odometry of frame " + std::to_string(frames_) +
                                " has a negative time step");

  FrameResult result;
  result.frame = frames_;
  time_ += motion.dt;
  result.time = time_;

  result.view = view_cells_->process(image, order);
  pose_cells_.on_view(result.view.id, result.view.is_new, result.view.relative_rad);

  // OpenRatSLAM runs the dynamics on every odometry message except the first.
  if (frames_ > 0) pose_cells_.on_odometry(motion.vtrans, motion.vrot, motion.dt);
  map_.on_odometry(motion.vtrans, motion.vrot, motion.dt);

  result.action =
      selector_.select(pose_cells_.best(), result.view.id, pose_cells_.view_delta_th_cells());
  map_.apply(result.action, result.view.id);
  // The semantic map: what the front end saw is attached where the robot now is.
  if (map_.current_id() >= 0)
    for (MapObject object : view_cells_->last_frame_objects()) {
      object.experience_id = map_.current_id();
      object.frame = frames_;
      map_.add_object(object);
    }

  result.experience_id = map_.current_id();
  result.pose_cells = pose_cells_.best();
  result.map_x = map_.robot_x();
  result.map_y = map_.robot_y();
  result.map_th = map_.robot_th();
  ++frames_;
  return result;
}

}  // namespace ratslam
