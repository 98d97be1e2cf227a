// The Ceres pose-graph back end on hand-built graphs whose true poses are known: a square with a
// true loop comes back to the true poses; one false loop link pulls plain least squares away
// while the robust treatments keep the square. Also: the experience map runs it only after a
// loop link, a restored or copied map continues exactly, and the bounded relaxation.
#include "slam/ceres_pose_graph_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "common/parameter_check.hpp"
#include "slam/experience_map.hpp"
#include "support/expect_error.hpp"

namespace ratslam {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The link from a to b as the map would hold it with perfect odometry.
ExperienceLink exact_link(const Experience& a, const Experience& b) {
  ExperienceLink l;
  l.from = a.id;
  l.to = b.id;
  l.d = std::hypot(b.x - a.x, b.y - a.y);
  l.heading_rad = angle_difference(a.th, std::atan2(b.y - a.y, b.x - a.x));
  l.facing_rad = angle_difference(a.th, b.th);
  return l;
}

// A 10 m square driven anticlockwise, `per_side` experiences per side, heading along the path.
std::vector<Experience> square(int per_side) {
  std::vector<Experience> out;
  const double step = 10.0 / per_side;
  for (int side = 0; side < 4; ++side)
    for (int k = 0; k < per_side; ++k) {
      Experience e;
      e.id = static_cast<int>(out.size());
      const double th = side * kPi / 2;
      const double along = k * step;
      const double corners[4][2] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
      e.x = corners[side][0] + along * std::cos(th);
      e.y = corners[side][1] + along * std::sin(th);
      e.th = wrap_pi(th);
      out.push_back(e);
    }
  return out;
}

// Odometry links along the path, then the true loop from the last experience to the first.
std::vector<ExperienceLink> square_links(const std::vector<Experience>& truth) {
  std::vector<ExperienceLink> links;
  for (std::size_t i = 1; i < truth.size(); ++i)
    links.push_back(exact_link(truth[i - 1], truth[i]));
  links.push_back(exact_link(truth.back(), truth.front()));
  return links;
}

// Dead reckoning with a heading error of `drift` rad per link: the map before the loop closes.
std::vector<Experience> drifted(const std::vector<Experience>& truth,
                                const std::vector<ExperienceLink>& links, double drift) {
  std::vector<Experience> out = truth;
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const ExperienceLink& l = links[i - 1];
    const Experience& a = out[i - 1];
    const double dir = a.th + l.heading_rad + drift;
    out[i].x = a.x + l.d * std::cos(dir);
    out[i].y = a.y + l.d * std::sin(dir);
    out[i].th = wrap_pi(a.th + l.facing_rad + drift);
  }
  return out;
}

double max_position_error(const std::vector<Experience>& a, const std::vector<Experience>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::hypot(a[i].x - b[i].x, a[i].y - b[i].y));
  return worst;
}

ExperienceMapParams ceres_params(const std::string& robust) {
  ExperienceMapParams p;
  p.map_solver = "ceres";
  p.map_robust = robust;
  p.map_solver_iterations = 100;
  return p;
}

TEST(CeresPoseGraphSolver, SquareWithATrueLoopComesBackToTheTruePoses) {
  const std::vector<Experience> truth = square(1);  // the four corners
  const std::vector<ExperienceLink> links = square_links(truth);
  for (const std::string robust : {"none", "huber", "cauchy", "dcs", "switchable"}) {
    std::vector<Experience> map = drifted(truth, links, 0.05);
    ASSERT_GT(max_position_error(map, truth), 0.5);  // the drift is real before the solve
    CeresPoseGraphSolver solver(ceres_params(robust));
    solver.solve(map, links);
    EXPECT_EQ(solver.loop_links(), 1u);
    EXPECT_LT(max_position_error(map, truth), 1e-6) << robust;
    for (std::size_t i = 0; i < map.size(); ++i)
      EXPECT_NEAR(angle_difference(map[i].th, truth[i].th), 0.0, 1e-6) << robust << " " << i;
    EXPECT_EQ(map[0].x, 0.0);  // the first experience is the fixed gauge
  }
}

