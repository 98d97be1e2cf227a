// `ratslam run --tuc` as a user runs it: a tiny TUC file to a summary with the ATE keys, and the
// bad inputs (a loop into the future, a threshold out of range, odometry given twice) as
// one-line errors with no outputs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"

namespace fs = std::filesystem;
using ratslam::test::run_cli;
using ratslam::test::TempDir;

namespace {

// 20 s straight at 0.5 m/s; ground truth at 5 Hz on the same line.
void write_route(const fs::path& input, const fs::path& gt) {
  std::ofstream in(input), truth(gt);
  for (int k = 0; k <= 200; ++k) {
    in << "odom2 " << k * 0.1 << (k == 0 ? " 0" : " 0.5") << " 0 0 0.0025 0.0025 0.0001\n";
    if (k % 2 == 0)
      truth << "point2 " << k * 0.1 << ' ' << 0.05 * (k - 1 > 0 ? k - 1 : 0) << " 0 0 0 0 0\n";
  }
  in << "loop 15 2 0.3\n";
}

}  // namespace

TEST(TucRunCli, WritesTheErrorsIntoTheSummary) {
  TempDir dir;
  write_route(dir.path() / "in.txt", dir.path() / "gt.txt");
  const auto r = run_cli("run --tuc " + (dir.path() / "in.txt").string() + " --trajectory-gt " +
                             (dir.path() / "gt.txt").string() +
                             " --view-period 0 --no-plots --out " + (dir.path() / "out").string(),
                         dir);
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json summary;
  std::ifstream(dir.path() / "out" / "summary.json") >> summary;
  EXPECT_EQ(summary["frames"], 201);
  EXPECT_EQ(summary["recognised_frames"], 0);  // the one candidate is below 0.5
  // A straight line: odometry and truth agree up to the one-message lag of the truth.
  EXPECT_LT(summary["ate_rmse_dead_reckoning_m"].get<double>(), 0.06);
  EXPECT_TRUE(summary.contains("ate_rmse_m"));
  EXPECT_TRUE(summary.contains("ate_rmse_online_m"));
}

