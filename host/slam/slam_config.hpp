// SlamConfig: the parameters of the RatSLAM core (view templates, pose cells, experience map,
// visual odometry), grouped by the component that uses it. The front ends' and sequence
// matching's parameters are not here: config/system_config.hpp adds them for a whole run.
#pragma once

#include <string>

#include "slam/experience_map_params.hpp"
#include "slam/pose_cell_params.hpp"
#include "slam/view_template_params.hpp"
#include "slam/visual_odometry_params.hpp"

namespace ratslam {

struct SlamConfig {
  std::string topic_root;  //!< `[general] topic_root` (ROS topic prefix; kept for bag input)
  ViewTemplateParams view;
  PoseCellParams pose_cells;
  ExperienceMapParams experience_map;
  VisualOdometryParams visual_odometry;

  //! Validates every group; throws ParameterError naming the first bad key.
  void validate() const {
    view.validate();
    pose_cells.validate();
    experience_map.validate();
    visual_odometry.validate();
  }
};

}  // namespace ratslam