TEST(CeresPoseGraphSolver, RobustTreatmentsRejectAFalseLoopThatPullsPlainLeastSquares) {
  const std::vector<Experience> truth = square(5);  // 20 experiences, 2 m apart
  std::vector<ExperienceLink> links = square_links(truth);
  // A false loop: experience 12 (at (6, 10)) claims to be where experience 2 (at (4, 0)) is.
  ExperienceLink wrong = exact_link(truth[12], truth[2]);
  wrong.d = 0.0;
  wrong.heading_rad = 0.0;
  wrong.facing_rad = angle_difference(truth[12].th, truth[2].th);
  links.push_back(wrong);
  double plain_error = 0.0, huber_error = 0.0;
  for (const std::string robust : {"none", "huber", "cauchy", "dcs", "switchable"}) {
    std::vector<Experience> map = drifted(truth, links, 0.01);
    CeresPoseGraphSolver solver(ceres_params(robust));
    solver.solve(map, links);
    EXPECT_EQ(solver.loop_links(), 2u);
    const double error = max_position_error(map, truth);
    if (robust == "none") {
      plain_error = error;
    } else if (robust == "huber") {
      huber_error = error;  // bounded influence only: pulled less, but pulled
    } else if (robust == "cauchy") {
      EXPECT_LT(error, 0.25);  // its pull fades as 1/error but never ends: a little is left
    } else {
      EXPECT_LT(error, 0.05) << robust;  // dcs, switchable: the false link is switched off
    }
  }
  EXPECT_GT(plain_error, 1.0);  // a 10 m disagreement, partly absorbed by the square
  EXPECT_LT(huber_error, plain_error);
}

TEST(CeresPoseGraphSolver, IncrementalSolvesEqualOneSolveOfTheSameGraph) {
  // Solving after each of two loop links with the problem kept, and solving a fresh solver's
  // problem built from the whole graph with the first solution as warm start, agree exactly:
  // the cache is a function of the graph.
  const std::vector<Experience> truth = square(3);
  std::vector<ExperienceLink> links = square_links(truth);
  std::vector<ExperienceLink> first(links.begin(), links.end());
  links.push_back(exact_link(truth[5], truth[1]));
  std::vector<Experience> kept = drifted(truth, links, 0.02);
  CeresPoseGraphSolver solver(ceres_params("dcs"));
  solver.solve(kept, first);
  std::vector<Experience> rebuilt = kept;
  solver.solve(kept, links);
  CeresPoseGraphSolver fresh(ceres_params("dcs"));
  fresh.solve(rebuilt, links);
  for (std::size_t i = 0; i < kept.size(); ++i) {
    EXPECT_EQ(kept[i].x, rebuilt[i].x) << i;
    EXPECT_EQ(kept[i].y, rebuilt[i].y) << i;
    EXPECT_EQ(kept[i].th, rebuilt[i].th) << i;
  }
}

TEST(MapSolverParams, BadNamesAndValuesAreErrorsNamingThem) {
  ExperienceMapParams p;
  p.map_solver = "g2o";
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "'g2o'");
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "map_solver");
  p = ExperienceMapParams{};
  p.map_robust = "tukey";
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "'tukey'");
  p = ExperienceMapParams{};
  p.map_robust_scale = 0.0;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "map_robust_scale");
  p = ExperienceMapParams{};
  p.map_link_sigma_m = -1.0;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "map_link_sigma_m");
  p = ExperienceMapParams{};
  p.map_link_sigma_rad = std::nan("");
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "map_link_sigma_rad");
  p = ExperienceMapParams{};
  p.map_solver_iterations = 0;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "map_solver_iterations");
  p = ExperienceMapParams{};
  p.exp_bounded_loops = -1;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "exp_bounded_loops");
  EXPECT_ERROR_MENTIONING(ParameterError, ExperienceMap{p}, "exp_bounded_loops");
}

