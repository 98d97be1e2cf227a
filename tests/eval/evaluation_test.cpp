#include "pipeline/evaluation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "config/ini_config.hpp"
#include "eval/perturbation.hpp"
#include "eval/threshold_sweep.hpp"
#include "eval/tiny_traversals.hpp"
#include "support/expect_error.hpp"
#include "support/shared_data.hpp"
#include "support/temp_dir.hpp"

namespace ratslam::eval {
namespace {

namespace fs = std::filesystem;

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

void expect_schema(const nlohmann::json& summary, std::size_t curve_points) {
  ASSERT_TRUE(summary.contains("configs"));
  for (const auto& c : summary["configs"]) {
    for (const char* key : {"name", "best_f1", "precision_at_best_f1", "recall_at_best_f1",
                            "recall_at_100_precision", "auc", "view_cells", "curve"})
      EXPECT_TRUE(c.contains(key)) << key;
    ASSERT_EQ(c["curve"].size(), curve_points);
    for (const auto& p : c["curve"])
      for (const char* key : {"threshold", "precision", "recall", "f1"})
        EXPECT_TRUE(p.contains(key)) << key;
  }
}

// Known answer: 12 places, lap_b repeats lap_a with small noise. Thresholds 0.0 (nothing
// matches), 0.05 (every lap_b frame matches its own place) and 1.0 (everything matches
// template 0: only lap_b's place 0 is right).
TEST(RunEvaluation, TinyTraversalsKnownAnswer) {
  test::TempDir dir;
  const auto data = test::make_tiny_traversals(dir.path() / "data", 12);
  EvalOptions o;
  o.image_folders = {data.lap_a, data.lap_b};
  o.ground_truth = data.ground_truth;
  o.tolerance = 0;
  o.configs = {{"tiny", test::tiny_config()}};
  o.thresholds = {0.0, 0.05, 1.0};
  o.out_dir = dir.str("out");
  const EvalResult r = run_evaluation(o);
  EXPECT_EQ(r.frames, 24u);
  EXPECT_EQ(r.positives, 12u);
  ASSERT_EQ(r.configs.size(), 1u);
  const EvalConfigResult& c = r.configs[0];
  EXPECT_EQ(c.name, "raw_tiny");
  ASSERT_EQ(c.curve.size(), 3u);
  EXPECT_EQ(c.curve[0].counts.true_matches + c.curve[0].counts.false_matches, 0u);
  EXPECT_DOUBLE_EQ(c.curve[1].precision, 1.0);
  EXPECT_DOUBLE_EQ(c.curve[1].recall, 1.0);
  EXPECT_EQ(c.curve[1].counts.view_cells, 12u);
  EXPECT_EQ(c.curve[2].counts.true_matches, 1u);
  EXPECT_EQ(c.curve[2].counts.false_matches, 11u);
  EXPECT_EQ(c.curve[2].counts.view_cells, 1u);
  EXPECT_DOUBLE_EQ(c.summary.best_f1, 1.0);
  EXPECT_DOUBLE_EQ(c.summary.threshold_at_best_f1, 0.05);
  EXPECT_DOUBLE_EQ(c.summary.recall_at_100_precision, 1.0);
  // Trapezoid over (recall 1/12, precision 1/12) and (1, 1), flat back to recall 0: no
  // interpolation, so the low point at threshold 1.0 pulls the area down to 145/288.
  EXPECT_DOUBLE_EQ(c.summary.auc, 145.0 / 288.0);
  EXPECT_EQ(c.summary.view_cells, 12u);
  EXPECT_TRUE(c.run_error.empty()) << c.run_error;

  const fs::path out = o.out_dir;
  const auto summary = read_json(out / "summary.json");
  expect_schema(summary, 3);
  EXPECT_EQ(summary["configs"][0]["name"], "raw_tiny");
  EXPECT_DOUBLE_EQ(summary["configs"][0]["best_f1"].get<double>(), 1.0);
  EXPECT_TRUE(fs::exists(out / "pr_raw_tiny.csv"));
  EXPECT_TRUE(fs::exists(out / "frames_raw_tiny.csv"));
  EXPECT_TRUE(fs::exists(out / "runs" / "raw_tiny" / "experience_map.json"));
  // The full run's experience-level loop closures sit beside the view-cell figures.
  ASSERT_TRUE(c.experience_loops.has_value());
  EXPECT_EQ(c.experience_loops->positives, c.curve[1].counts.positives);
  // Every scored link is a loop-closing action of the run (frames.csv action 2).
  std::ifstream run_frames(out / "runs" / "raw_tiny" / "frames.csv");
  std::string row;
  std::size_t edges = 0;
  while (std::getline(run_frames, row))
    edges += row.size() > 2 && row.substr(row.size() - 2) == ",2" ? 1 : 0;
  EXPECT_LE(c.experience_loops->true_matches + c.experience_loops->false_matches, edges);
  EXPECT_TRUE(summary["configs"][0].contains("experience_precision"));
  EXPECT_TRUE(summary["configs"][0].contains("experience_recall"));
  EXPECT_EQ(summary["configs"][0]["experience_loop_closures"]["true"],
            c.experience_loops->true_matches);
  std::ifstream pr(out / "pr_raw_tiny.csv");
  std::string header;
  std::getline(pr, header);
  EXPECT_EQ(header,
            "threshold,precision,recall,f1,true_matches,false_matches,positives,view_cells");
  // Every lap_b frame's nearest lap_a frame is its own place: Recall@N is 1 at every N.
  ASSERT_EQ(c.recall_at_n.size(), 4u);
  for (const RecallAtN& n : c.recall_at_n) {
    EXPECT_EQ(n.hits, 12u) << "N " << n.n;
    EXPECT_EQ(n.queries, 12u);
  }
  EXPECT_EQ(summary["configs"][0]["recall_at_n"][1]["n"], 5);
  EXPECT_DOUBLE_EQ(summary["configs"][0]["recall_at_n"][0]["recall"].get<double>(), 1.0);
  std::ifstream recall(out / "recall_at_n_raw_tiny.csv");
  std::getline(recall, header);
  EXPECT_EQ(header, "n,recall,hits,queries");
  std::getline(recall, header);
  EXPECT_EQ(header, "1,1,12,12");
}

// The same ground truth as a per-query list CSV (VPR-Bench's form, lap_a the references, lap_b
// the queries) gives the correspondence table's figures; a list that leaves queries out scores
// only the listed ones.
TEST(RunEvaluation, PerQueryListCsvGivesTheTablesFigures) {
  test::TempDir dir;
  const auto data = test::make_tiny_traversals(dir.path() / "data", 8);
  std::ofstream list(dir.path() / "list.csv");
  list << "query_index,query_file,ref_indices\n";
  for (int p = 0; p < 8; ++p) list << p << ",img" << p << ".png," << p << "\n";
  list.close();
  EvalOptions o;
  o.image_folders = {data.lap_a, data.lap_b};
  o.tolerance = 0;
  o.configs = {{"tiny", test::tiny_config()}};
  o.thresholds = {0.0, 0.05, 1.0};
  o.full_runs = false;
  o.recall_at = {1, 2};
  o.ground_truth = data.ground_truth;
  o.out_dir = dir.str("table");
  const EvalResult table = run_evaluation(o);
  o.ground_truth = dir.str("list.csv");
  o.out_dir = dir.str("list");
  const EvalResult listed = run_evaluation(o);
  EXPECT_EQ(listed.ground_truth_kind, "reference_lists");
  EXPECT_EQ(listed.positives, table.positives);
  const EvalConfigResult &a = listed.configs[0], &b = table.configs[0];
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (std::size_t i = 0; i < a.curve.size(); ++i) {
    EXPECT_EQ(a.curve[i].counts.true_matches, b.curve[i].counts.true_matches) << i;
    EXPECT_EQ(a.curve[i].counts.false_matches, b.curve[i].counts.false_matches) << i;
  }
  EXPECT_DOUBLE_EQ(a.summary.auc, b.summary.auc);
  ASSERT_EQ(a.recall_at_n.size(), 2u);
  EXPECT_EQ(a.recall_at_n[0].hits, b.recall_at_n[0].hits);
  EXPECT_EQ(a.recall_at_n[0].queries, 8u);
}

TEST(RunEvaluation, SeveralFrontEndConfigsSideBySideWithPerturbation) {
  test::TempDir dir;
  const auto data = test::make_tiny_traversals(dir.path() / "data", 6);
  EvalOptions o;
  o.image_folders = {data.lap_a, data.lap_b};
  o.ground_truth = data.ground_truth;
  SystemConfig coarse = test::tiny_config();
  coarse.view.template_x_size = 8;
  coarse.view.template_y_size = 4;
  o.configs = {{"fine", test::tiny_config()}, {"coarse", coarse}, {"fine", test::tiny_config()}};
  o.thresholds = parse_thresholds("0.02:0.2:4");
  o.perturb = "noise:sigma=0.02,seed=1";
  o.perturb_from_segment = 1;
  o.full_runs = false;
  o.out_dir = dir.str("out");
  const EvalResult r = run_evaluation(o);
  ASSERT_EQ(r.configs.size(), 3u);
  EXPECT_EQ(r.configs[0].name, "raw_fine");
  EXPECT_EQ(r.configs[1].name, "raw_coarse");
  EXPECT_EQ(r.configs[2].name, "raw_fine_2");  // names stay unique
  EXPECT_EQ(r.perturbation, "noise:sigma=0.02,seed=1");
  // The noise's measured effect against the same frames unperturbed: half of the frames (lap_b)
  // get zero-mean Gaussian noise of sigma = 0.02 * 255 = 5.1 levels, so the mean stays and the
  // cosine drops by about half of sigma^2 / (2 E[x^2]) (the second-order term of the angle). The
  // variance would grow by half of sigma^2, but these block textures have many values near 0
  // and 255, where clipping pulls the noisy pixels back in (measured: 2.5 lower, not 13 higher),
  // so only its bound is checked: the change is less than sigma^2.
  EvalOptions plain_options = o;
  plain_options.perturb.clear();
  plain_options.out_dir = dir.str("plain");
  const ImageQualitySummary plain = run_evaluation(plain_options).image_quality;
  const ImageQualitySummary& noisy = r.image_quality;
  EXPECT_EQ(plain.cosine_to_original, 1.0);
  const double sigma2 = 0.02 * 255 * 0.02 * 255;
  EXPECT_NEAR(noisy.mean, plain.mean, 0.5);
  EXPECT_LT(std::abs(noisy.variance - plain.variance), sigma2);
  const double second_moment = plain.variance + plain.mean * plain.mean;
  const double drop = 0.5 * sigma2 / (2.0 * second_moment);
  EXPECT_GT(1.0 - noisy.cosine_to_original, 0.5 * drop);
  EXPECT_LT(1.0 - noisy.cosine_to_original, 2.0 * drop);
  // Noise spreads the histogram of the block textures: more bits.
  EXPECT_GT(noisy.entropy, plain.entropy + 0.2);
  // The same perturbation gives the same numbers again.
  o.out_dir = dir.str("again");
  const EvalResult again = run_evaluation(o);
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_EQ(again.configs[0].curve[i].counts.true_matches,
              r.configs[0].curve[i].counts.true_matches);
  expect_schema(read_json(dir.path() / "out" / "summary.json"), 4);
}

TEST(RunEvaluation, BadInputsAreNamed) {
  test::TempDir dir;
  const auto data = test::make_tiny_traversals(dir.path() / "data", 3);
  EvalOptions o;
  o.image_folders = {data.lap_a, data.lap_b};
  o.ground_truth = data.ground_truth;
  o.configs = {{"tiny", test::tiny_config()}};
  o.out_dir = dir.str("out");
  o.frontends = {"nope"};
  EXPECT_ERROR_MENTIONING(std::invalid_argument, run_evaluation(o), "'nope'");
  o.frontends = {"raw"};
  o.perturb = "fog";
  EXPECT_ERROR_MENTIONING(PerturbationError, run_evaluation(o), "fog");
  o.perturb = "";
  o.ground_truth = dir.str("missing.csv");
  EXPECT_ERROR_MENTIONING(GroundTruthError, run_evaluation(o), "missing.csv");
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "summary.json"));
}

