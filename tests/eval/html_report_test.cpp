#include "eval/html_report.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "eval/tiny_traversals.hpp"
#include "pipeline/evaluation.hpp"
#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"

namespace ratslam::eval {
namespace {

namespace fs = std::filesystem;

std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto p = text.find(needle); p != std::string::npos; p = text.find(needle, p + 1)) ++n;
  return n;
}

std::string evaluate_tiny(const test::TempDir& dir) {
  const auto data = test::make_tiny_traversals(dir.path() / "data", 8);
  EvalOptions o;
  o.image_folders = {data.lap_a, data.lap_b};
  o.ground_truth = data.ground_truth;
  o.tolerance = 0;
  SystemConfig coarse = test::tiny_config();
  coarse.view.template_x_size = 8;
  o.configs = {{"tiny", test::tiny_config()}, {"coarse", coarse}};
  o.thresholds = {0.0, 0.05, 0.5, 1.0};
  o.out_dir = dir.str("eval");
  run_evaluation(o);
  return o.out_dir;
}

TEST(HtmlReport, HasEveryPlotAndTheTable) {
  test::TempDir dir;
  const std::string eval_dir = evaluate_tiny(dir);
  const std::string html = render_report_html(eval_dir);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  // PR curves, Recall@N, 2 template plots, 2 map-placement plots, 2 maps
  EXPECT_EQ(count(html, "<svg"), 1u + 1u + 2u + 2u + 2u);
  EXPECT_EQ(count(html, "class=\"map-placement\""), 2u);
  // Every frame of lap b has a true place: one point each, coloured by its placement.
  EXPECT_EQ(count(html, "class=\"mp-localised\"") + count(html, "class=\"mp-wrong\"") +
                count(html, "class=\"mp-new\""),
            2u * 8u);
  EXPECT_EQ(count(html, "class=\"pr-curves\""), 1u);
  EXPECT_EQ(count(html, "class=\"pr-curve\""), 2u);
  EXPECT_EQ(count(html, "class=\"recall-at-n\""), 1u);
  EXPECT_EQ(count(html, "class=\"recall-curve\""), 2u);
  EXPECT_NE(html.find("<table id=\"recall_at_n\">"), std::string::npos);
  EXPECT_NE(html.find("<th>R@20</th>"), std::string::npos);
  EXPECT_EQ(count(html, "class=\"template-plot\""), 2u);
  EXPECT_EQ(count(html, "class=\"experience-map\""), 2u);
  EXPECT_EQ(count(html, "class=\"tp-true\""), 2u * 8u);  // best threshold: all 8 closures true
  EXPECT_EQ(count(html, "class=\"tp-false\""), 0u);
  EXPECT_NE(html.find("<table id=\"summary\">"), std::string::npos);
  EXPECT_NE(html.find("raw_coarse"), std::string::npos);
  EXPECT_EQ(html.find("http://") == std::string::npos ? 0 : count(html, "http://"),
            count(html, "http://www.w3.org/2000/svg"));  // no external resources
  EXPECT_EQ(html.find("<script"), std::string::npos);
}

TEST(HtmlReport, RunFolderSuppliesOneMap) {
  test::TempDir dir;
  const std::string eval_dir = evaluate_tiny(dir);
  const std::string html = render_report_html(eval_dir, eval_dir + "/runs/raw_tiny");
  EXPECT_EQ(count(html, "class=\"experience-map\""), 1u);
}

TEST(HtmlReport, MissingOrMalformedSummaryIsNamed) {
  test::TempDir dir;
  EXPECT_ERROR_MENTIONING(std::runtime_error, render_report_html(dir.str()), "summary.json");
  std::ofstream(dir.str("summary.json")) << "{\"configs\": 3}";
  EXPECT_ERROR_MENTIONING(std::runtime_error, render_report_html(dir.str()), "configs");
  std::ofstream(dir.str("summary.json")) << "{not json";
  EXPECT_ERROR_MENTIONING(std::runtime_error, render_report_html(dir.str()), "malformed");
}

TEST(SvgPlots, EmptyInputsStillDraw) {
  EXPECT_NE(pr_curves_svg({}, {}).find("</svg>"), std::string::npos);
  EXPECT_NE(template_plot_svg({}).find("</svg>"), std::string::npos);
  EXPECT_NE(experience_map_svg({}).find("0 experiences"), std::string::npos);
  EXPECT_NE(recall_at_n_svg({}).find("</svg>"), std::string::npos);
}