TEST(TucRunCli, BadInputIsOneLineNamingTheFileAndLine) {
  TempDir dir;
  write_route(dir.path() / "in.txt", dir.path() / "gt.txt");
  std::ofstream(dir.path() / "in.txt", std::ios::app) << "loop 16 17 1\n";
  const std::string out = (dir.path() / "out").string();
  auto r = run_cli("run --tuc " + (dir.path() / "in.txt").string() + " --out " + out, dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("in.txt:203"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not yet seen"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(fs::path(out) / "summary.json"));
  r = run_cli("run --tuc " + (dir.path() / "gt.txt").string() + " --loop-threshold 2 --out " + out,
              dir);
  EXPECT_NE(r.status, 0);
  r = run_cli("run --tuc " + (dir.path() / "in.txt").string() + " --odometry x.csv --out " + out,
              dir);
  EXPECT_NE(r.status, 0);
}

TEST(TucRunCli, CeresMapSolverRunsAndABadNameIsAnErrorNamingIt) {
  TempDir dir;
  write_route(dir.path() / "in.txt", dir.path() / "gt.txt");
  const std::string in = (dir.path() / "in.txt").string();
  auto r = run_cli("run --tuc " + in + " --map-solver ceres --view-period 0 --no-plots --out " +
                       (dir.path() / "ok").string(),
                   dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir.path() / "ok" / "summary.json"));
  const std::string out = (dir.path() / "bad").string();
  r = run_cli("run --tuc " + in + " --map-solver sba --out " + out, dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("map_solver"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'sba'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(TucEvalCli, SweepsTheLoopThresholdIntoOneTable) {
  TempDir dir;
  write_route(dir.path() / "in.txt", dir.path() / "gt.txt");
  const std::string in = (dir.path() / "in.txt").string();
  const std::string gt = (dir.path() / "gt.txt").string();
  auto r = run_cli("eval --tuc " + in + " --trajectory-gt " + gt +
                       " --loop-thresholds 0.2,0.5 --view-period 0 --out " +
                       (dir.path() / "sweep").string(),
                   dir);
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json summary;
  std::ifstream(dir.path() / "sweep" / "summary.json") >> summary;
  ASSERT_EQ(summary["thresholds"].size(), 2u);
  EXPECT_EQ(summary["thresholds"][0]["loop_threshold"], 0.2);
  EXPECT_EQ(summary["thresholds"][1]["loop_threshold"], 0.5);
  // The one candidate (s = 0.3) counts at 0.2 only; at 0.5 the run is dead reckoning.
  EXPECT_EQ(summary["thresholds"][1]["loop_closures"], 0);
  EXPECT_TRUE(summary["thresholds"][0].contains("ate_rmse_m"));
  EXPECT_TRUE(fs::exists(dir.path() / "sweep" / "threshold_0.2" / "summary.json"));
  // A threshold out of range is refused before any run, naming it; nothing is written.
  const std::string bad = (dir.path() / "bad").string();
  r = run_cli(
      "eval --tuc " + in + " --trajectory-gt " + gt + " --loop-thresholds 0.5,2 --out " + bad, dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("'loop_threshold' = 2"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(fs::path(bad) / "summary.json"));
  EXPECT_FALSE(fs::exists(fs::path(bad) / "threshold_0.5"));
}

TEST(TucRunCli, GroundTruthGivesTrajectoryCsvAndIsDrawnOnTheMap) {
  TempDir dir;
  write_route(dir.path() / "in.txt", dir.path() / "gt.txt");
  const fs::path out = dir.path() / "out";
  const auto r =
      run_cli("run --tuc " + (dir.path() / "in.txt").string() + " --trajectory-gt " +
                  (dir.path() / "gt.txt").string() + " --view-period 0 --out " + out.string(),
              dir);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream csv(out / "trajectory.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "time,gt_x,gt_y,map_x,map_y,error_m");
  std::size_t rows = 0;
  double sum_sq = 0;
  while (std::getline(csv, line)) {
    std::vector<double> f;
    std::istringstream fields(line);
    for (std::string v; std::getline(fields, v, ',');) f.push_back(std::stod(v));
    ASSERT_EQ(f.size(), 6u) << line;
    EXPECT_NEAR(std::hypot(f[3] - f[1], f[4] - f[2]), f[5], 1e-6) << line;
    sum_sq += f[5] * f[5];
    ++rows;
  }
  nlohmann::json summary;
  std::ifstream(out / "summary.json") >> summary;
  EXPECT_EQ(rows, summary["ate_points"].get<std::size_t>());
  EXPECT_NEAR(std::sqrt(sum_sq / static_cast<double>(rows)), summary["ate_rmse_m"].get<double>(),
              1e-6);
  EXPECT_TRUE(summary.contains("ate_alignment"));
  // The straight route's ground truth lies under its map, hidden by it, so only the legend shows
  // its orange; a run without ground truth has none (tests/io/plots_test.cpp checks the line).
  auto orange_pixels = [](const fs::path& png) {
    const cv::Mat map = cv::imread(png.string(), cv::IMREAD_COLOR);
    EXPECT_FALSE(map.empty()) << png;
    int n = 0;
    for (int y = 0; y < map.rows; ++y)
      for (int x = 0; x < map.cols; ++x) {
        const cv::Vec3b p = map.at<cv::Vec3b>(y, x);
        n += p[0] <= 40 && std::abs(p[1] - 160) <= 40 && p[2] >= 215;
      }
    return n;
  };
  EXPECT_GT(orange_pixels(out / "map.png"), 10);
  const auto plain = run_cli("run --tuc " + (dir.path() / "in.txt").string() +
                                 " --view-period 0 --out " + (dir.path() / "plain").string(),
                             dir);
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_EQ(orange_pixels(dir.path() / "plain" / "map.png"), 0);
  EXPECT_FALSE(fs::exists(dir.path() / "plain" / "trajectory.csv"));
}
