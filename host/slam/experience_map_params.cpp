#include "slam/experience_map_params.hpp"

#include <limits>

#include "common/parameter_check.hpp"
#include "slam/angle_constants.hpp"

namespace ratslam {

void ExperienceMapParams::validate() const {
  // 0 leaves the map unrelaxed, 1 over-corrects every link by its full error in both nodes;
  // OpenRatSLAM uses 0.5 (each link fully satisfied, half the error moved to each end).
  check_range("exp_correction", exp_correction, 0.0, 1.0);
  check_range("exp_loops", exp_loops, 0, std::numeric_limits<int>::max());
  // check_range also rejects NaN and infinity.
  check_range("exp_initial_em_deg", exp_initial_em_deg, -360.0, 360.0);
  check_range("exp_bounded_loops", exp_bounded_loops, 0, std::numeric_limits<int>::max());
  // 0 is off; a gate tighter than a millimetre would reject every loop.
  if (exp_loop_gate_m != 0.0) check_range("exp_loop_gate_m", exp_loop_gate_m, 1e-3, 1e9);
  check_range("exp_loop_gate_fraction", exp_loop_gate_fraction, 0.0, 1e3);
  // 0 is off; a heading difference never exceeds pi.
  if (exp_loop_gate_rad != 0.0) check_range("exp_loop_gate_rad", exp_loop_gate_rad, 1e-6, kPi);
  check_range("exp_loop_gate_rad_per_m", exp_loop_gate_rad_per_m, 0.0, 1e3);
  solver_kind();
  robust_kind();
  check_range("map_robust_scale", map_robust_scale, 1e-6, 1e6);
  check_range("map_link_sigma_m", map_link_sigma_m, 1e-9, 1e6);
  check_range("map_link_sigma_rad", map_link_sigma_rad, 1e-9, 10.0);
  check_range("map_loop_sigma_m", map_loop_sigma_m, 1e-9, 1e6);
  check_range("map_loop_sigma_rad", map_loop_sigma_rad, 1e-9, 10.0);
  check_range("map_solver_iterations", map_solver_iterations, 1, 100000);
  // A region holds at least the new link's two ends; 0 is off (the whole graph).
  if (map_local_size != 0)
    check_range("map_local_size", map_local_size, 2, std::numeric_limits<int>::max());
  check_range("map_final_solve", map_final_solve, 0, 1);
}

MapSolverKind ExperienceMapParams::solver_kind() const {
  if (map_solver == "relax") return MapSolverKind::kRelax;
  if (map_solver == "ceres") return MapSolverKind::kCeres;
  throw ParameterError("parameter 'map_solver' = '" + map_solver +
                       "' is not a map solver (relax, ceres)");
}

LoopRobustKind ExperienceMapParams::robust_kind() const {
  if (map_robust == "none") return LoopRobustKind::kNone;
  if (map_robust == "huber") return LoopRobustKind::kHuber;
  if (map_robust == "cauchy") return LoopRobustKind::kCauchy;
  if (map_robust == "dcs") return LoopRobustKind::kDcs;
  if (map_robust == "switchable") return LoopRobustKind::kSwitchable;
  throw ParameterError("parameter 'map_robust' = '" + map_robust +
                       "' is not a loop-link treatment (none, huber, cauchy, dcs, switchable)");
}

}  // namespace ratslam
