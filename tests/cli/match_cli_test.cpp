// `ratslam match` as a user runs it: outputs that parse, summary.json's fields, `ratslam report`
// on the result, and the errors that name the problem and leave no output behind.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "eval/tiny_traversals.hpp"
#include "sequence_matching/repeating_route.hpp"
#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

using Result = ratslam::test::CapturedRun;
Result run(const std::string& args) { return ratslam::test::run_cli_capturing(args); }

// 16x8 templates without shifts, and a [sequence] section for the 60-frame route.
std::string route_ini(const ratslam::test::TempDir& dir, const std::string& extra = "") {
  const std::string path = dir.str("route.ini");
  std::ofstream(path) << "[ratslam]\ntemplate_x_size=16\ntemplate_y_size=8\nvt_shift_match=0\n"
                         "vt_step_match=1\n[sequence]\nlength=8\nenhancement_radius=5\n"
                         "uniqueness_radius=2\nuniqueness_threshold=0.1\n"
                      << extra;
  return path;
}

std::vector<std::vector<std::string>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

class MatchCli : public ::testing::Test {
 protected:
  void SetUp() override {
    route_ = ratslam::test::save_repeating_route(ratslam::test::make_repeating_route(60, 4, 6),
                                                 dir_.path() / "data");
  }
  std::string base(const std::string& out) const {
    return "match --reference " + route_.reference + " --query " + route_.query + " --out " + out +
           " --backend cpu --no-progress";
  }
  ratslam::test::TempDir dir_;
  ratslam::test::SavedRoute route_;
};

TEST_F(MatchCli, WritesMatchesMatrixSummaryAndAReport) {
  const std::string out = dir_.str("out");
  const Result r = run(base(out) + " --config " + route_ini(dir_) + " --ground-truth " +
                       route_.ground_truth + " --tolerance 0");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("difference matrix"), std::string::npos) << r.output;

  const auto rows = read_csv(fs::path(out) / "matches.csv");
  ASSERT_EQ(rows.size(), 61u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"query", "reference", "score", "uniqueness",
                                               "matched", "second_reference"}));
  for (std::size_t q = 0; q < 60; ++q) {
    const auto& f = rows[q + 1];
    ASSERT_EQ(f.size(), 6u);
    EXPECT_EQ(f[0], std::to_string(q));
    if (q < 7) {  // L - 1 = 7 queries without a decision
      EXPECT_EQ(f[1], "-1") << q;
      EXPECT_EQ(f[4], "0") << q;
    } else {
      EXPECT_EQ(f[1], std::to_string(q)) << "query " << q;
      EXPECT_EQ(f[4], "1") << "query " << q;
      EXPECT_GT(std::stod(f[3]), 0.1);
    }
  }
  const cv::Mat png = cv::imread((fs::path(out) / "difference_matrix.png").string());
  EXPECT_FALSE(png.empty());

  std::ifstream in(fs::path(out) / "summary.json");
  const auto s = nlohmann::json::parse(in);
  EXPECT_EQ(s["command"], "match");
  EXPECT_EQ(s["references"], 60);
  EXPECT_EQ(s["queries"], 60);
  EXPECT_EQ(s["decided"], 53);
  EXPECT_EQ(s["declared"], 53);
  EXPECT_EQ(s["positives"], 60);
  EXPECT_EQ(s["sequence"]["length"], 8);
  EXPECT_EQ(s["sequence"]["speeds"].size(), 5u);
  EXPECT_TRUE(s["timings"].contains("difference_matrix_s"));
  EXPECT_TRUE(s["timings"].contains("sequence_search_s"));
  ASSERT_EQ(s["configs"].size(), 1u);
  const auto& c = s["configs"][0];
  EXPECT_EQ(c["name"], "raw_route_L8");
  // Every decided query is right: precision 1, recall 53 / 60.
  EXPECT_NEAR(c["recall_at_100_precision"].get<double>(), 53.0 / 60.0, 1e-9);
  EXPECT_NEAR(c["best_f1"].get<double>(), 2 * (53.0 / 60.0) / (1 + 53.0 / 60.0), 1e-9);
  EXPECT_GT(c["auc"].get<double>(), 0.8);
  EXPECT_TRUE(fs::exists(fs::path(out) / "pr_raw_route_L8.csv"));
  // Each searched query ranks its own reference first; the first L - 1 are never searched.
  ASSERT_EQ(c["recall_at_n"].size(), 4u);
  for (const auto& n : c["recall_at_n"]) {
    EXPECT_EQ(n["hits"], 53);
    EXPECT_EQ(n["queries"], 60);
  }
  EXPECT_EQ(read_csv(fs::path(out) / "recall_at_n_raw_route_L8.csv")[1],
            (std::vector<std::string>{"1", "0.8833333333", "53", "60"}));
  EXPECT_NE(r.output.find("R@20"), std::string::npos) << r.output;

  const std::string html = dir_.str("report.html");
  const Result rep = run("report --eval " + out + " --out " + html);
  ASSERT_EQ(rep.status, 0) << rep.output;
  EXPECT_GT(fs::file_size(html), 1000u);
}

