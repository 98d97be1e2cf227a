#include "slam/ceres_pose_graph_solver.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "slam/dcs_loss.hpp"
#include "slam/experience_map.hpp"
#include "slam/loop_region.hpp"

namespace ratslam {
namespace {

// One link's error, whitened; `weight` scales it (1, or a switch variable).
template <typename T>
void link_error(const ExperienceLink& link, double inv_sigma_m, double inv_sigma_rad, const T* from,
                const T* to, const T& weight, T* residual) {
  using std::atan2;
  using std::cos;
  using std::sin;
  const T direction = from[2] + T(link.heading_rad);
  residual[0] = (to[0] - from[0] - T(link.d) * cos(direction)) * T(inv_sigma_m) * weight;
  residual[1] = (to[1] - from[1] - T(link.d) * sin(direction)) * T(inv_sigma_m) * weight;
  const T turn = to[2] - from[2] - T(link.facing_rad);
  residual[2] = atan2(sin(turn), cos(turn)) * T(inv_sigma_rad) * weight;  // wrapped, smooth
}

struct LinkResidual {
  ExperienceLink link;
  double inv_sigma_m, inv_sigma_rad;
  template <typename T>
  bool operator()(const T* from, const T* to, T* residual) const {
    link_error(link, inv_sigma_m, inv_sigma_rad, from, to, T(1.0), residual);
    return true;
  }
};

struct SwitchedLinkResidual {
  ExperienceLink link;
  double inv_sigma_m, inv_sigma_rad;
  template <typename T>
  bool operator()(const T* from, const T* to, const T* on, T* residual) const {
    link_error(link, inv_sigma_m, inv_sigma_rad, from, to, on[0], residual);
    return true;
  }
};

// Switching a link off costs (scale (1 - on))^2: eliminating `on` leaves the kernel
// phi s / (phi + s) with phi = scale^2, the same phi as DCS.
struct SwitchPrior {
  double scale;
  template <typename T>
  bool operator()(const T* on, T* residual) const {
    residual[0] = T(scale) * (T(1.0) - on[0]);
    return true;
  }
};

std::unique_ptr<ceres::LossFunction> make_loss(LoopRobustKind kind, double scale) {
  switch (kind) {
    case LoopRobustKind::kHuber:
      return std::make_unique<ceres::HuberLoss>(scale);
    case LoopRobustKind::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(scale);
    case LoopRobustKind::kDcs:
      return std::make_unique<DcsLoss>(scale * scale);
    case LoopRobustKind::kNone:
    case LoopRobustKind::kSwitchable:
      break;
  }
  return nullptr;
}

// The link-kind rule of PoseGraphSolver::solve: a link to an experience newer than every one
// the links before it touch created that experience (odometry); every other closes a loop.
class LinkKinds {
 public:
  void sync(const std::vector<ExperienceLink>& links) {
    for (std::size_t i = loop_.size(); i < links.size(); ++i) {
      const ExperienceLink& link = links[i];
      const bool loop = link.to <= newest_;
      newest_ = std::max({newest_, link.from, link.to});
      loop_.push_back(loop);
      loops_ += loop ? 1 : 0;
    }
  }
  bool loop(std::size_t link) const { return loop_[link]; }
  std::size_t loops() const { return loops_; }

 private:
  std::vector<bool> loop_;  // per link
  int newest_ = 0;          // experience 0 exists without a link
  std::size_t loops_ = 0;
};

// Adds one link's residual (and, switchable, its switch and prior) to `problem`.
// long: the three kinds of residual block, each a few lines of Ceres calls.
void add_link_residual(ceres::Problem& problem, const ExperienceMapParams& params,
                       ceres::LossFunction* loss, const ExperienceLink& link, bool loop,
                       double* from, double* to, std::deque<double>& switches) {
  if (!loop) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<LinkResidual, 3, 3, 3>(
            new LinkResidual{link, 1.0 / params.map_link_sigma_m, 1.0 / params.map_link_sigma_rad}),
        nullptr, from, to);
    return;
  }
  const double inv_m = 1.0 / params.map_loop_sigma_m, inv_rad = 1.0 / params.map_loop_sigma_rad;
  if (params.robust_kind() == LoopRobustKind::kSwitchable) {
    switches.push_back(1.0);  // switches start on
    double* on = &switches.back();
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SwitchedLinkResidual, 3, 3, 3, 1>(
                                 new SwitchedLinkResidual{link, inv_m, inv_rad}),
                             nullptr, from, to, on);
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SwitchPrior, 1, 1>(
                                 new SwitchPrior{params.map_robust_scale}),
                             nullptr, on);
    problem.SetParameterLowerBound(on, 0, 0.0);
    problem.SetParameterUpperBound(on, 0, 1.0);
    return;
  }
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LinkResidual, 3, 3, 3>(
                               new LinkResidual{link, inv_m, inv_rad}),
                           loss, from, to);
}

