// `ratslam tune` as a user runs it: the local path's outputs, the batch-scheduler path
// (--trials-out, one --run-trial per trial, --merge) picking the same, and errors that name the
// problem.
#include <gtest/gtest.h>

#include <cstdio>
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

// --objective map: every trial also runs the whole system on each part; the pick, the report
// and the batch path (the objective travels in the trials file) read the choose part's map.
TEST_F(TuneCli, MapObjectiveLocallyAndThroughTheBatchPath) {
  std::ofstream(dir_.str("map_space.ini"))
      << "[space]\nratslam.exp_anchor = template, reseat\nsequence.length = 3\n";
  const std::string in = "tune --reference " + route_.reference + " --query " + route_.query +
                         " --ground-truth " + route_.ground_truth + " --tolerance 0 --config " +
                         dir_.str("base.ini") + " --space " + dir_.str("map_space.ini") +
                         " --objective map --map-precision 0.9";
  const auto local = run_cli_capturing(in + " --out " + dir_.str("map_local"));
  ASSERT_EQ(local.status, 0) << local.output;
  const auto s = nlohmann::json::parse(read_text(dir_.path() / "map_local" / "summary.json"));
  EXPECT_EQ(s["objective"], "map");
  EXPECT_EQ(s["min_map_precision"], 0.9);
  ASSERT_TRUE(s.contains("choose_map_localised")) << s.dump(1);
  EXPECT_EQ(s["trials"].size(), 2u);
  for (const auto& t : s["trials"]) EXPECT_TRUE(t.contains("choose_map")) << t.dump();
  const std::string report = read_text(dir_.path() / "map_local" / "report.md");
  EXPECT_NE(report.find("by its map (--objective map)"), std::string::npos) << report;
  EXPECT_NE(read_text(dir_.path() / "map_local" / "trials.csv").find("choose_map_localised"),
            std::string::npos);

  const std::string trials = dir_.str("map_trials.json");
  ASSERT_EQ(run_cli_capturing(in + " --trials-out " + trials).status, 0);
  for (int k = 0; k < 2; ++k)
    ASSERT_EQ(run_cli_capturing("tune --trials " + trials + " --run-trial " + std::to_string(k) +
                                " --out " + dir_.str("map_parts") + " --overwrite")
                  .status,
              0);
  const auto merged = run_cli_capturing("tune --trials " + trials + " --merge " +
                                        dir_.str("map_parts") + " --out " + dir_.str("map_merged"));
  ASSERT_EQ(merged.status, 0) << merged.output;
  const auto m = nlohmann::json::parse(read_text(dir_.path() / "map_merged" / "summary.json"));
  EXPECT_EQ(m["objective"], "map");
  EXPECT_EQ(m["chosen_trial"], s["chosen_trial"]);
  EXPECT_EQ(m["choose_map_localised"], s["choose_map_localised"]);

  const auto bad = run_cli_capturing(in + " --objective maps --out " + dir_.str("map_bad"));
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("--objective"), std::string::npos) << bad.output;
  const auto far = run_cli_capturing(in + " --map-precision 2 --out " + dir_.str("map_bad"));
  EXPECT_NE(far.status, 0);
  EXPECT_NE(far.output.find("--map-precision"), std::string::npos) << far.output;
  const auto both = run_cli_capturing(in + " --pick worst-set --out " + dir_.str("map_bad"));
  EXPECT_NE(both.status, 0);
  EXPECT_NE(both.output.find("worst-set pick"), std::string::npos) << both.output;
  EXPECT_FALSE(fs::exists(dir_.path() / "map_bad" / "chosen.ini"));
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

// --fixed: a route's own settings on its set. Applied (the chosen INI names them, the space's
// other keys are tuned), refused naming the problem when the space varies the same key or the
// count does not fit the sets; a refusal writes nothing.
TEST_F(TuneCli, FixedSettingsAreAppliedOrRefused) {
  std::ofstream(dir_.str("radius.ini")) << "[space]\nsequence.enhancement_radius = 3, 6\n";
  const std::string sets = "tune --reference " + route_.reference + " --query " + route_.query +
                           " --ground-truth " + route_.ground_truth + " --tolerance 0 --config " +
                           dir_.str("base.ini");
  const auto ok = run_cli_capturing(sets + " --space " + dir_.str("radius.ini") +
                                    " --fixed 'sequence.length=8' --out " + dir_.str("fixed"));
  ASSERT_EQ(ok.status, 0) << ok.output;
  const std::string ini = read_text(dir_.path() / "fixed" / "chosen.ini");
  EXPECT_NE(ini.find("as tuned: set 1: sequence.length=8"), std::string::npos) << ini;
  EXPECT_NE(read_text(dir_.path() / "fixed" / "trials.csv").find("sequence.enhancement_radius=6"),
            std::string::npos);
  const auto clash =
      run_cli_capturing(inputs() + " --fixed 'sequence.length=8' --out " + dir_.str("clash"));
  EXPECT_NE(clash.status, 0);
  EXPECT_NE(clash.output.find("calibration set 1 fixes 'sequence.length'"), std::string::npos)
      << clash.output;
  const auto count = run_cli_capturing(inputs() +
                                       " --fixed 'frontend=raw' --fixed "
                                       "'frontend=gist' --out " +
                                       dir_.str("count"));
  EXPECT_NE(count.status, 0);
  EXPECT_NE(count.output.find("2 fixed settings for 1 calibration sets"), std::string::npos)
      << count.output;
  EXPECT_FALSE(fs::exists(dir_.path() / "clash"));
  EXPECT_FALSE(fs::exists(dir_.path() / "count"));
  // start_length with --same-queries: scored the same whatever its value, so tune says so.
  std::ofstream(dir_.str("start.ini")) << "[space]\nsequence.start_length = 0, 2\n";
  const auto same =
      run_cli_capturing(sets + " --space " + dir_.str("start.ini") +
                        " --fixed 'sequence.length=8' --same-queries --out " + dir_.str("same"));
  ASSERT_EQ(same.status, 0) << same.output;
  EXPECT_NE(same.output.find("every start_length will score the same"), std::string::npos)
      << same.output;
  EXPECT_EQ(ok.output.find("every start_length"), std::string::npos);
}

