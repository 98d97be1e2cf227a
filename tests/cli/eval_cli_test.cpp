// `ratslam eval` and `ratslam report` as a user runs them.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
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
  EXPECT_TRUE(fs::exists(fs::path(out) / "recall_at_n_raw_tiny.csv"));
  EXPECT_NE(r.output.find("R@20"), std::string::npos) << r.output;  // the table's columns
  // 8 true matches at best: too few to lean on, and eval says so (log and summary.json).
  ASSERT_TRUE(summary["configs"][0].contains("warnings")) << summary.dump(1);
  EXPECT_NE(summary["configs"][0]["warnings"][0].get<std::string>().find("rests on 8 true"),
            std::string::npos);
  EXPECT_NE(r.output.find("rests on 8 true"), std::string::npos) << r.output;

  const std::string html = dir.str("report/report.html");
  const Result rep = run("report --eval " + out + " --out " + html);
  ASSERT_EQ(rep.status, 0) << rep.output;
  EXPECT_GT(fs::file_size(html), 1000u);
  std::ifstream page_in(html);
  const std::string page((std::istreambuf_iterator<char>(page_in)),
                         std::istreambuf_iterator<char>());
  EXPECT_NE(page.find("Warning, raw_tiny: the recall"), std::string::npos);
}

// A configuration with its own [sequence] length (a tuned chosen.ini) evaluated without
// --sequence: eval says that it evaluates the front end alone, and how to get the sequences.
TEST(EvalCli, AConfigsOwnSequenceLengthIsNamedWithoutSequence) {
  ratslam::test::TempDir dir;
  const auto data = ratslam::test::make_tiny_traversals(dir.path() / "data", 8);
  const std::string ini = dir.str("seq.ini");
  std::ofstream(ini) << "[ratslam]\ntemplate_x_size=16\ntemplate_y_size=8\nvt_shift_match=1\n"
                        "vt_step_match=1\n[sequence]\nlength=3\n";
  const std::string common = "eval --images " + data.lap_a + " --images " + data.lap_b +
                             " --ground-truth " + data.ground_truth +
                             " --tolerance 0 --frontend raw --no-runs --config " + ini;
  const Result alone = run(common + " --out " + dir.str("alone"));
  ASSERT_EQ(alone.status, 0) << alone.output;
  EXPECT_NE(alone.output.find("[sequence] length = 3, but eval matches sequences only with "
                              "--sequence L"),
            std::string::npos)
      << alone.output;
  const Result with = run(common + " --sequence 3 --out " + dir.str("with"));
  ASSERT_EQ(with.status, 0) << with.output;
  EXPECT_EQ(with.output.find("matches sequences only with"), std::string::npos) << with.output;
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
  // One traversal against a traversal ground truth: nothing to close a loop onto, so no figures
  // (they would be F1 0 and precision 1) and no output folder.
  r = run("eval --images " + data.lap_a + " --ground-truth " + data.ground_truth + " --config " +
          tiny_ini(dir) + " --out " + dir.str("single"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("no frame of the 3 has a true place"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("two or more --images"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "single"));
  r = run("report --eval " + dir.str() + " --out " + dir.str("r.html"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("summary.json"), std::string::npos) << r.output;
  // VPR-Bench's pickled .npy: one line saying how to convert it; bad --recall-at and
  // --positive-radius values are refused before any work.
  std::ofstream(dir.str("ground_truth_new.npy")) << "\x93NUMPY";
  r = run("eval --images " + data.lap_a + " --images " + data.lap_b + " --ground-truth " +
          dir.str("ground_truth_new.npy") + " --config " + tiny_ini(dir) + " --out " +
          dir.str("npy"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("tools/vprbench_ground_truth.py"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "npy"));
  for (const char* bad : {"--recall-at 0", "--recall-at 5,x", "--positive-radius -1"}) {
    r = run("eval --images " + data.lap_a + " --images " + data.lap_b + " --ground-truth " +
            data.ground_truth + " --config " + tiny_ini(dir) + " " + bad + " --out " +
            dir.str("bad"));
    EXPECT_NE(r.status, 0) << bad;
    EXPECT_NE(r.output.find(std::string(bad).substr(0, std::string(bad).find(' '))),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(dir.path() / "bad")) << bad;
  }
}

}  // namespace
