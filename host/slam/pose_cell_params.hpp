// PoseCellParams: the 3-D pose-cell attractor network, its view injection, and the experience
// decision (OpenRatSLAM section [ratslam], pc_* and vt_* injection keys, exp_delta_pc_threshold).
#pragma once

namespace ratslam {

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

  //! Throws ParameterError naming the key if a value is out of range.
  void validate() const;
};

}  // namespace ratslam
