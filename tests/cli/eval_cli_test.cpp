// `ratslam eval` and `ratslam report` as a user runs them.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "eval/tiny_traversals.hpp"
#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

using Result = ratslam::test::CapturedRun;
Result run(const std::string& args) { return ratslam::test::run_cli_capturing(args); }

// A config file for the tiny images (16x8 templates, no crop).
std::string tiny_ini(const ratslam::test::TempDir& dir) {
  const std::string path = dir.str("tiny.txt");
  std::ofstream(path) << "[ratslam]\ntemplate_x_size=16\ntemplate_y_size=8\nvt_shift_match=1\n"
                         "vt_step_match=1\nvt_match_threshold=0.1\n";
  return path;
}

TEST(EvalCli, WritesSummaryCurvesAndReport) {
  ratslam::test::TempDir dir;
  const auto data = ratslam::test::make_tiny_traversals(dir.path() / "data", 8);
  const std::string out = dir.str("eval");
  const Result r = run("eval --images " + data.lap_a + " --images " + data.lap_b +
                       " --ground-truth " + data.ground_truth + " --tolerance 0 --frontend raw" +
                       " --config " + tiny_ini(dir) + " --thresholds 0:0.1:3 --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("raw_tiny"), std::string::npos) << r.output;
  std::ifstream in(fs::path(out) / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  ASSERT_EQ(summary["configs"].size(), 1u);
  EXPECT_EQ(summary["configs"][0]["name"], "raw_tiny");
  EXPECT_DOUBLE_EQ(summary["configs"][0]["best_f1"].get<double>(), 1.0);
  EXPECT_EQ(summary["configs"][0]["curve"].size(), 3u);
  EXPECT_TRUE(fs::exists(fs::path(out) / "pr_raw_tiny.csv"));

  const std::string html = dir.str("report/report.html");
  const Result rep = run("report --eval " + out + " --out " + html);
  ASSERT_EQ(rep.status, 0) << rep.output;
  EXPECT_GT(fs::file_size(html), 1000u);
}

TEST(EvalCli, ErrorsNameTheProblem) {
  ratslam::test::TempDir dir;
  const auto data = ratslam::test::make_tiny_traversals(dir.path() / "data", 3);
  fs::copy(data.lap_b, dir.path() / "evening");  // a traversal the ground truth does not name
  Result r = run("eval --images " + data.lap_a + " --images " + dir.str("evening") +
                 " --ground-truth " + data.ground_truth + " --out " + dir.str("o"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("not a column"), std::string::npos) << r.output;
  r = run("eval --images " + data.lap_a + " --ground-truth " + data.ground_truth +
          " --frontend raw,bogus --config " + tiny_ini(dir) + " --out " + dir.str("o"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("'bogus'"), std::string::npos) << r.output;
  r = run("eval --images " + data.lap_a + " --ground-truth " + data.ground_truth +
          " --perturb gamma:g=-1 --config " + tiny_ini(dir) + " --out " + dir.str("o"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("g must be"), std::string::npos) << r.output;
  r = run("report --eval " + dir.str() + " --out " + dir.str("r.html"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("summary.json"), std::string::npos) << r.output;
}

}  // namespace
