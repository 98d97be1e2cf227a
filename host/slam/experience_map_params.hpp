// ExperienceMapParams: graph relaxation and dead reckoning of the experience map
// (OpenRatSLAM section [ratslam], exp_* keys), and our choice of map back end (map_* keys).
#pragma once

#include <string>

namespace ratslam {

//! How the experience map makes its poses agree with its links.
enum class MapSolverKind {
  kRelax,  //!< OpenRatSLAM's relaxation (exp_correction, exp_loops)
  kCeres,  //!< a 2-D pose graph solved with Ceres after each loop link (slam/pose_graph_solver)
};

//! How the Ceres back end treats loop links (odometry links are always plain least squares).
enum class LoopRobustKind {
  kNone,        //!< plain least squares: every loop link trusted
  kHuber,       //!< Huber loss
  kCauchy,      //!< Cauchy loss
  kDcs,         //!< dynamic covariance scaling (Agarwal et al. 2013)
  kSwitchable,  //!< switchable constraints (Suenderhauf & Protzel 2012)
};

struct ExperienceMapParams {
  double exp_correction = 0.5;     //!< `exp_correction`: fraction of a link's error corrected
  int exp_loops = 10;              //!< `exp_loops`: relaxation passes after each action
  double exp_initial_em_deg = 90;  //!< `exp_initial_em_deg`: initial map heading, degrees
  //! `exp_bounded_loops` (ours): 0 runs exp_loops passes after every action (OpenRatSLAM); N > 0
  //! runs none except after an action that adds a loop link, then N passes, so a frame without
  //! a loop costs nothing however large the map.
  int exp_bounded_loops = 0;
  //! `exp_loop_gate_m` (ours), m: 0 (default) accepts every loop link the pose cells propose
  //! (OpenRatSLAM). > 0 rejects a loop link when the map distance between the robot (its current
  //! experience plus the dead reckoning since) and the experience it would link to exceeds
  //! exp_loop_gate_m + exp_loop_gate_fraction * (distance travelled since that experience was
  //! made): a place the map puts much farther away than odometry could have drifted is a false
  //! match the pose-cell torus let through (it wraps: far places share cells). The selector then
  //! tries the next experience of the view, or makes a new one.
  double exp_loop_gate_m = 0.0;
  //! `exp_loop_gate_fraction` (ours), m per m travelled: how fast that bound grows with the
  //! odometry driven since the linked experience was made (its possible drift). Used only when
  //! exp_loop_gate_m > 0.
  double exp_loop_gate_fraction = 0.1;
  //! `exp_loop_gate_rad` (ours), rad: 0 (default) off. > 0 rejects a loop link when the robot's
  //! map heading and the heading of the experience it would link to differ by more than this:
  //! the link would join the two poses as one, so a place seen again from the other direction
  //! (an external front end's match of the same spot passed the other way) would turn the map
  //! half round there. The bound grows by exp_loop_gate_rad_per_m with the distance travelled
  //! since that experience was made (the odometry's heading drift). Independent of
  //! exp_loop_gate_m (either or both may be on).
  double exp_loop_gate_rad = 0.0;
  //! `exp_loop_gate_rad_per_m` (ours), rad per m travelled: how fast that heading bound grows.
  //! Used only when exp_loop_gate_rad > 0.
  double exp_loop_gate_rad_per_m = 0.0;
  //! Either part of the loop-link gate is on.
  bool loop_gate_on() const { return exp_loop_gate_m > 0.0 || exp_loop_gate_rad > 0.0; }

  //! `map_solver` (ours): "relax" (OpenRatSLAM's relaxation) or "ceres" (pose graph).
  std::string map_solver = "relax";
  //! `map_robust` (ceres): none, huber, cauchy, dcs or switchable (see LoopRobustKind).
  std::string map_robust = "dcs";
  //! `map_robust_scale` (ceres): error of a loop link, in standard deviations, beyond which it
  //! is down-weighted (Huber/Cauchy width; DCS and switchable constraints: phi = scale^2).
  //! dcs at 3 was picked on TUC Lecture Hall (docs/results.md).
  double map_robust_scale = 3.0;
  //! `map_link_sigma_m` (ceres): standard deviation of an odometry link's position, m.
  double map_link_sigma_m = 0.1;
  //! `map_link_sigma_rad` (ceres): standard deviation of an odometry link's heading, rad.
  double map_link_sigma_rad = 0.05;
  //! `map_loop_sigma_m` (ceres): the same for a loop link, m: a recognised place is only
  //! roughly where the robot was when it learned it.
  double map_loop_sigma_m = 0.5;
  //! `map_loop_sigma_rad` (ceres): a loop link's heading, rad.
  double map_loop_sigma_rad = 0.2;
  //! `map_solver_iterations` (ceres): most Levenberg-Marquardt iterations per solve.
  int map_solver_iterations = 20;
  //! `map_local_size` (ceres, ours): 0 (default) solves the whole graph after every loop link.
  //! N >= 2 solves only the N experiences nearest the new link's two ends (breadth first over
  //! the links, slam/loop_region.hpp), holding the experiences just outside them where they are,
  //! so a loop closure costs O(N) however large the map; the whole graph is then solved once at
  //! the end of a run (map_final_solve) or on request (ExperienceMap::solve_whole()).
  int map_local_size = 0;
  //! `map_final_solve` (ceres, ours): 1 (default) ends a run with map_local_size > 0 by one
  //! whole-graph solve, so that the final map is the least-squares map; 0 leaves the map as the
  //! last local solve left it. No effect with map_local_size 0 (the last loop solved it whole).
  int map_final_solve = 1;

  //! Throws ParameterError naming the key if a value is out of range or a name is unknown.
  void validate() const;
  //! map_solver / map_robust as enums; throw ParameterError as validate() does.
  MapSolverKind solver_kind() const;
  LoopRobustKind robust_kind() const;
};

}  // namespace ratslam
