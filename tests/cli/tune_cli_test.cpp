// `ratslam tune` as a user runs it: the local path's outputs, the batch-scheduler path
// (--trials-out, one --run-trial per trial, --merge) picking the same, and errors that name the
// problem.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "sequence_matching/repeating_route.hpp"
#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using ratslam::test::run_cli_capturing;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class TuneCli : public ::testing::Test {
 protected:
  void SetUp() override {
    route_ = ratslam::test::save_repeating_route(ratslam::test::make_repeating_route(60, 4, 6),
                                                 dir_.path() / "data");
    std::ofstream(dir_.str("base.ini"))
        << "[ratslam]\ntemplate_x_size=16\ntemplate_y_size=8\nvt_shift_match=0\n"
           "vt_step_match=1\n[sequence]\nuniqueness_radius=2\n";
    std::ofstream(dir_.str("space.json"))
        << R"({"sequence.length": [3, 8], "sequence.enhancement_radius": [3, 6]})";
  }
  std::string inputs() const {
    return "tune --reference " + route_.reference + " --query " + route_.query +
           " --ground-truth " + route_.ground_truth + " --tolerance 0 --config " +
           dir_.str("base.ini") + " --space " + dir_.str("space.json");
  }
  ratslam::test::TempDir dir_;
  ratslam::test::SavedRoute route_;
};

TEST_F(TuneCli, BatchSchedulerPathPicksAsTheLocalPath) {
  const auto local = run_cli_capturing(inputs() + " --out " + dir_.str("local"));
  ASSERT_EQ(local.status, 0) << local.output;
  for (const char* f :
       {"chosen.ini", "trials.csv", "report.md", "pr_choose.csv", "pr_report.csv", "summary.json"})
    EXPECT_TRUE(fs::exists(dir_.path() / "local" / f)) << f;
  const std::string report = read_text(dir_.path() / "local" / "report.md");
  EXPECT_NE(report.find("Queries 0..29 choose"), std::string::npos) << report;

  const std::string trials = dir_.str("trials.json");
  const auto listed = run_cli_capturing(inputs() + " --trials-out " + trials);
  ASSERT_EQ(listed.status, 0) << listed.output;
  EXPECT_EQ(nlohmann::json::parse(read_text(trials))["trials"].size(), 4u);
  for (int k = 0; k < 4; ++k) {
    // Two "machines": even trials in one folder, odd in another.
    const std::string out = dir_.str(k % 2 ? "odd" : "even");
    const auto r = run_cli_capturing("tune --trials " + trials + " --run-trial " +
                                     std::to_string(k) + " --out " + out + " --overwrite");
    ASSERT_EQ(r.status, 0) << r.output;
  }
  const auto merged =
      run_cli_capturing("tune --trials " + trials + " --merge " + dir_.str("even") + " --merge " +
                        dir_.str("odd") + " --out " + dir_.str("merged"));
  ASSERT_EQ(merged.status, 0) << merged.output;
  EXPECT_EQ(read_text(dir_.path() / "merged" / "chosen.ini"),
            read_text(dir_.path() / "local" / "chosen.ini"));
  const auto a = nlohmann::json::parse(read_text(dir_.path() / "local" / "summary.json"));
  const auto b = nlohmann::json::parse(read_text(dir_.path() / "merged" / "summary.json"));
  EXPECT_EQ(a["chosen_trial"], b["chosen_trial"]);
  EXPECT_EQ(a["report_f1_at_chosen_threshold"], b["report_f1_at_chosen_threshold"]);
  EXPECT_GT(a["choose_best_f1"].get<double>(), 0.8);  // the sequences find this route

  // A missing trial is named, and nothing is written.
  fs::remove(dir_.path() / "odd" / "trial_3.json");
  const auto missing =
      run_cli_capturing("tune --trials " + trials + " --merge " + dir_.str("even") + " --merge " +
                        dir_.str("odd") + " --out " + dir_.str("merged2"));
  EXPECT_NE(missing.status, 0);
  EXPECT_NE(missing.output.find("trial_3.json"), std::string::npos) << missing.output;
  EXPECT_FALSE(fs::exists(dir_.path() / "merged2" / "chosen.ini"));
}

TEST_F(TuneCli, BadSpaceIsNamed) {
  std::ofstream(dir_.str("bad.ini")) << "[space]\nsequence.speed_min = 0.8, -2\n";
  const auto r = run_cli_capturing("tune --reference " + route_.reference + " --query " +
                                   route_.query + " --ground-truth " + route_.ground_truth +
                                   " --space " + dir_.str("bad.ini") + " --out " + dir_.str("o"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("speed_min"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("trial 1"), std::string::npos) << r.output;
}

}  // namespace
