#include "slam/dcs_loss.hpp"

namespace ratslam {

void DcsLoss::Evaluate(double s, double rho[3]) const {
  if (s <= phi_) {
    rho[0] = s;
    rho[1] = 1.0;
    rho[2] = 0.0;
    return;
  }
  const double q = phi_ + s;
  const double p2 = phi_ * phi_;
  rho[0] = 3.0 * phi_ - 4.0 * p2 / q;
  rho[1] = 4.0 * p2 / (q * q);
  rho[2] = -8.0 * p2 / (q * q * q);
}

}  // namespace ratslam
