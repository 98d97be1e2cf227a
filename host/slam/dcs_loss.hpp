// Dynamic covariance scaling (Agarwal, Tipaldi, Spinello, Stachniss & Burgard, ICRA 2013) as a
// Ceres loss: DCS scales a constraint's squared error s by w = min(1, 2 phi / (phi + s))^2. A
// loss whose derivative is that weight, rho'(s) = w(s), gives the same iteratively reweighted
// least squares inside Ceres' own robust-loss machinery:
//   rho(s) = s                        for s <= phi
//   rho(s) = 3 phi - 4 phi^2/(phi+s)  beyond (continuous with value phi and slope 1 at s = phi,
//                                     bounded by 3 phi: a far-off loop link stops pulling).
#pragma once

#include <ceres/loss_function.h>

namespace ratslam {

class DcsLoss : public ceres::LossFunction {
 public:
  //! phi > 0: squared (whitened) error up to which a link keeps its full weight.
  explicit DcsLoss(double phi) : phi_(phi) {}
  void Evaluate(double s, double rho[3]) const override;

 private:
  double phi_;
};

}  // namespace ratslam
