// ExperienceActionSelector: the pose-cell side of the experience map (OpenRatSLAM's
// PosecellNetwork::get_action). Keeps each experience's pose-cell coordinates and template,
// and decides per frame whether to create an experience, close a loop, or do nothing.
#pragma once

#include <functional>
#include <utility>
#include <vector>

#include "slam/experience_action.hpp"
#include "slam/pose_cell_network.hpp"
#include "slam/pose_cell_params.hpp"

namespace ratslam {

//! Everything an ExperienceActionSelector carries from frame to frame (the map store saves it).
struct ExperienceSelectorState {
  struct Experience {
    PoseCellPose pose;  //!< pose-cell pose the experience was made at
    int view_id = -1;   //!< its view cell
  };
  std::vector<Experience> experiences;  //!< by experience id
  int current = -1;                     //!< current experience (-1 before the first)
  int previous_view = -1;               //!< view cell of the last frame
};

//! Whether a loop link to this experience may be made (the experience map's consistency gate).
using LoopLinkGate = std::function<bool(int experience_id)>;

class ExperienceActionSelector {
 public:
  explicit ExperienceActionSelector(const PoseCellParams& params);

  //! Decision for one frame, after the pose-cell step. `best` is the network's decoded pose,
  //! `view_id` the active view cell, `view_delta_th_cells` the network's view heading offset.
  //! No view yet: kNone. No experiences: kCreateNode. Else delta_pc (toroidal distance, theta
  //! taken as best.th - view_delta_th_cells) against the current experience: if the view has no
  //! experience -> kCreateNode; if delta_pc > threshold or the view changed, the nearest other
  //! experience of this view within the threshold -> kCreateEdge, else kCreateNode; else kNone.
  //! Detached (detach(): no current experience while experiences exist), the nearest
  //! experience of the view within the threshold -> kSetNode (nothing to link from), else
  //! kCreateNode.
  //! `gate` (if set) is asked about each experience within the threshold, nearest first, and
  //! the nearest it accepts is linked to; if it accepts none -> kCreateNode.
  //! `anchor` >= 0 (exp_anchor: the experience that names the earlier frame a sequence matched,
  //! whatever its view) replaces the pose-cell rule: the current experience -> kNone; else
  //! kCreateEdge to it (kSetNode detached) if the gate accepts it; rejected by the gate, the
  //! rule above decides as if there were none.
  ExperienceAction select(const PoseCellPose& best, int view_id, double view_delta_th_cells,
                          const LoopLinkGate& gate = {}, int anchor = -1);
  //! The pose-cell pose experience `id` was made at. Throws std::out_of_range for an unknown id.
  const PoseCellPose& experience_pose(int id) const { return experiences_.at(id).pose; }

  //! No current experience and no previous view: the next frame's view is taken as new, and a
  //! recognised one switches to its experience without a link (a new session: map_session).
  void detach();

  //! Localisation without learning: the experience of view `view_id` nearest to `best` (heading
  //! corrected as in select), whatever the distance; -1 if the view has none. `distance`
  //! (if not null) receives the pose-cell distance to it.
  int nearest_experience(const PoseCellPose& best, int view_id, double view_delta_th_cells,
                         double* distance) const;

  //! Localisation by the mapping rule (PoseCellParams::exp_localise = mapping): the experience
  //! select() would put the robot on for view `view_id` without an anchor, from experience
  //! `current` (-1: none) after view `previous_view`, without learning and without the loop
  //! gate: `current` while the view is unchanged and the packet is within
  //! exp_delta_pc_threshold of it, else the view's nearest other experience within the
  //! threshold, else -1 (where select() makes a new experience). `distance` (if not null)
  //! receives the pose-cell distance to the result (infinity for -1).
  int localise_by_mapping_rule(const PoseCellPose& best, int view_id, double view_delta_th_cells,
                               int current, int previous_view, double* distance) const;

  //! Pose-cell distance from `best` (heading corrected as in select) to experience `id`.
  //! Throws std::out_of_range for an unknown id.
  double distance_to(const PoseCellPose& best, int id, double view_delta_th_cells) const;

  int current_experience() const { return current_; }
  std::size_t size() const { return experiences_.size(); }

  ExperienceSelectorState state() const;
  //! ExperienceSelectorState::experiences and previous_view without copying them.
  const std::vector<ExperienceSelectorState::Experience>& experiences() const {
    return experiences_;
  }
  int previous_view() const { return previous_view_; }
  //! Continues from a saved state. Throws std::invalid_argument (leaving the selector
  //! unchanged) for a negative view id, a non-finite pose or a current experience it lacks.
  void restore(const ExperienceSelectorState& state);

 private:
  using Record = ExperienceSelectorState::Experience;
  double distance(const PoseCellPose& a, const PoseCellPose& b) const;
  //! The stored poses are uncorrected; the current heading is taken back by the view's offset so
  //! that a panoramic view seen rotated still matches its experience.
  PoseCellPose heading_corrected(const PoseCellPose& best, double view_delta_th_cells) const;
  //! View `view_id`'s experience nearest `corrected` (a heading-corrected pose) but `excluded`,
  //! the first in creation order among equals, and its distance; (-1, infinity) if none.
  std::pair<int, double> nearest_of_view(const PoseCellPose& corrected, int view_id,
                                         int excluded) const;

  PoseCellParams params_;
  std::vector<Record> experiences_;
  std::vector<std::vector<int>> experiences_of_view_;
  int current_ = -1;
  int previous_view_ = -1;
};

}  // namespace ratslam
