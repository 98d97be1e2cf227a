// Pose-cell step: the attractor dynamics of the wrapped 3-D pose-cell grid in one call:
// excitation (A <- A (*) We), inhibition (A <- A - A (*) Wi, on the excited field), global
// inhibition (A <- max(A - g, 0)) and normalisation (A <- A / sum A). Path integration and
// view injection stay on the host.
#pragma once

#include <vector>

namespace ratslam::engine {

//! Grid layout [th][y][x]: index x + dim_xy*(y + dim_xy*th); every axis wraps.
struct PoseCellStepParams {
  int dim_xy = 0;                       //!< cells along x and y
  int dim_th = 0;                       //!< cells along heading
  int excite_dim = 0;                   //!< excitation cube side (odd)
  int inhibit_dim = 0;                  //!< inhibition cube side (odd)
  std::vector<double> excite_weights;   //!< excite_dim^3, [dth][dy][dx], centred
  std::vector<double> inhibit_weights;  //!< inhibit_dim^3
  double global_inhibition = 0.0;

  void validate() const;  //!< throws std::invalid_argument naming the field
};

//! The normalised isotropic 3-D Gaussian exp(-|d|^2/(2 sigma^2)) on a cube of odd `side`,
//! [dth][dy][dx], summing to 1: the excitation and inhibition weights of the pose cells.
//! Throws std::invalid_argument unless side is odd and >= 1 and sigma > 0.
std::vector<double> gaussian_kernel_3d(int side, double sigma);

}  // namespace ratslam::engine
