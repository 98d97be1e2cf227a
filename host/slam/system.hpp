// RatSlamSystem: the whole per-frame flow, in a fixed order (OpenRatSLAM runs it as ROS nodes
// with no fixed order): view cells -> pose-cell view input -> pose-cell odometry step ->
// experience decision -> experience map dead reckoning, action and relaxation.
#pragma once

#include <cstddef>
#include <memory>
#include <opencv2/core.hpp>
#include <ostream>

#include "ratslam/engine/backend.hpp"
#include "slam/experience_action.hpp"
#include "slam/experience_action_selector.hpp"
#include "slam/experience_map.hpp"
#include "slam/motion.hpp"
#include "slam/pose_cell_network.hpp"
#include "slam/system_config.hpp"
#include "slam/view_cells.hpp"
#include "slam/view_match.hpp"

namespace ratslam {

//! Everything one frame produced; one row of frames.csv.
struct FrameResult {
  std::size_t frame = 0;
  double time = 0.0;  //!< s
  ViewMatch view;
  ExperienceAction action;
  int experience_id = -1;  //!< current experience after the frame
  PoseCellPose pose_cells;
  double map_x = 0.0, map_y = 0.0, map_th = 0.0;  //!< robot pose in the map frame
};

class RatSlamSystem {
 public:
  //! Uses TemplateViewCells (the raw SAD front end). config is validated (throws ParameterError).
  //! backend: runs the template scan and the pose-cell step (null: the cpu backend).
  explicit RatSlamSystem(const SystemConfig& config,
                         std::shared_ptr<engine::ComputeBackend> backend = nullptr);
  //! With another front end's view cells.
  RatSlamSystem(const SystemConfig& config, std::unique_ptr<ViewCells> view_cells,
                std::shared_ptr<engine::ComputeBackend> backend = nullptr);

  //! Processes one frame with its motion (motion.dt = time since the previous frame; 0 on the
  //! first frame, which then runs no odometry step, as OpenRatSLAM skips its first message).
  FrameResult step(const cv::Mat& image, ChannelOrder order, const Motion& motion);

  const ExperienceMap& experience_map() const { return map_; }
  const PoseCellNetwork& pose_cells() const { return pose_cells_; }
  const ViewCells& view_cells() const { return *view_cells_; }
  const SystemConfig& config() const { return config_; }
  const engine::ComputeBackend& backend() const { return *backend_; }

 private:
  SystemConfig config_;
  std::shared_ptr<engine::ComputeBackend> backend_;
  std::unique_ptr<ViewCells> view_cells_;
  PoseCellNetwork pose_cells_;
  ExperienceActionSelector selector_;
  ExperienceMap map_;
  std::size_t frames_ = 0;
  double time_ = 0.0;
};

}  // namespace ratslam
