// ExperienceActionSelector: the pose-cell side of the experience map (OpenRatSLAM's
// PosecellNetwork::get_action). Keeps each experience's pose-cell coordinates and template,
// and decides per frame whether to create an experience, close a loop, or do nothing.
#pragma once

#include <vector>

#include "slam/experience_action.hpp"
#include "slam/pose_cell_network.hpp"
#include "slam/pose_cell_params.hpp"

namespace ratslam {

class ExperienceActionSelector {
 public:
  explicit ExperienceActionSelector(const PoseCellParams& params);

  //! Decision for one frame, after the pose-cell step. `best` is the network's decoded pose,
  //! `view_id` the active view cell, `view_delta_th_cells` the network's view heading offset.
  //! No view yet: kNone. No experiences: kCreateNode. Else delta_pc (toroidal distance, theta
  //! taken as best.th - view_delta_th_cells) against the current experience: if the view has no
  //! experience -> kCreateNode; if delta_pc > threshold or the view changed, the nearest other
  //! experience of this view within the threshold -> kCreateEdge, else kCreateNode; else kNone.
  ExperienceAction select(const PoseCellPose& best, int view_id, double view_delta_th_cells);

  int current_experience() const { return current_; }
  std::size_t size() const { return experiences_.size(); }

 private:
  struct Record {
    PoseCellPose pose;
    int view_id;
  };
  double distance(const PoseCellPose& a, const PoseCellPose& b) const;

  PoseCellParams params_;
  std::vector<Record> experiences_;
  std::vector<std::vector<int>> experiences_of_view_;
  int current_ = -1;
  int previous_view_ = -1;
};

}  // namespace ratslam