// ---- inside the experience map --------------------------------------------------------------

ExperienceAction create_node(int src, int dest) {
  return {ExperienceActionType::kCreateNode, src, dest, 0.0};
}
ExperienceAction create_edge(int src, int dest, double relative_rad = 0.0) {
  return {ExperienceActionType::kCreateEdge, src, dest, relative_rad};
}

// Drives a square of `per_side` 1 m steps per side with the heading slightly off, closing the
// loop at the first experience, then goes round again creating one more experience.
struct Drive {
  std::vector<ExperienceAction> actions;
  std::vector<double> vrot;  // turn before each action's step, rad per 1 s frame
};

Drive square_drive(int per_side) {
  Drive d;
  d.vrot.push_back(0.0);
  d.actions.push_back(create_node(-1, 0));
  int id = 0;
  for (int side = 0; side < 4; ++side)
    for (int k = 0; k < per_side; ++k) {
      const bool corner = k == 0 && side > 0;
      d.vrot.push_back((corner ? kPi / 2 : 0.0) + 0.01);
      if (side == 3 && k == per_side - 1) {
        // Back at the start: the loop. The robot faces -pi/2 there; relative_rad pi/2 makes the
        // link's heading agree with experience 0's, up to the drift.
        d.actions.push_back(create_edge(id, 0, kPi / 2));
      } else {
        d.actions.push_back(create_node(id, id + 1));
        ++id;
      }
    }
  d.vrot.push_back(kPi / 2);
  d.actions.push_back(create_node(0, id + 1));
  return d;
}

// The pose-graph cost without a robust loss: squared link errors over their variances (the
// loop links are the ones into experience 0 here).
double weighted_error(const ExperienceMapState& s, const ExperienceMapParams& p) {
  double sum = 0.0;
  for (const ExperienceLink& l : s.links) {
    const Experience& a = s.experiences[l.from];
    const Experience& b = s.experiences[l.to];
    const double sm = l.to == 0 ? p.map_loop_sigma_m : p.map_link_sigma_m;
    const double sr = l.to == 0 ? p.map_loop_sigma_rad : p.map_link_sigma_rad;
    const double ex = b.x - a.x - l.d * std::cos(a.th + l.heading_rad);
    const double ey = b.y - a.y - l.d * std::sin(a.th + l.heading_rad);
    const double et = angle_difference(a.th + l.facing_rad, b.th);
    sum += (ex * ex + ey * ey) / (sm * sm) + et * et / (sr * sr);
  }
  return sum;
}

// The largest distance between where a link puts its `to` and where `to` is.
double worst_link_misfit(const ExperienceMapState& s) {
  double worst = 0.0;
  for (const ExperienceLink& l : s.links) {
    const Experience& a = s.experiences[l.from];
    const Experience& b = s.experiences[l.to];
    worst = std::max(worst, std::hypot(b.x - a.x - l.d * std::cos(a.th + l.heading_rad),
                                       b.y - a.y - l.d * std::sin(a.th + l.heading_rad)));
  }
  return worst;
}

void drive(ExperienceMap& map, const Drive& d, std::size_t from, std::size_t to) {
  for (std::size_t i = from; i < to; ++i) {
    map.on_odometry(1.0, d.vrot[i], 1.0);
    map.apply(d.actions[i], static_cast<int>(i));
  }
}

void expect_same_map(const ExperienceMapState& a, const ExperienceMapState& b) {
  ASSERT_EQ(a.experiences.size(), b.experiences.size());
  for (std::size_t i = 0; i < a.experiences.size(); ++i) {
    EXPECT_EQ(a.experiences[i].x, b.experiences[i].x) << i;
    EXPECT_EQ(a.experiences[i].y, b.experiences[i].y) << i;
    EXPECT_EQ(a.experiences[i].th, b.experiences[i].th) << i;
  }
  EXPECT_EQ(a.links.size(), b.links.size());
}