std::unique_ptr<ceres::Problem> new_problem() {
  ceres::Problem::Options options;
  // One loss object is shared by every loop link; the solver owns it.
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return std::make_unique<ceres::Problem>(options);
}

// Runs Levenberg-Marquardt on `problem` and says how it went.
PoseGraphSolveReport run_solver(ceres::Problem& problem, const ExperienceMapParams& params) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = params.map_solver_iterations;
  options.num_threads = 1;  // deterministic, and the frame loop owns the other cores
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  PoseGraphSolveReport report;
  report.ran = true;
  // NO_CONVERGENCE (the iteration cap) still leaves the best iterate found, which Ceres calls
  // usable; FAILURE (e.g. a non-finite cost) does not.
  report.usable = summary.IsSolutionUsable();
  report.converged = summary.termination_type == ceres::CONVERGENCE;
  report.iterations = static_cast<int>(summary.iterations.size()) - 1;  // [0] is the start
  report.initial_cost = summary.initial_cost;
  report.final_cost = summary.final_cost;
  report.termination = summary.message;
  return report;
}

}  // namespace

struct CeresPoseGraphSolver::Problem {
  std::unique_ptr<ceres::LossFunction> loss;  // declared first: outlives the problems
  LinkKinds kinds;
  // The whole graph's problem, kept between whole-graph solves and grown by the links added
  // since (with map_local_size > 0 it is built only when a whole solve is asked for).
  std::unique_ptr<ceres::Problem> whole = new_problem();
  std::deque<std::array<double, 3>> poses;  // by experience id; a deque keeps addresses stable
  std::deque<double> switches;              // one per loop link (switchable constraints)
  std::size_t synced_links = 0;
  bool anchored = false;
  LinkAdjacency adjacency;  // for local solves
};

CeresPoseGraphSolver::CeresPoseGraphSolver(const ExperienceMapParams& params)
    : params_(params), problem_(std::make_unique<Problem>()) {
  params_.validate();
  problem_->loss = make_loss(params_.robust_kind(), params_.map_robust_scale);
}

CeresPoseGraphSolver::~CeresPoseGraphSolver() = default;

std::unique_ptr<PoseGraphSolver> CeresPoseGraphSolver::fresh() const {
  return std::make_unique<CeresPoseGraphSolver>(params_);
}

std::size_t CeresPoseGraphSolver::loop_links() const { return problem_->kinds.loops(); }

namespace {

void check_graph(const std::vector<Experience>& experiences,
                 const std::vector<ExperienceLink>& links, std::size_t from) {
  for (std::size_t i = from; i < links.size(); ++i)
    if (links[i].from < 0 || links[i].to < 0 ||
        static_cast<std::size_t>(links[i].from) >= experiences.size() ||
        static_cast<std::size_t>(links[i].to) >= experiences.size())
      throw std::invalid_argument("pose graph solver: link " + std::to_string(i) +
                                  " joins unknown experiences");
}

}  // namespace

