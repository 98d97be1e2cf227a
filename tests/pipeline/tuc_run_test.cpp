// A map-only run end to end: a hand-made TUC route (a 4 m square driven twice, odometry with a
// turn-rate bias, perfect loop candidates on the second lap) through use_tuc_dataset and
// run_sequence, judged against its own ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "config/ini_config.hpp"
#include "io/frame_source.hpp"
#include "io/tuc_dataset.hpp"
#include "pipeline/sequence_runner.hpp"
#include "pipeline/tuc_input.hpp"
#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"

namespace ratslam {
namespace {

namespace fs = std::filesystem;

constexpr double kDt = 0.1;     // s, odometry period
constexpr double kSpeed = 0.5;  // m/s
constexpr int kSide = 80;       // messages per 4 m side
constexpr int kTurn = 10;       // messages per quarter turn in place
constexpr int kLap = 4 * (kSide + kTurn);

struct Route {
  std::string input;         // odom2 + loop lines
  std::string ground_truth;  // point2 lines
};

// Message k's speeds act over (t_{k-1}, t_k], integrated turn-then-move as the map does.
Route make_route(double turn_bias) {
  std::ostringstream input, truth, loops;
  input.precision(12);
  truth.precision(12);
  double x = 0, y = 0, th = 0;
  for (int k = 0; k < 2 * kLap; ++k) {
    const int in_lap = k % kLap;
    const bool turning = in_lap % (kSide + kTurn) >= kSide;
    const double v = k == 0 || turning ? 0.0 : kSpeed;
    const double w = k == 0 || !turning ? 0.0 : (M_PI / 2) / (kTurn * kDt);
    if (k > 0) {
      th += w * kDt;
      x += v * kDt * std::cos(th);
      y += v * kDt * std::sin(th);
    }
    const double t = k * kDt;
    input << "odom2 " << t << ' ' << v << " 0 " << w + turn_bias << " 0.0025 0.0025 0.0001\n";
    if (k % 2 == 0) truth << "point2 " << t << ' ' << x << ' ' << y << " 0 0 0 0\n";
    // Second lap: every 5th message says it is where it was one lap earlier.
    if (k >= kLap && k % 5 == 0) loops << "loop " << t << ' ' << (k - kLap) * kDt << " 1\n";
  }
  return {input.str() + loops.str(), truth.str()};
}

struct Result {
  nlohmann::json summary;
  RunSummary run;
};

Result run_route(const test::TempDir& dir, const Route& route,
                 const frontends::LoopCandidateParams& loops,
                 const SystemConfig& config = preset_config("tuc")) {
  const fs::path gt = dir.path() / "GT.txt";
  std::ofstream(gt) << route.ground_truth;
  SequenceInput input;
  RunOptions options;
  options.out_dir = (dir.path() / "out").string();
  options.progress = false;
  options.plots = false;
  options.trajectory_gt = gt.string();
  use_tuc_dataset(parse_tuc_dataset(route.input, "route.txt"), "route.txt", loops, input, options);
  Result r;
  r.run = run_sequence(config, input, options);
  std::ifstream summary(dir.path() / "out" / "summary.json");
  summary >> r.summary;
  return r;
}

TEST(TucRun, WithoutLoopsEveryTrajectoryIsDeadReckoning) {
  test::TempDir dir;
  // Every candidate below the threshold: similarity 0.9 against 0.95.
  Route route = make_route(0.03);
  std::string& text = route.input;
  for (std::size_t at = text.find(" 1\n", text.find("loop ")); at != std::string::npos;
       at = text.find(" 1\n", at + 1))
    text.replace(at, 3, " 0.9\n");
  const Result r = run_route(dir, route, {0.95, 0.0});
  EXPECT_EQ(r.run.frames, 2u * kLap);
  EXPECT_EQ(r.run.recognised_frames, 0u);
  EXPECT_EQ(r.run.loop_closures, 0u);
  const double dr = r.summary["ate_rmse_dead_reckoning_m"];
  EXPECT_GT(dr, 0.1);  // 0.03 rad/s of bias over 72 s: metres of drift
  // No loop closure: the map is the odometry chain, and the online pose follows it.
  EXPECT_NEAR(r.summary["ate_rmse_online_m"].get<double>(), dr, 1e-6);
  EXPECT_NEAR(r.summary["ate_rmse_m"].get<double>(), dr, 1e-6);
  EXPECT_EQ(r.summary["ate_points"], kLap);  // 2 laps at 5 Hz
}

TEST(TucRun, LoopCandidatesCloseTheLoopAndReduceTheError) {
  test::TempDir dir;
  const Result r = run_route(dir, make_route(0.03), {0.5, 0.0});
  EXPECT_GT(r.run.recognised_frames, 0u);
  EXPECT_GT(r.run.loop_closures, 0u);
  const double dr = r.summary["ate_rmse_dead_reckoning_m"];
  EXPECT_LT(r.summary["ate_rmse_m"].get<double>(), dr);
  // The defaults (one place per second of travel) close the loop too, with far fewer places.
  test::TempDir other;
  const Result held = run_route(other, make_route(0.03), {});
  EXPECT_GT(held.run.loop_closures, 0u);
  EXPECT_LT(held.run.experiences, r.run.experiences / 2);
  EXPECT_LT(held.summary["ate_rmse_m"].get<double>(), dr);
}

TEST(TucRun, CeresSolvesThatStopEarlyAreCountedInTheSummary) {
  // One iteration per solve: every loop's local solve stops at the cap (the drift is metres),
  // and so does the final whole-graph solve; each is counted, none silently.
  SystemConfig config = preset_config("tuc");
  config.experience_map.map_solver = "ceres";
  config.experience_map.map_local_size = 20;
  config.experience_map.map_solver_iterations = 1;
  test::TempDir dir;
  const Result r = run_route(dir, make_route(0.03), {0.5, 0.0}, config);
  ASSERT_GT(r.run.loop_closures, 0u);
  const nlohmann::json& solves = r.summary.at("map_solves");
  EXPECT_EQ(solves.at("local"), r.run.loop_closures);  // one per loop link
  EXPECT_EQ(solves.at("whole"), 1);                    // the end of the run
  EXPECT_EQ(solves.at("failed"), 0);
  EXPECT_GE(solves.at("not_converged").get<std::size_t>(), 1u);
  EXPECT_EQ(solves.at("not_converged"), r.run.map_solves->not_converged);
  // Uncapped, the same run converges every time; relax writes no such counts at all.
  config.experience_map.map_solver_iterations = 200;
  test::TempDir uncapped;
  EXPECT_EQ(run_route(uncapped, make_route(0.03), {0.5, 0.0}, config)
                .summary.at("map_solves")
                .at("not_converged"),
            0);
  test::TempDir relax;
  EXPECT_FALSE(run_route(relax, make_route(0.03), {0.5, 0.0}).summary.contains("map_solves"));
}

TEST(TucRun, GroundTruthThatDoesNotCoverTheRunLeavesNoOutputs) {
  test::TempDir dir;
  Route route = make_route(0.0);
  // The first lap's ground truth only, cut at a line end.
  const std::string& gt = route.ground_truth;
  route.ground_truth = gt.substr(0, gt.find('\n', gt.size() / 2) + 1);
  test::expect_error_mentioning<InputError>(
      [&] {
        run_route(dir, route, {0.5, 0.0});
      },
      {"GT.txt", "does not cover the run"});
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "summary.json"));
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "frames.csv"));
}

}  // namespace
}  // namespace ratslam
