// PoseGraphSolver: a back end that moves the experiences so that they agree with the links, run
// by the experience map after each loop link (--map-solver ceres). The solution must depend on
// nothing but the graph and the poses it is handed (the warm start), so that a map restored
// from its saved graph and poses continues exactly: whatever a solver caches between solves
// must be rebuildable from the graph alone.
#pragma once

#include <memory>
#include <vector>

#include "slam/experience_map_params.hpp"

namespace ratslam {

struct Experience;
struct ExperienceLink;

class PoseGraphSolver {
 public:
  virtual ~PoseGraphSolver() = default;
  //! Moves `experiences` (starting from their current poses) to fit `links`. Links are in
  //! creation order: a link to an experience newer than every one the links before it touch is
  //! the odometry that created it (experience 0 exists without one); every other is a loop link.
  //! The graph only ever grows between calls, unless the solver is replaced by fresh().
  virtual void solve(std::vector<Experience>& experiences,
                     const std::vector<ExperienceLink>& links) = 0;
  //! A solver with the same settings and nothing cached (for a copied or restored map).
  virtual std::unique_ptr<PoseGraphSolver> fresh() const = 0;
};

//! The solver for params.solver_kind() (null for kRelax, which the map does itself).
std::unique_ptr<PoseGraphSolver> make_pose_graph_solver(const ExperienceMapParams& params);

//! Owns a solver. A copy holds a fresh() one: its cache rebuilds from the copied graph, so the
//! copy behaves exactly as the original would.
class PoseGraphSolverHandle {
 public:
  PoseGraphSolverHandle() = default;
  explicit PoseGraphSolverHandle(std::unique_ptr<PoseGraphSolver> solver)
      : solver_(std::move(solver)) {}
  PoseGraphSolverHandle(const PoseGraphSolverHandle& other)
      : solver_(other.solver_ ? other.solver_->fresh() : nullptr) {}
  PoseGraphSolverHandle& operator=(const PoseGraphSolverHandle& other) {
    if (this != &other) solver_ = other.solver_ ? other.solver_->fresh() : nullptr;
    return *this;
  }
  PoseGraphSolverHandle(PoseGraphSolverHandle&&) = default;
  PoseGraphSolverHandle& operator=(PoseGraphSolverHandle&&) = default;

  explicit operator bool() const { return solver_ != nullptr; }
  PoseGraphSolver& operator*() const { return *solver_; }
  //! Drops what the solver cached (the graph was replaced).
  void forget() {
    if (solver_) solver_ = solver_->fresh();
  }

 private:
  std::unique_ptr<PoseGraphSolver> solver_;
};

}  // namespace ratslam