// The same ground truth as a per-query list CSV (query q's true reference is q) gives the same
// figures; --recall-at picks the N.
TEST_F(MatchCli, PerQueryListCsvGivesTheTablesFigures) {
  std::ofstream list(dir_.str("list.csv"));
  list << "query_index,query_file,ref_indices\n";
  for (int q = 0; q < 60; ++q) list << q << ",," << q << "\n";
  list.close();
  const std::string table = dir_.str("table"), listed = dir_.str("listed");
  const std::string common = " --config " + route_ini(dir_) + " --tolerance 0 --recall-at 1,2";
  ASSERT_EQ(run(base(table) + common + " --ground-truth " + route_.ground_truth).status, 0);
  const Result r = run(base(listed) + common + " --ground-truth " + dir_.str("list.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream a(fs::path(table) / "summary.json"), b(fs::path(listed) / "summary.json");
  const auto ja = nlohmann::json::parse(a), jb = nlohmann::json::parse(b);
  EXPECT_EQ(jb["ground_truth"]["kind"], "reference_lists");
  for (const char* key : {"best_f1", "auc", "recall_at_100_precision", "curve", "recall_at_n"})
    EXPECT_EQ(ja["configs"][0][key], jb["configs"][0][key]) << key;
  EXPECT_EQ(jb["configs"][0]["recall_at_n"].size(), 2u);
  const Result bad = run(base(dir_.str("bad")) + common.substr(0, common.find(" --recall-at")) +
                         " --recall-at 0 --ground-truth " + dir_.str("list.csv"));
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("--recall-at"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir_.path() / "bad" / "summary.json"));
}

TEST_F(MatchCli, SequenceOptionOverridesTheConfigAndNoTruthStillWritesMatches) {
  const std::string out = dir_.str("out");
  const Result r = run(base(out) + " --config " + route_ini(dir_) + " --sequence 12");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto rows = read_csv(fs::path(out) / "matches.csv");
  ASSERT_EQ(rows.size(), 61u);
  EXPECT_EQ(rows[11][1], "-1");  // query 10: fewer than 12 frames
  EXPECT_EQ(rows[12][1], "11");
  std::ifstream in(fs::path(out) / "summary.json");
  const auto s = nlohmann::json::parse(in);
  EXPECT_EQ(s["sequence"]["length"], 12);
  EXPECT_TRUE(s["configs"].empty());
  EXPECT_FALSE(fs::exists(fs::path(out) / "pr_raw_route_L12.csv"));
}

// The threshold counts of a pr_NAME.csv (eval's format): threshold -> true + false matches.
std::map<std::string, int> declared_by_threshold(const fs::path& pr_csv) {
  std::map<std::string, int> declared;
  const auto rows = read_csv(pr_csv);
  for (std::size_t i = 1; i < rows.size(); ++i)
    declared[rows[i][0]] = std::stoi(rows[i][4]) + std::stoi(rows[i][5]);
  return declared;
}

// One decision rule online and in batch (sequence_uniqueness.hpp): a planted case where no end
// has a rival outside ±uniqueness_radius (the radius covers every frame). `eval --sequence`
// (online) decides nothing there; `match` used to declare every decided query at every
// threshold. Now both declare no match at any threshold. The front end's own single frames are
// off (vt_match_threshold 0: the lap_b frames carry noise), so eval's counts are the sequence's.
TEST(MatchAndEval, DecideAPlantedCaseWithoutASecondCandidateAlike) {
  ratslam::test::TempDir dir;
  const auto data = ratslam::test::make_tiny_traversals(dir.path() / "data", 8);
  const std::string ini = dir.str("planted.ini");
  std::ofstream(ini) << "[ratslam]\ntemplate_x_size=16\ntemplate_y_size=8\nvt_shift_match=1\n"
                        "vt_step_match=1\nvt_match_threshold=0\n[sequence]\nlength=3\n"
                        "enhancement_radius=1\nuniqueness_radius=20\nexclude_recent=3\n";
  const std::string common = " --config " + ini + " --ground-truth " + data.ground_truth +
                             " --tolerance 0 --thresholds 0,0.5 --backend cpu --no-progress";
  const Result m = run("match --reference " + data.lap_a + " --query " + data.lap_b + " --out " +
                       dir.str("match") + common);
  ASSERT_EQ(m.status, 0) << m.output;
  const Result e = run("eval --images " + data.lap_a + " --images " + data.lap_b +
                       " --frontend raw --sequence 3 --no-runs --out " + dir.str("eval") + common);
  ASSERT_EQ(e.status, 0) << e.output;
  std::map<std::string, fs::path> pr;
  for (const char* run_dir : {"match", "eval"})
    for (const auto& f : fs::directory_iterator(dir.path() / run_dir))
      if (f.path().filename().string().rfind("pr_", 0) == 0) pr[run_dir] = f.path();
  ASSERT_EQ(pr.size(), 2u);
  const std::map<std::string, int> batch = declared_by_threshold(pr["match"]);
  const std::map<std::string, int> online = declared_by_threshold(pr["eval"]);
  ASSERT_EQ(batch.size(), 2u);
  EXPECT_EQ(batch, online);
  for (const auto& [threshold, declared] : batch) EXPECT_EQ(declared, 0) << threshold;
  // Batch: the queries with L frames are decided (a best end) but none is declared.
  std::ifstream in(dir.path() / "match" / "summary.json");
  const auto s = nlohmann::json::parse(in);
  EXPECT_EQ(s["decided"], 6);
  EXPECT_EQ(s["declared"], 0);
}

// Each failure names the value and leaves no output that looks complete.
TEST_F(MatchCli, ErrorsNameTheProblemAndWriteNothing) {
  const std::string out = dir_.str("out");
  auto expect_failure = [&](const std::string& args, const std::string& needle) {
    const Result r = run(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_NE(r.output.find(needle), std::string::npos) << args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(fs::path(out) / "matches.csv")) << args;
    EXPECT_FALSE(fs::exists(fs::path(out) / "summary.json")) << args;
  };
  const std::string ini = route_ini(dir_);
  fs::create_directories(dir_.path() / "empty");
  expect_failure("match --reference " + dir_.str("missing") + " --query " + route_.query +
                     " --out " + out + " --config " + ini,
                 "missing");
  expect_failure("match --reference " + dir_.str("empty") + " --query " + route_.query + " --out " +
                     out + " --config " + ini,
                 "empty");
  expect_failure(base(out) + " --config " + ini + " --sequence 61", "sequence.length 61");
  expect_failure(base(out) + " --config " + route_ini(dir_, "") + " --frontend bogus", "'bogus'");
  {
    ratslam::test::TempDir wide;
    const std::string path = wide.str("wide.ini");
    std::ofstream(path) << "[ratslam]\ntemplate_x_size=16\ntemplate_y_size=8\nvt_shift_match=0\n"
                           "[sequence]\nenhancement_radius=30\n";
    expect_failure(base(out) + " --config " + path, "2R+1 = 61");
    std::ofstream(path) << "[ratslam]\ntemplate_x_size=16\ntemplate_y_size=8\nvt_shift_match=0\n"
                           "[sequence]\nspeed_min=1.2\nspeed_max=0.8\n";
    expect_failure(base(out) + " --config " + path, "speed_max");
    std::ofstream(path) << "[ratslam]\ntemplate_x_size=16\ntemplate_y_size=8\nvt_shift_match=0\n"
                           "[sequence]\nspeed_min=-1\n";
    expect_failure(base(out) + " --config " + path, "speed_min");
  }
  // Query images of another shape than the references.
  const fs::path odd = dir_.path() / "odd";
  fs::create_directories(odd);
  for (int i = 0; i < 20; ++i)
    cv::imwrite((odd / ("f" + std::to_string(i) + ".png")).string(),
                cv::Mat(48, 48, CV_8UC1, cv::Scalar(i * 10)));
  expect_failure("match --reference " + route_.reference + " --query " + odd.string() + " --out " +
                     out + " --config " + ini,
                 "differ in size: 64x32");
  // --device is checked as in `run`: not with the cpu backend, and a named device must exist
  // (under --backend auto too, where it used to fall back to cpu silently).
  expect_failure(base(out) + " --config " + ini + " --device 0", "--device 0");
  expect_failure(base(out) + " --config " + ini + " --device 0", "--backend cpu");
  expect_failure("match --reference " + route_.reference + " --query " + route_.query + " --out " +
                     out + " --config " + ini + " --no-progress --device no-such-gpu",
                 "no-such-gpu");
  // A ground truth that does not name the folders.
  const std::string other_gt = dir_.str("other.csv");
  std::ofstream(other_gt) << "index,summer,winter\n0,summer/a.png,winter/a.png\n";
  expect_failure(base(out) + " --config " + ini + " --ground-truth " + other_gt, "not a column");
}

}  // namespace
