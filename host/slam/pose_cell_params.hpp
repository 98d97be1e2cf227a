// PoseCellParams: the 3-D pose-cell attractor network, its view injection, and the experience
// decision (OpenRatSLAM section [ratslam], pc_* and vt_* injection keys, exp_delta_pc_threshold).
#pragma once

#include <string>

namespace ratslam {

//! What a view match that names an earlier frame (a sequence match, ViewMatch::sequence) does to
//! the pose cells and the experience decision (`exp_anchor`).
enum class ExperienceAnchorKind {
  kTemplate,  //!< OpenRatSLAM's rule for every match: the template's view cell decides
  kInject,    //!< the frame's experience is the place; energy is injected at its pose-cell pose
  kReseat,    //!< the frame's experience is the place; the packet is moved to its pose-cell pose
};

struct PoseCellParams {
  int pc_dim_xy = 21;                   //!< `pc_dim_xy`: cells per x and y axis (N)
  int pc_dim_th = 36;                   //!< `pc_dim_th`: cells on the heading axis (Ntheta)
  int pc_w_e_dim = 7;                   //!< `pc_w_e_dim`: excitation cube side, cells (odd)
  double pc_w_e_var = 1.0;              //!< `pc_w_e_var`: excitation Gaussian sigma, cells
  int pc_w_i_dim = 5;                   //!< `pc_w_i_dim`: inhibition cube side, cells (odd)
  double pc_w_i_var = 2.0;              //!< `pc_w_i_var`: inhibition Gaussian sigma, cells
  double pc_global_inhib = 0.00002;     //!< `pc_global_inhib`: subtracted from every cell per step
  double pc_cell_x_size = 1.0;          //!< `pc_cell_x_size`: metres per x/y cell
  double pc_vt_inject_energy = 0.15;    //!< `pc_vt_inject_energy`: energy of one view injection
  double pc_vt_restore = 0.05;          //!< `pc_vt_restore`: decay restored per view message
  double vt_active_decay = 1.0;         //!< `vt_active_decay`: decay added while a view is held
  double exp_delta_pc_threshold = 2.0;  //!< `exp_delta_pc_threshold`: cells; beyond it, a new
                                        //!< experience (or a switch to a near one)
  //! `exp_anchor` (ours): "template" (default, OpenRatSLAM: a sequence match is a view match
  //! like any other: the matched template's view cell injects at the pose-cell pose stored when
  //! the template was made, and the experience is the view's nearest by pose-cell distance),
  //! "inject" or "reseat": the experience the robot was on after the matched earlier frame is
  //! the place, so the selector switches to it (linking from the current one, through the loop
  //! gate), and the pose cells get that experience's pose-cell pose instead of the template's:
  //! pc_vt_inject_energy added there without decay ("inject"), or the packet moved there
  //! ("reseat": the grid cleared to one cell). A template names a place only as well as the
  //! front end keeps templates apart; the matched frame names the place the sequence found.
  std::string exp_anchor = "template";
  //! `exp_anchor_energy` (ours), with exp_anchor = inject: the energy added at the anchored
  //! experience's pose-cell pose (the packet's activity sums to 1 after each step).
  double exp_anchor_energy = 0.15;
  //! `exp_anchor_uniqueness` (ours): a sequence match moves the robot to another place (a jump)
  //! only when its uniqueness (ViewMatch::sequence_uniqueness, [sequence] uniqueness_threshold's
  //! units) reaches this; a less unique one anchors only where it continues the place the robot
  //! is at (the target made within exp_anchor_window frames of the current experience), and is
  //! otherwise a template match as under "template". 0: every sequence match anchors. The map
  //! keeps what it is given, so it may ask more of a jump than the view cells ask of a match.
  double exp_anchor_uniqueness = 0.0;
  //! `exp_anchor_window` (ours), frames: how far apart (in the frames that made them) the
  //! anchored and the current experience may be for a match to count as a continuation.
  int exp_anchor_window = 10;
  //! `exp_localise` (ours; `ratslam localise`, RatSlamSystem::localise): which experience a
  //! frame that no anchor places is put on. "nearest" (default, as before): the recognised
  //! view's experience nearest the packet, however far. "mapping": the one a mapping run's rule
  //! (ExperienceActionSelector::select) would take from the experience the last frame was put
  //! on: it while the view is unchanged and the packet within exp_delta_pc_threshold of it, else
  //! the view's nearest other experience within the threshold, else none (where mapping would
  //! make a new experience: the frame is at no place of the map). A weak sequence match then
  //! also anchors only where it continues that experience (exp_anchor_uniqueness), as mapping.
  std::string exp_localise = "nearest";

  //! Throws ParameterError naming the key if a value is out of range.
  void validate() const;
  //! exp_anchor as an enum; throws ParameterError as validate() does.
  ExperienceAnchorKind anchor_kind() const;
  //! exp_localise is "mapping" (validate() checks it is one of the two).
  bool localises_by_mapping_rule() const { return exp_localise == "mapping"; }
};

}  // namespace ratslam
