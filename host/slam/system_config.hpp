// SystemConfig: every parameter of the RatSLAM system, grouped by the component that uses it.
// Filled from an OpenRatSLAM INI file or a preset by host/io/ini_config.hpp.
#pragma once

#include <string>

#include "frontends/hsi_params.hpp"
#include "sequence_matching/sequence_params.hpp"
#include "slam/experience_map_params.hpp"
#include "slam/pose_cell_params.hpp"
#include "slam/view_template_params.hpp"
#include "slam/visual_odometry_params.hpp"

namespace ratslam {

struct SystemConfig {
  std::string topic_root;  //!< `[general] topic_root` (ROS topic prefix; kept for bag input)
  ViewTemplateParams view;
  PoseCellParams pose_cells;
  ExperienceMapParams experience_map;
  VisualOdometryParams visual_odometry;
  //! `[hsi]`: the HSI front end (--frontend hsi); unused by the other front ends.
  frontends::HsiPreprocessorParams hsi;
  //! `[sequence]`: sequence matching (`ratslam match`, `--sequence L`); off by default (length 0).
  sequence_matching::SequenceParams sequence;

  //! Validates every group; throws ParameterError naming the first bad key.
  void validate() const {
    view.validate();
    pose_cells.validate();
    experience_map.validate();
    visual_odometry.validate();
    hsi.validate();
    sequence.validate();
  }
};

}  // namespace ratslam
