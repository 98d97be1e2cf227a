#include "slam/ceres_pose_graph_solver.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <string>

#include "slam/dcs_loss.hpp"
#include "slam/experience_map.hpp"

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

}  // namespace

struct CeresPoseGraphSolver::Problem {
  Problem() {
    ceres::Problem::Options options;
    // One loss object is shared by every loop link; this class owns it.
    options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem = std::make_unique<ceres::Problem>(options);
  }
  std::unique_ptr<ceres::LossFunction> loss;  // declared first: outlives the problem
  std::unique_ptr<ceres::Problem> problem;
  std::deque<std::array<double, 3>> poses;  // by experience id; a deque keeps addresses stable
  std::deque<double> switches;              // one per loop link (switchable constraints)
  int newest = 0;  // the newest experience any synced link touches (0 exists without one)
  std::size_t synced_links = 0;
  std::size_t loop_links = 0;
  bool anchored = false;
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

std::size_t CeresPoseGraphSolver::loop_links() const { return problem_->loop_links; }

// long: one solve in order (grow the problem, anchor it, warm-start, solve, write back), the
// steps sharing the kept problem's state.
void CeresPoseGraphSolver::solve(std::vector<Experience>& experiences,
                                 const std::vector<ExperienceLink>& links) {
  Problem& p = *problem_;
  if (links.size() < p.synced_links || experiences.size() < p.poses.size())
    throw std::logic_error("pose graph solver: the graph shrank since the last solve");
  while (p.poses.size() < experiences.size()) p.poses.push_back({0.0, 0.0, 0.0});

  const double inv_m = 1.0 / params_.map_link_sigma_m;
  const double inv_rad = 1.0 / params_.map_link_sigma_rad;
  const double loop_inv_m = 1.0 / params_.map_loop_sigma_m;
  const double loop_inv_rad = 1.0 / params_.map_loop_sigma_rad;
  const bool switchable = params_.robust_kind() == LoopRobustKind::kSwitchable;
  // Append the new links in creation order: Ceres orders its blocks by insertion, so this
  // yields the same problem whether it grows solve by solve or is built once after a restore.
  for (; p.synced_links < links.size(); ++p.synced_links) {
    const ExperienceLink& link = links[p.synced_links];
    const auto from = static_cast<std::size_t>(link.from), to = static_cast<std::size_t>(link.to);
    if (from >= experiences.size() || to >= experiences.size())
      throw std::invalid_argument("pose graph solver: link " + std::to_string(p.synced_links) +
                                  " joins unknown experiences");
    double* a = p.poses[from].data();
    double* b = p.poses[to].data();
    const bool odometry = link.to > p.newest;  // the link that created `to`
    p.newest = std::max({p.newest, link.from, link.to});
    if (odometry) {
      p.problem->AddResidualBlock(new ceres::AutoDiffCostFunction<LinkResidual, 3, 3, 3>(
                                      new LinkResidual{link, inv_m, inv_rad}),
                                  nullptr, a, b);
    } else if (switchable) {
      p.switches.push_back(1.0);
      double* on = &p.switches.back();
      p.problem->AddResidualBlock(new ceres::AutoDiffCostFunction<SwitchedLinkResidual, 3, 3, 3, 1>(
                                      new SwitchedLinkResidual{link, loop_inv_m, loop_inv_rad}),
                                  nullptr, a, b, on);
      p.problem->AddResidualBlock(new ceres::AutoDiffCostFunction<SwitchPrior, 1, 1>(
                                      new SwitchPrior{params_.map_robust_scale}),
                                  nullptr, on);
      p.problem->SetParameterLowerBound(on, 0, 0.0);
      p.problem->SetParameterUpperBound(on, 0, 1.0);
      ++p.loop_links;
    } else {
      p.problem->AddResidualBlock(new ceres::AutoDiffCostFunction<LinkResidual, 3, 3, 3>(
                                      new LinkResidual{link, loop_inv_m, loop_inv_rad}),
                                  p.loss.get(), a, b);
      ++p.loop_links;
    }
  }
  if (!p.anchored && !p.poses.empty() && p.problem->HasParameterBlock(p.poses[0].data())) {
    p.problem->SetParameterBlockConstant(p.poses[0].data());
    p.anchored = true;
  }
  if (p.problem->NumResidualBlocks() == 0) return;

  // Warm start from the map as it stands; switches start on.
  for (std::size_t i = 0; i < experiences.size(); ++i)
    p.poses[i] = {experiences[i].x, experiences[i].y, experiences[i].th};
  for (double& on : p.switches) on = 1.0;

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = params_.map_solver_iterations;
  options.num_threads = 1;  // deterministic, and the frame loop owns the other cores
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, p.problem.get(), &summary);

  for (std::size_t i = 0; i < experiences.size(); ++i) {
    experiences[i].x = p.poses[i][0];
    experiences[i].y = p.poses[i][1];
    experiences[i].th = wrap_pi(p.poses[i][2]);
  }
}

}  // namespace ratslam