// Real data: Gardens Point day_left -> day_right with the gardens_point preset, a short sweep.
TEST(RunEvaluation, GardensPointSummaryHasTheSchema) {
  const fs::path data = fs::path(RATSLAM_SHARED_DATA_DIR) / "gardens_point_walking";
  RATSLAM_SHARED_DATA_OR_SKIP(data / "ground_truth.csv");
  test::TempDir dir;
  EvalOptions o;
  o.image_folders = {(data / "day_left").string(), (data / "day_right").string()};
  o.ground_truth = (data / "ground_truth.csv").string();
  o.configs = {{"gardens_point", preset_config("gardens_point")}};
  o.thresholds = parse_thresholds("0.06:0.14:5");
  o.full_runs = false;
  o.out_dir = dir.str("out");
  const EvalResult r = run_evaluation(o);
  EXPECT_EQ(r.frames, 400u);
  EXPECT_EQ(r.positives, 200u);
  const auto summary = read_json(fs::path(o.out_dir) / "summary.json");
  expect_schema(summary, 5);
  const auto& c = summary["configs"][0];
  std::cout << "gardens_point day_left->day_right: best F1 " << c["best_f1"] << ", AUC " << c["auc"]
            << "\n";
  // 0.42 with these 5 thresholds, 0.49 with the 60-point sweep of docs/results.md; a loose
  // floor guards against regressions.
  EXPECT_GT(c["best_f1"].get<double>(), 0.3);
}

}  // namespace
}  // namespace ratslam::eval