// One sequence that revisits itself (--images): a route of 60 frames (12 looks, each shown
// several times, runs of 3 unique) driven twice in one folder, with a pair list; the split after
// half the revisit frames, the same trials through the batch path, and the two forms of input
// refused together.
TEST_F(TuneCli, OneSequenceRevisitingItself) {
  const ratslam::test::RepeatingRoute route = ratslam::test::make_repeating_route(60, 12, 3);
  const fs::path loop = dir_.path() / "loop";
  fs::create_directories(loop);
  std::ofstream pairs(dir_.str("pairs.csv"));
  pairs << "query_image,matching_image\n";
  auto name = [](int f) {
    char n[16];
    std::snprintf(n, sizeof(n), "%03d.png", f);
    return std::string(n);
  };
  for (int f = 0; f < 120; ++f) {
    // The first pass noisy, the revisit noise-free: no two frames are identical.
    cv::imwrite((loop / name(f)).string(), f < 60 ? route.queries[f] : route.references[f - 60]);
    if (f >= 60) pairs << name(f) << "," << name(f - 60) << "\n";
  }
  pairs.close();
  std::ofstream(dir_.str("base_one.ini"))
      << "[ratslam]\ntemplate_x_size=16\ntemplate_y_size=8\nvt_shift_match=0\n"
         "vt_step_match=1\nvt_match_threshold=0.001\n[sequence]\nuniqueness_radius=2\n";
  const std::string inputs = "tune --images " + loop.string() + " --ground-truth " +
                             dir_.str("pairs.csv") + " --min-gap 10 --config " +
                             dir_.str("base_one.ini") + " --space " + dir_.str("space.json");
  const auto local = run_cli_capturing(inputs + " --out " + dir_.str("one"));
  ASSERT_EQ(local.status, 0) << local.output;
  const std::string report = read_text(dir_.path() / "one" / "report.md");
  EXPECT_NE(report.find("One sequence of 120 frames"), std::string::npos) << report;
  EXPECT_NE(report.find("Frames 0..89 choose, frames 90..119 report (30 and 30"), std::string::npos)
      << report;
  const auto summary = nlohmann::json::parse(read_text(dir_.path() / "one" / "summary.json"));
  EXPECT_TRUE(summary["sets"][0]["one_sequence"].get<bool>());
  EXPECT_GT(summary["choose_best_f1"].get<double>(), 0.8);  // the revisit is found

  const std::string trials = dir_.str("one_trials.json");
  ASSERT_EQ(run_cli_capturing(inputs + " --trials-out " + trials).status, 0);
  const auto one = run_cli_capturing("tune --trials " + trials + " --run-trial 1 --out " +
                                     dir_.str("one_batch"));
  ASSERT_EQ(one.status, 0) << one.output;
  const auto batch = nlohmann::json::parse(read_text(dir_.path() / "one_batch" / "trial_1.json"));
  EXPECT_EQ(batch["choose"], summary["trials"][1]["choose"]);
  EXPECT_EQ(batch["report"], summary["trials"][1]["report"]);

  // A reference folder without its query is refused, naming the pairing.
  const auto unpaired = run_cli_capturing(inputs + " --reference " + route_.reference + " --out " +
                                          dir_.str("unpaired"));
  EXPECT_NE(unpaired.status, 0);
  EXPECT_NE(unpaired.output.find("in pairs"), std::string::npos) << unpaired.output;

  // The pair and the loop as one calibration: both listed, a ground truth and a tolerance each.
  const auto both = run_cli_capturing(
      "tune --reference " + route_.reference + " --query " + route_.query + " --images " +
      loop.string() + " --ground-truth " + route_.ground_truth + " --ground-truth " +
      dir_.str("pairs.csv") + " --tolerance 0 --tolerance 0 --min-gap 10 --config " +
      dir_.str("base_one.ini") + " --space " + dir_.str("space.json") + " --out " +
      dir_.str("both"));
  ASSERT_EQ(both.status, 0) << both.output;
  const std::string both_report = read_text(dir_.path() / "both" / "report.md");
  EXPECT_NE(both_report.find("**Calibration set 1.** 60 references, 60 queries"), std::string::npos)
      << both_report;
  EXPECT_NE(both_report.find("**Calibration set 2.** One sequence of 120 frames"),
            std::string::npos)
      << both_report;
  // Tolerances as ground truths: one for all or one per set; another count is named.
  const auto three = run_cli_capturing(
      "tune --reference " + route_.reference + " --query " + route_.query + " --images " +
      loop.string() + " --ground-truth " + route_.ground_truth + " --ground-truth " +
      dir_.str("pairs.csv") + " --tolerance 0 --tolerance 0 --tolerance 1 --config " +
      dir_.str("base_one.ini") + " --out " + dir_.str("three"));
  EXPECT_NE(three.status, 0);
  EXPECT_NE(three.output.find("3 tolerances for 2 calibration sets"), std::string::npos)
      << three.output;
  const auto pooled = nlohmann::json::parse(read_text(dir_.path() / "both" / "summary.json"));
  EXPECT_EQ(pooled["sets"].size(), 2u);
  EXPECT_EQ(pooled["trials"][0]["sets"].size(), 2u);
}

}  // namespace