// long: one solve in order (grow the problem, anchor it, warm-start, solve, write back), the
// steps sharing the kept problem's state.
PoseGraphSolveReport CeresPoseGraphSolver::solve(std::vector<Experience>& experiences,
                                                 const std::vector<ExperienceLink>& links) {
  Problem& p = *problem_;
  if (links.size() < p.synced_links || experiences.size() < p.poses.size())
    throw std::logic_error("pose graph solver: the graph shrank since the last solve");
  check_graph(experiences, links, p.synced_links);
  p.kinds.sync(links);
  while (p.poses.size() < experiences.size()) p.poses.push_back({0.0, 0.0, 0.0});
  // Append the new links in creation order: Ceres orders its blocks by insertion, so this
  // yields the same problem whether it grows solve by solve or is built once after a restore.
  for (; p.synced_links < links.size(); ++p.synced_links) {
    const ExperienceLink& link = links[p.synced_links];
    add_link_residual(*p.whole, params_, p.loss.get(), link, p.kinds.loop(p.synced_links),
                      p.poses[static_cast<std::size_t>(link.from)].data(),
                      p.poses[static_cast<std::size_t>(link.to)].data(), p.switches);
  }
  if (!p.anchored && !p.poses.empty() && p.whole->HasParameterBlock(p.poses[0].data())) {
    p.whole->SetParameterBlockConstant(p.poses[0].data());
    p.anchored = true;
  }
  if (p.whole->NumResidualBlocks() == 0) return {};

  // Warm start from the map as it stands; switches start on.
  for (std::size_t i = 0; i < experiences.size(); ++i)
    p.poses[i] = {experiences[i].x, experiences[i].y, experiences[i].th};
  for (double& on : p.switches) on = 1.0;

  PoseGraphSolveReport report = run_solver(*p.whole, params_);
  report.fixed = p.anchored ? 1 : 0;
  report.moved =
      static_cast<std::size_t>(p.whole->NumParameterBlocks()) - p.switches.size() - report.fixed;
  if (!report.usable) return report;  // the map keeps its poses
  for (std::size_t i = 0; i < experiences.size(); ++i) {
    experiences[i].x = p.poses[i][0];
    experiences[i].y = p.poses[i][1];
    experiences[i].th = wrap_pi(p.poses[i][2]);
  }
  return report;
}

// long: region, problem (free poses, then the boundary as it is met), solve, write back.
PoseGraphSolveReport CeresPoseGraphSolver::solve_local(std::vector<Experience>& experiences,
                                                       const std::vector<ExperienceLink>& links,
                                                       std::size_t loop) {
  Problem& p = *problem_;
  if (params_.map_local_size == 0) return solve(experiences, links);
  if (links.size() < p.adjacency.synced())
    throw std::logic_error("pose graph solver: the graph shrank since the last solve");
  check_graph(experiences, links, p.adjacency.synced());
  p.kinds.sync(links);
  p.adjacency.sync(links, experiences.size());
  const LoopRegion region =
      find_loop_region(p.adjacency, links, loop, static_cast<std::size_t>(params_.map_local_size));

  // Poses by experience, the free ones first (ascending id), each boundary one when first met;
  // the residual blocks in creation order, as the whole-graph problem holds them.
  std::unique_ptr<ceres::Problem> problem = new_problem();
  std::deque<std::array<double, 3>> poses;
  std::deque<double> switches;
  std::unordered_map<int, double*> block;
  block.reserve(2 * region.free.size());
  for (int id : region.free) {
    const Experience& e = experiences[static_cast<std::size_t>(id)];
    poses.push_back({e.x, e.y, e.th});
    block.emplace(id, poses.back().data());
  }
  std::size_t fixed = 0;
  auto pose_of = [&](int id) {
    if (auto it = block.find(id); it != block.end()) return it->second;
    const Experience& e = experiences[static_cast<std::size_t>(id)];
    poses.push_back({e.x, e.y, e.th});
    double* boundary = poses.back().data();
    block.emplace(id, boundary);
    problem->AddParameterBlock(boundary, 3);
    problem->SetParameterBlockConstant(boundary);
    ++fixed;
    return boundary;
  };
  for (int index : region.links) {
    const ExperienceLink& link = links[static_cast<std::size_t>(index)];
    double* from = pose_of(link.from);
    double* to = pose_of(link.to);
    add_link_residual(*problem, params_, p.loss.get(), link,
                      p.kinds.loop(static_cast<std::size_t>(index)), from, to, switches);
  }
  // The whole graph's gauge, when the region holds it.
  if (region.free.front() == 0 && problem->HasParameterBlock(block.at(0))) {
    problem->SetParameterBlockConstant(block.at(0));
    ++fixed;
  }

  PoseGraphSolveReport report = run_solver(*problem, params_);
  report.local = true;
  report.fixed = fixed;
  report.moved = region.free.size() - (region.free.front() == 0 ? 1 : 0);
  if (!report.usable) return report;  // the map keeps its poses
  for (std::size_t k = 0; k < region.free.size(); ++k) {
    Experience& e = experiences[static_cast<std::size_t>(region.free[k])];
    e.x = poses[k][0];
    e.y = poses[k][1];
    e.th = wrap_pi(poses[k][2]);
  }
  return report;
}

}  // namespace ratslam
