// CeresPoseGraphSolver: the experience graph as a 2-D pose graph (x, y, heading per experience),
// solved with Ceres' Levenberg-Marquardt and sparse Cholesky. Each link is a relative-pose
// measurement, written exactly as relaxation reads it (`to` at from + d along from.th +
// heading_rad, `to`'s heading = from.th + facing_rad), whitened by map_link_sigma_m /
// map_link_sigma_rad (odometry) or map_loop_sigma_m / map_loop_sigma_rad (loops). Odometry links
// are plain least squares; loop links get map_robust. The first experience is held fixed (the
// gauge).
//
// Incremental: the Ceres problem is kept between solves and only the links added since the last
// one are appended, in creation order, so a problem built in one go from a restored graph is the
// same problem, block for block. Warm-started: each solve starts from the map's current poses.
// Switch variables (switchable constraints) restart at 1 on every solve, so nothing but the
// graph and the poses decides the result (the map store needs to save nothing more).
//
// Local (solve_local, map_local_size N > 0): a new problem per loop link holding only the N
// experiences nearest the link's ends and the links touching them, the experiences beyond
// held constant; the whole-graph problem is then built only when a whole solve is asked for.
//
// Every solve's Ceres summary is checked: a result Ceres does not call usable (a failure) is not
// written back, and one stopped by the iteration cap is reported as not converged.
#pragma once

#include <memory>
#include <vector>

#include "slam/experience_map_params.hpp"
#include "slam/pose_graph_solver.hpp"

namespace ratslam {

class CeresPoseGraphSolver : public PoseGraphSolver {
 public:
  //! Uses params' map_robust, map_robust_scale, map_link_sigma_*, map_solver_iterations,
  //! map_local_size (validated: throws ParameterError).
  explicit CeresPoseGraphSolver(const ExperienceMapParams& params);
  ~CeresPoseGraphSolver() override;

  PoseGraphSolveReport solve(std::vector<Experience>& experiences,
                             const std::vector<ExperienceLink>& links) override;
  //! With map_local_size 0, solve().
  PoseGraphSolveReport solve_local(std::vector<Experience>& experiences,
                                   const std::vector<ExperienceLink>& links,
                                   std::size_t loop) override;
  std::unique_ptr<PoseGraphSolver> fresh() const override;

  //! Loop links seen so far (every link but the ones that created an experience).
  std::size_t loop_links() const;

 private:
  struct Problem;
  ExperienceMapParams params_;
  std::unique_ptr<Problem> problem_;
};

}  // namespace ratslam
