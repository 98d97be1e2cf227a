// PoseGraphSolver: a back end that moves the experiences so that they agree with the links, run
// by the experience map after each loop link (--map-solver ceres). The solution must depend on
// nothing but the graph and the poses it is handed (the warm start), so that a map restored
// from its saved graph and poses continues exactly: whatever a solver caches between solves
// must be rebuildable from the graph alone.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "slam/experience_map_params.hpp"

namespace ratslam {

struct Experience;
struct ExperienceLink;

//! What one solve did, so that a solve that stopped early or failed is reported, not hidden.
struct PoseGraphSolveReport {
  bool ran = false;       //!< false: nothing to solve (no links), nothing moved
  bool local = false;     //!< a local solve (map_local_size), not the whole graph
  bool usable = true;     //!< the result was written back (false: the poses are as they were)
  bool converged = true;  //!< stopped by a convergence test, not the iteration cap or a failure
  int iterations = 0;     //!< iterations run
  std::size_t moved = 0;  //!< experiences the solve was free to move
  std::size_t fixed = 0;  //!< experiences held where they were (the gauge, a region's boundary)
  double initial_cost = 0.0, final_cost = 0.0;  //!< half the sum of squared whitened errors
  std::string termination;                      //!< why it stopped, in the solver's words
};

class PoseGraphSolver {
 public:
  virtual ~PoseGraphSolver() = default;
  //! Moves `experiences` (starting from their current poses) to fit `links`. Links are in
  //! creation order: a link to an experience newer than every one the links before it touch is
  //! the odometry that created it (experience 0 exists without one); every other is a loop link.
  //! The graph only ever grows between calls, unless the solver is replaced by fresh(). A result
  //! the solver cannot vouch for (report.usable false) is not written back.
  virtual PoseGraphSolveReport solve(std::vector<Experience>& experiences,
                                     const std::vector<ExperienceLink>& links) = 0;
  //! As solve(), but only the region the loop link links[loop] affects moves (map_local_size
  //! experiences nearest its ends; slam/loop_region.hpp); the experiences just outside the
  //! region are held where they are and the rest is not read. When the region is the whole
  //! graph this is the whole-graph problem, block for block.
  virtual PoseGraphSolveReport solve_local(std::vector<Experience>& experiences,
                                           const std::vector<ExperienceLink>& links,
                                           std::size_t loop) = 0;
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
