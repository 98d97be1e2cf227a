// The Ceres pose-graph back end on hand-built graphs whose true poses are known: a square with a
// true loop comes back to the true poses; one false loop link pulls plain least squares away
// while the robust treatments keep the square. Also: the experience map runs it only after a
// loop link, a restored or copied map continues exactly, and the bounded relaxation; local
// solves (map_local_size) equal the whole solve when their region is the whole graph and touch
// nothing outside it otherwise; a solve stopped by the iteration cap or a failure is reported,
// logged and counted, and a failed one is not written back.
#include "slam/ceres_pose_graph_solver.hpp"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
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

ExperienceMapParams local_params(const std::string& robust, int size) {
  ExperienceMapParams p = ceres_params(robust);
  p.map_local_size = size;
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

// Also with local solves, whose link index is rebuilt from the graph after a restore or copy.
class RestoredAndCopied : public ::testing::TestWithParam<int> {};
INSTANTIATE_TEST_SUITE_P(ExperienceMapCeres, RestoredAndCopied, ::testing::Values(0, 4));

TEST_P(RestoredAndCopied, MapsContinueExactly) {
  ExperienceMapParams p = local_params("switchable", GetParam());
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

// ---- local solves (map_local_size) and the solver's report ----------------------------------

TEST(CeresLocalSolve, ARegionHoldingTheWholeGraphIsTheWholeSolve) {
  // The same problem block for block, so the stated tolerance (1e-9 m and rad) is loose: in
  // practice the two agree to the bit.
  const std::vector<Experience> truth = square(5);
  std::vector<ExperienceLink> links = square_links(truth);
  links.push_back(exact_link(truth[12], truth[7]));  // a second loop, across the square
  for (const std::string robust : {"none", "huber", "cauchy", "dcs", "switchable"}) {
    std::vector<Experience> whole = drifted(truth, links, 0.03);
    std::vector<Experience> local = whole;
    CeresPoseGraphSolver a(ceres_params(robust)), b(local_params(robust, 1000));
    const PoseGraphSolveReport ra = a.solve(whole, links);
    const PoseGraphSolveReport rb = b.solve_local(local, links, links.size() - 1);
    EXPECT_FALSE(ra.local);
    EXPECT_TRUE(rb.local);
    EXPECT_TRUE(ra.converged && rb.converged) << robust;
    EXPECT_EQ(rb.moved, truth.size() - 1);  // all but the gauge
    EXPECT_EQ(rb.fixed, 1u);
    EXPECT_EQ(ra.moved, rb.moved);
    EXPECT_EQ(ra.iterations, rb.iterations) << robust;
    ASSERT_GT(max_position_error(whole, drifted(truth, links, 0.03)), 0.1);  // it did move
    for (std::size_t i = 0; i < whole.size(); ++i) {
      EXPECT_NEAR(whole[i].x, local[i].x, 1e-9) << robust << " " << i;
      EXPECT_NEAR(whole[i].y, local[i].y, 1e-9) << robust << " " << i;
      EXPECT_NEAR(angle_difference(whole[i].th, local[i].th), 0.0, 1e-9) << robust << " " << i;
    }
  }
}

TEST(CeresLocalSolve, ASmallRegionMovesOnlyItselfAndHoldsItsBoundary) {
  const std::vector<Experience> truth = square(10);               // 40 experiences, 1 m apart
  const std::vector<ExperienceLink> links = square_links(truth);  // the loop 39 -> 0 last
  const std::vector<Experience> before = drifted(truth, links, 0.01);
  std::vector<Experience> map = before;
  const ExperienceMapParams p = local_params("none", 8);
  CeresPoseGraphSolver solver(p);
  const PoseGraphSolveReport r = solver.solve_local(map, links, links.size() - 1);
  // Breadth first from 39 and 0, a ring at a time: 38 and 1, 37 and 2, 36 and 3.
  const std::vector<int> region = {0, 1, 2, 3, 36, 37, 38, 39};
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.moved, 7u);  // experience 0 is still the gauge
  EXPECT_EQ(r.fixed, 3u);  // it, and the boundary 4 and 35
  for (std::size_t i = 0; i < map.size(); ++i) {
    const bool free = std::find(region.begin(), region.end(), static_cast<int>(i)) != region.end();
    const bool same =
        map[i].x == before[i].x && map[i].y == before[i].y && map[i].th == before[i].th;
    EXPECT_EQ(same, !free || i == 0) << i;  // everything else untouched, to the bit
  }
  // The whole graph's cost falls (only the region's links changed), though not as far as the
  // whole solve takes it.
  std::vector<Experience> whole = before;
  CeresPoseGraphSolver(ceres_params("none")).solve(whole, links);
  const double cost_before = weighted_error({before, links, {}}, p);
  const double cost_local = weighted_error({map, links, {}}, p);
  // (34.3 -> 24.4 here: the odometry links next to the boundary take up part of the loop's
  // error.)
  EXPECT_LT(cost_local, 0.8 * cost_before);
  EXPECT_LT(r.final_cost, r.initial_cost);
  EXPECT_LT(weighted_error({whole, links, {}}, p), cost_local);
}

TEST(CeresSolveReport, TheIterationCapIsReportedAsNotConvergedAndItsBestIterateKept) {
  const std::vector<Experience> truth = square(5);
  const std::vector<ExperienceLink> links = square_links(truth);
  const std::vector<Experience> before = drifted(truth, links, 0.05);
  for (const bool local : {false, true}) {
    ExperienceMapParams p = local_params("none", local ? 1000 : 0);
    p.map_solver_iterations = 3;
    std::vector<Experience> map = before;
    CeresPoseGraphSolver solver(p);
    const PoseGraphSolveReport r =
        local ? solver.solve_local(map, links, links.size() - 1) : solver.solve(map, links);
    EXPECT_TRUE(r.ran);
    EXPECT_TRUE(r.usable);
    EXPECT_FALSE(r.converged) << r.termination;
    EXPECT_EQ(r.iterations, 3);
    EXPECT_NE(r.termination.find("iterations"), std::string::npos) << r.termination;
    EXPECT_LT(r.final_cost, r.initial_cost);
    EXPECT_GT(max_position_error(map, before), 0.1);  // kept: the best iterate Ceres found
  }
  // Uncapped, the same solve converges.
  std::vector<Experience> map = before;
  CeresPoseGraphSolver solver(ceres_params("none"));
  EXPECT_TRUE(solver.solve(map, links).converged);
}

TEST(CeresSolveReport, AFailedSolveIsNotWrittenBack) {
  const std::vector<Experience> truth = square(5);
  const std::vector<ExperienceLink> links = square_links(truth);
  std::vector<Experience> before = drifted(truth, links, 0.05);
  before[7].x = std::nan("");  // the cost cannot be evaluated
  for (const bool local : {false, true}) {
    std::vector<Experience> map = before;
    CeresPoseGraphSolver solver(local_params("dcs", local ? 1000 : 0));
    const PoseGraphSolveReport r =
        local ? solver.solve_local(map, links, links.size() - 1) : solver.solve(map, links);
    EXPECT_TRUE(r.ran);
    EXPECT_FALSE(r.usable) << r.termination;
    EXPECT_FALSE(r.converged);
    for (std::size_t i = 0; i < map.size(); ++i) {
      if (i == 7) continue;
      EXPECT_EQ(map[i].x, before[i].x) << i;
      EXPECT_EQ(map[i].y, before[i].y) << i;
    }
  }
}

// The default logger's lines while the object lives.
class CapturedLog {
 public:
  CapturedLog() : previous_(spdlog::default_logger()) {
    spdlog::set_default_logger(std::make_shared<spdlog::logger>(
        "captured", std::make_shared<spdlog::sinks::ostream_sink_mt>(text_)));
  }
  ~CapturedLog() { spdlog::set_default_logger(previous_); }
  std::string text() const { return text_.str(); }

 private:
  std::ostringstream text_;
  std::shared_ptr<spdlog::logger> previous_;
};

TEST(ExperienceMapCeres, ASolveStoppedByTheCapIsLoggedAndCounted) {
  ExperienceMapParams p = ceres_params("none");
  p.map_solver_iterations = 1;
  ExperienceMap map(p);
  const Drive d = square_drive(4);
  CapturedLog log;
  drive(map, d, 0, d.actions.size());
  EXPECT_EQ(map.solve_counts().whole, 1u);  // the one loop link
  EXPECT_EQ(map.solve_counts().local, 0u);
  EXPECT_EQ(map.solve_counts().not_converged, 1u);
  EXPECT_EQ(map.solve_counts().failed, 0u);
  EXPECT_NE(log.text().find("whole-graph solve 1"), std::string::npos) << log.text();
  EXPECT_NE(log.text().find("did not converge after 1 iterations"), std::string::npos);
  // With room to converge: counted, not logged.
  ExperienceMap uncapped(ceres_params("none"));
  CapturedLog quiet;
  drive(uncapped, d, 0, d.actions.size());
  EXPECT_EQ(uncapped.solve_counts().whole, 1u);
  EXPECT_EQ(uncapped.solve_counts().not_converged, 0u);
  EXPECT_EQ(quiet.text(), "");
}

TEST(ExperienceMapCeres, LocalSolvesThenTheFinalWholeSolveGiveTheWholeGraphsMap) {
  const Drive d = square_drive(4);
  Drive twice = d;  // a second loop link, to experience 1
  twice.vrot.push_back(0.0);
  twice.actions.push_back(create_edge(static_cast<int>(d.actions.size()) - 2, 1));
  ExperienceMap whole(ceres_params("none"));
  ExperienceMap wide(local_params("none", 1000));  // every region is the whole graph
  ExperienceMap narrow(local_params("none", 4));
  drive(whole, twice, 0, twice.actions.size());
  drive(wide, twice, 0, twice.actions.size());
  drive(narrow, twice, 0, twice.actions.size());
  EXPECT_EQ(whole.solve_counts().whole, 2u);
  EXPECT_EQ(narrow.solve_counts().local, 2u);
  EXPECT_EQ(narrow.solve_counts().whole, 0u);
  for (std::size_t i = 0; i < whole.experiences().size(); ++i) {
    EXPECT_NEAR(whole.experiences()[i].x, wide.experiences()[i].x, 1e-9) << i;
    EXPECT_NEAR(whole.experiences()[i].y, wide.experiences()[i].y, 1e-9) << i;
  }
  const double narrow_gap = max_position_error(whole.experiences(), narrow.experiences());
  EXPECT_GT(narrow_gap, 1e-3);  // four experiences per loop cannot spread the drift as far
  whole.finish_run();           // map_local_size 0: nothing to do
  EXPECT_EQ(whole.solve_counts().whole, 2u);
  ExperienceMapParams kept_params = local_params("none", 4);
  kept_params.map_final_solve = 0;
  ExperienceMap kept(kept_params);
  drive(kept, twice, 0, twice.actions.size());
  kept.finish_run();
  EXPECT_EQ(kept.solve_counts().whole, 0u);
  narrow.finish_run();  // the whole graph from where the local solves left it: the same minimum
  EXPECT_EQ(narrow.solve_counts().whole, 1u);
  EXPECT_EQ(narrow.solve_counts().not_converged, 0u);
  // Within Ceres' stopping tolerances (relative cost change 1e-6) of each other, started apart.
  EXPECT_LT(max_position_error(whole.experiences(), narrow.experiences()), 1e-3);
}

TEST(MapSolverParams, LocalSolveKeysAreChecked) {
  ExperienceMapParams p;
  p.map_local_size = 1;  // a region holds at least the link's two ends
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "map_local_size");
  p.map_local_size = -5;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "map_local_size");
  p = ExperienceMapParams{};
  p.map_final_solve = 2;
  EXPECT_ERROR_MENTIONING(ParameterError, p.validate(), "map_final_solve");
  p = ExperienceMapParams{};
  EXPECT_EQ(p.map_local_size, 0);  // the whole graph, as before local solves existed
  p.map_local_size = 2;
  EXPECT_NO_THROW(p.validate());
}

}  // namespace
}  // namespace ratslam
