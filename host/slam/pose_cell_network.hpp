// PoseCellNetwork: the wrapped 3-D continuous attractor network of RatSLAM (x, y, heading).
// Per frame: view injection (on_view), then the odometry step (excite, inhibit, global
// inhibition, normalise, path integration, best-pose decoding). The attractor dynamics run in
// the compute backend (engine posecell_step); path integration, injection and decoding stay
// here. The grid layout is [th][y][x], contiguous.
//
// Axis/heading convention (that of OpenRatSLAM's posecell_network.cpp, checked against its
// rotate-shift-unrotate path integration): heading layer k stands for dir = k*2pi/Ntheta, and
// translating by v cells moves the packet by (dx, dy) = (v sin(dir), v cos(dir)) in
// (x = fastest array index, y = middle index). So layer 0 moves +y, layer Ntheta/4 moves +x,
// layer Ntheta/2 moves -y. Positive vrot raises the heading index. The pose-cell frame is thus a
// mirror image of the experience map's (x += v cos, y += v sin); only distances within the
// pose-cell frame are used, and a mirror preserves them.
#pragma once

#include <memory>
#include <ostream>
#include <vector>

#include "ratslam/engine/backend.hpp"
#include "slam/pose_cell_params.hpp"

namespace ratslam {

//! Sub-cell pose of the activity packet, in cells: x, y in [0, N), th in [0, Ntheta).
struct PoseCellPose {
  double x = 0.0;
  double y = 0.0;
  double th = 0.0;
};

inline void PrintTo(const PoseCellPose& p, std::ostream* os) {
  *os << "PoseCellPose{" << p.x << ", " << p.y << ", " << p.th << "}";
}

//! Everything a PoseCellNetwork carries from frame to frame (the map store saves it).
struct PoseCellState {
  struct ViewCell {
    double x = 0.0, y = 0.0, th = 0.0;  //!< pose-cell pose stored when the view cell was made
    double decay = 0.0;                 //!< its injection decay
  };
  std::vector<double> activity;  //!< the grid, [th][y][x]
  std::vector<ViewCell> views;   //!< per view cell, by id
  int current_view = -1;         //!< view cell of the last message (-1 before the first)
  double view_delta_th_cells = 0.0;
  PoseCellPose best;
};

class PoseCellNetwork {
 public:
  //! Starts with a single active cell = 1 at (floor(N/2), floor(N/2), floor(Ntheta/2)).
  //! backend runs the attractor step (null: a cpu backend of its own).
  explicit PoseCellNetwork(const PoseCellParams& params,
                           std::shared_ptr<engine::ComputeBackend> backend = nullptr);

  //! View-cell input for this frame (OpenRatSLAM on_view_template): a new id stores the current
  //! best pose for it; a known id not among the 10 newest injects energy at its stored pose
  //! (rounded to the nearest cell, heading offset by relative_rad), scaled by its decay. Every
  //! message then restores every template's decay by pc_vt_restore (floor vt_active_decay).
  //! Throws std::invalid_argument if is_new and view_id != count, if a known id is not below
  //! count, or if relative_rad is not finite.
  //! inject = false keeps every other effect of the message (the view's record, decays, heading
  //! offset, current view) but adds no energy: the place comes from elsewhere (anchor()).
  void on_view(int view_id, bool is_new, double relative_rad, bool inject = true);

  //! A place named by an earlier frame (exp_anchor): `pose` is that place's pose-cell pose
  //! (uncorrected, as the selector stores it); the heading is offset by the last view message's
  //! view_delta_th_cells, as a view injection's is. kInject adds exp_anchor_energy at the
  //! nearest cell (no decay: the evidence is a whole sequence, not a held view); kReseat clears
  //! the grid to that one cell = 1 and makes it best(). kTemplate does nothing. Throws
  //! std::invalid_argument for a non-finite pose.
  void anchor(const PoseCellPose& pose, ExperienceAnchorKind kind);

  //! Odometry step over one frame: excitation, inhibition, global inhibition, normalisation,
  //! translation by vtrans*dt metres along each layer's heading, rotation by vrot*dt rad, then
  //! best-pose decoding. A translation of one cell or more per step is split into sub-steps of
  //! under one cell (OpenRatSLAM's weights go negative there). Throws std::invalid_argument on
  //! non-finite inputs or dt < 0.
  void on_odometry(double vtrans, double vrot, double dt);

  //! The packet's decoded pose after the last step (initially the start cell).
  const PoseCellPose& best() const { return best_; }

  //! Heading offset, in cells, of the last view message (rel_rad*Ntheta/(2pi); 0 for a new view
  //! or when not panoramic). Feeds the experience decision.
  double view_delta_th_cells() const { return vt_delta_pc_th_; }

  //! The activity grid, [th][y][x]: index x + N*(y + N*th).
  const std::vector<double>& activity() const { return cells_; }
  std::vector<double>& mutable_activity() { return cells_; }

  //! Runs only the attractor dynamics (excite, inhibit, global inhibit, normalise) on the grid.
  //! If nothing survives global inhibition (sum 0, which OpenRatSLAM only asserts against), the
  //! grid is reset to a single cell = 1 at best() rounded to the nearest cell.
  void attractor_step();
  //! Path integration only (translation then rotation); see on_odometry.
  void path_integrate(double vtrans, double vrot, double dt);
  //! Recomputes best() from the grid (argmax, then circular mean over the +-3 box).
  void find_best();

  const PoseCellParams& params() const { return params_; }

  PoseCellState state() const;
  //! PoseCellState::views and current_view without copying them (a store saves the changed ones).
  const std::vector<PoseCellState::ViewCell>& views() const { return views_; }
  int current_view() const { return current_view_; }
  //! Continues from a saved state: afterwards the network behaves exactly as the one that wrote
  //! it. Throws std::invalid_argument (leaving the network unchanged) for a grid of another size,
  //! a non-finite value, or a current view that is not a stored view cell.
  void restore(const PoseCellState& state);

  //! The normalised kernels, [dth][dy][dx] on cubes of side pc_w_e_dim / pc_w_i_dim.
  const std::vector<double>& excite_weights() const { return excite_weights_; }
  const std::vector<double>& inhibit_weights() const { return inhibit_weights_; }

  //! Most cells one odometry step may translate; beyond it on_odometry throws (the sub-steps
  //! of under one cell would take unbounded time, and the packet would have wrapped many times).
  static constexpr double kMaxTranslationCells = 1024.0;

 private:
  using ViewCellRecord = PoseCellState::ViewCell;

  void translate_layers(double cells);  // |cells| < 1; signed
  void rotate_layers(double cells);
  void reset_to_best();
  static void check_odometry(double vtrans, double vrot, double dt);
  int index(int x, int y, int th) const { return x + n_ * (y + n_ * th); }

  int n_ = 0;    // pc_dim_xy
  int nth_ = 0;  // pc_dim_th

  PoseCellParams params_;
  std::vector<double> cells_;
  std::vector<double> excite_weights_;   // w_e_dim^3, sums to 1
  std::vector<double> inhibit_weights_;  // w_i_dim^3, sums to 1
  std::shared_ptr<engine::ComputeBackend> backend_;
  engine::PoseCellStepParams step_params_;  // kernels and sizes handed to the backend
  std::vector<double> scratch_;             // same size as cells_
  std::vector<double> xy_sin_, xy_cos_, th_sin_, th_cos_;  // decoding lookups, angle 2pi(i+1)/N
  std::vector<ViewCellRecord> views_;
  int current_view_ = -1;
  double vt_delta_pc_th_ = 0.0;
  PoseCellPose best_;
};

}  // namespace ratslam