TEST(ExperienceMapCeres, SolvesOnlyAfterALoopLinkAndThenFitsIt) {
  ExperienceMapParams p = ceres_params("none");
  p.exp_initial_em_deg = 0.0;
  ExperienceMapParams frozen_params = p;
  frozen_params.map_solver = "relax";
  frozen_params.exp_loops = 0;
  ExperienceMap map(p), frozen(frozen_params);
  const Drive d = square_drive(4);
  const std::size_t loop = d.actions.size() - 2;
  drive(map, d, 0, loop);
  drive(frozen, d, 0, loop);
  // Before the loop: dead reckoning, each experience exactly where its link says.
  EXPECT_LT(worst_link_misfit(map.state()), 1e-12);
  expect_same_map(map.state(), frozen.state());
  drive(map, d, loop, loop + 1);  // the loop link to experience 0
  drive(frozen, d, loop, loop + 1);
  const ExperienceMapState after = map.state();
  ASSERT_EQ(after.links.size(), frozen.state().links.size());
  // Unsolved, the loop link holds the whole drift; solved (from the same start), the weighted
  // squared error the solver minimises is much lower.
  EXPECT_GT(worst_link_misfit(frozen.state()), 0.1);
  EXPECT_LT(weighted_error(after, p), 0.5 * weighted_error(frozen.state(), p));
  // A new experience afterwards moves nothing else.
  drive(map, d, loop + 1, d.actions.size());
  const ExperienceMapState last = map.state();
  for (std::size_t i = 0; i < after.experiences.size(); ++i)
    EXPECT_EQ(last.experiences[i].x, after.experiences[i].x);
}

TEST(ExperienceMapCeres, RestoredAndCopiedMapsContinueExactly) {
  ExperienceMapParams p = ceres_params("switchable");
  const Drive d = square_drive(4);
  const Drive twice = [&] {
    Drive t = d;
    // A second loop link, so the kept problem is used again after the restore.
    t.vrot.push_back(0.0);
    t.actions.push_back(create_edge(static_cast<int>(d.actions.size()) - 2, 1));
    return t;
  }();
  ExperienceMap original(p);
  const std::size_t middle = d.actions.size() - 1;  // after the first loop's solve
  drive(original, twice, 0, middle);
  ExperienceMap restored(p);
  restored.restore(original.state());
  ExperienceMap copied = original;
  drive(original, twice, middle, twice.actions.size());
  drive(restored, twice, middle, twice.actions.size());
  drive(copied, twice, middle, twice.actions.size());
  expect_same_map(original.state(), restored.state());
  expect_same_map(original.state(), copied.state());
  // Every action after the first made a link: both loops did.
  EXPECT_EQ(original.state().links.size(), twice.actions.size() - 1);
}

TEST(ExperienceMapBoundedRelax, PassesRunOnlyAfterALoopLink) {
  // Bounded: N passes right after the loop link, none on the frames around it; equal to a map
  // that never relaxes by itself plus N manual passes at the loop.
  ExperienceMapParams bounded;
  bounded.exp_initial_em_deg = 0.0;
  bounded.exp_bounded_loops = 7;
  ExperienceMapParams frozen = bounded;
  frozen.exp_bounded_loops = 0;
  frozen.exp_loops = 0;
  ExperienceMap a(bounded), b(frozen);
  const Drive d = square_drive(3);
  const std::size_t loop = d.actions.size() - 2;
  drive(a, d, 0, loop + 1);
  drive(b, d, 0, loop + 1);
  for (int i = 0; i < 7; ++i) b.relax_once();
  expect_same_map(a.state(), b.state());
  drive(a, d, loop + 1, d.actions.size());
  drive(b, d, loop + 1, d.actions.size());
  expect_same_map(a.state(), b.state());
  // And it did move the map (the loop's error was corrected).
  ExperienceMap untouched(frozen);
  drive(untouched, d, 0, d.actions.size());
  EXPECT_NE(a.state().experiences[2].x, untouched.state().experiences[2].x);
}

}  // namespace
}  // namespace ratslam