TEST(SvgPlots, RecallAtNPointsLieWhereTheirValuesSay) {
  // Default axes: x over [0, 20] and y over [0, 1] map onto [60, 620] x [370, 30].
  const std::string svg = recall_at_n_svg({{"a", {{1, 0.5}, {20, 1.0}}}});
  EXPECT_NE(svg.find("points=\"88,200 620,30 \""), std::string::npos) << svg;
  EXPECT_NE(svg.find("R@20 1.000"), std::string::npos);
}

// Opens the page in headless Chromium (Debian's `chromium`) and checks the rendered DOM holds
// the plots. Skipped where Chromium is not installed.
TEST(HtmlReport, RendersInHeadlessChromium) {
  const char* chromium = "/usr/bin/chromium";
  if (!fs::exists(chromium)) GTEST_SKIP() << chromium << " not installed";
  test::TempDir dir;
  const std::string eval_dir = evaluate_tiny(dir);
  const std::string page = dir.str("report.html");
  write_report(eval_dir, "", page);
  const std::string dom = dir.str("dom.html");
  const std::string flags =
      " --headless --no-sandbox --disable-gpu --disable-background-networking "
      "--disable-component-update --disable-sync --no-first-run --user-data-dir=" +
      dir.str("profile");
  const std::string cmd =
      std::string(chromium) + flags + " --dump-dom file://" + page + " > " + dom + " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::string shot = dir.str("shot.png");
  const std::string shot_cmd = std::string(chromium) + flags + " --window-size=1200,3000" +
                               " --screenshot=" + shot + " file://" + page + " >/dev/null 2>&1";
  ASSERT_EQ(std::system(shot_cmd.c_str()), 0) << shot_cmd;
  std::ifstream in(dom);
  std::stringstream text;
  text << in.rdbuf();
  const std::string rendered = text.str();
  EXPECT_EQ(count(rendered, "<svg"), 8u);
  EXPECT_NE(rendered.find("pr-curve"), std::string::npos);
  EXPECT_NE(rendered.find("map-placement"), std::string::npos);
  EXPECT_NE(rendered.find("template-plot"), std::string::npos);
  EXPECT_NE(rendered.find("experience-map"), std::string::npos);
  EXPECT_GT(fs::file_size(shot), 10000u);
}

}  // namespace

// A run with ground truth: trajectory.csv's truth moved back into the map frame by the inverse
// of summary.json's alignment (a turn of 90 degrees then (1, 2)), drawn and its ATE tabled.
TEST(HtmlReport, RunWithGroundTruthDrawsItInTheMapFrame) {
  test::TempDir dir;
  std::ofstream(dir.str("experience_map.json"))
      << R"({"experiences":[{"id":0,"x":0,"y":0},{"id":1,"x":1,"y":0}],"links":[]})";
  std::ofstream(dir.str("summary.json"))
      << R"({"ate_rmse_m":0.25,"ate_rmse_online_m":0.5,"ate_rmse_dead_reckoning_m":2,)"
      << R"("ate_points":1,"ate_alignment":{"rotation_rad":1.5707963267948966,"tx_m":1,"ty_m":2}})";
  // Map point (3, 0) turned 90 degrees is (0, 3), moved: (1, 5).
  std::ofstream(dir.str("trajectory.csv")) << "time,gt_x,gt_y,map_x,map_y,error_m\n0,1,5,1,5,0\n";
  const ReportMap map = read_report_run(dir.str());
  ASSERT_EQ(map.ground_truth.size(), 1u);
  EXPECT_NEAR(map.ground_truth[0].first, 3.0, 1e-9);
  EXPECT_NEAR(map.ground_truth[0].second, 0.0, 1e-9);
  EXPECT_NE(experience_map_svg(map).find("ground-truth"), std::string::npos);
  const std::string table = trajectory_accuracy_html(dir.str());
  EXPECT_NE(table.find("0.250"), std::string::npos) << table;
  EXPECT_NE(table.find("2.000"), std::string::npos) << table;
  std::remove(dir.str("trajectory.csv").c_str());
  EXPECT_TRUE(read_report_run(dir.str()).ground_truth.empty());
  EXPECT_EQ(experience_map_svg(read_report_run(dir.str())).find("ground-truth"), std::string::npos);
}

}  // namespace ratslam::eval
