#include "slam/pose_graph_solver.hpp"

#include "slam/ceres_pose_graph_solver.hpp"

namespace ratslam {

std::unique_ptr<PoseGraphSolver> make_pose_graph_solver(const ExperienceMapParams& params) {
  switch (params.solver_kind()) {
    case MapSolverKind::kCeres:
      return std::make_unique<CeresPoseGraphSolver>(params);
    case MapSolverKind::kRelax:
      break;
  }
  return nullptr;
}

}  // namespace ratslam
