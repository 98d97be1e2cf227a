// `ratslam eval --frontend semantic`'s front end on short drawn sequences whose decisions can be
// worked out by hand: two frames A (bright left half) and B (bright top half), far apart in SAD;
// boxes from a detections file, so that identical pixels with different labels are told apart.
#include "eval/semantic_eval_frontend.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"

namespace ratslam::eval {
namespace {

using frontends::SemanticParams;

SystemConfig small_config() {
  SystemConfig c;
  c.view.template_x_size = 16;
  c.view.template_y_size = 12;
  c.view.vt_shift_match = 2;
  c.view.vt_step_match = 1;
  return c;  // vt_match_threshold 0.03
}

cv::Mat frame_a() {  // bright left half
  cv::Mat m(48, 64, CV_8UC3, cv::Scalar::all(50));
  m.colRange(0, 32).setTo(cv::Scalar::all(200));
  return m;
}

cv::Mat frame_b() {  // bright top half
  cv::Mat m(48, 64, CV_8UC3, cv::Scalar::all(50));
  m.rowRange(0, 24).setTo(cv::Scalar::all(200));
  return m;
}

SemanticParams no_recent_exclusion() {
  SemanticParams p;
  p.recent_templates_excluded = 0;
  p.min_label_count = 1;
  return p;
}

detection::DetectorOptions no_detector() {
  detection::DetectorOptions o;
  o.kind = "none";
  return o;
}

void expect_decisions(const std::vector<ViewMatch>& got, const std::vector<int>& ids,
                      const std::vector<bool>& is_new) {
  ASSERT_EQ(got.size(), ids.size());
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].id, ids[k]) << "frame " << k;
    EXPECT_EQ(got[k].is_new, is_new[k]) << "frame " << k;
  }
}

TEST(SemanticEvalFrontEnd, WithoutLabelsReplayMakesTheSadDecisions) {
  const SystemConfig config = small_config();
  const auto fe = make_semantic_eval_frontend(config, no_detector(), no_recent_exclusion());
  EXPECT_EQ(fe->name(), "semantic_nolabels");
  EXPECT_EQ(fe->configured_threshold(), 0.03);
  const std::vector<cv::Mat> frames = {frame_a(), frame_b(), frame_a(), frame_b()};
  for (const cv::Mat& f : frames) fe->add_frame(f);

  // A, B new; the repeats are recognised exactly (identical pixels, no labels: error 0).
  const std::vector<ViewMatch> replay = fe->replay(0.03);
  expect_decisions(replay, {0, 1, 0, 1}, {true, true, false, false});
  EXPECT_EQ(replay[2].error, 0.0);
  EXPECT_EQ(replay[3].error, 0.0);
  // A threshold above every SAD error: everything is the first template.
  expect_decisions(fe->replay(1.0), {0, 0, 0, 0}, {true, false, false, false});
  // A skipped frame never reaches the view cells: B is then first seen at frame 3.
  const std::vector<bool> skip = {false, true, false, false};
  const std::vector<ViewMatch> skipped = fe->replay(0.03, &skip);
  expect_decisions(skipped, {0, -1, 0, 1}, {true, false, false, true});

  // The run's view cells decide as the replay does.
  const auto cells = fe->make_view_cells(config, 0.03);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const ViewMatch m = cells->process(frames[k], ChannelOrder::kBGR);
    EXPECT_EQ(m.id, replay[k].id) << k;
    EXPECT_EQ(m.is_new, replay[k].is_new) << k;
  }
}

TEST(SemanticEvalFrontEnd, ReplayExcludesTheMostRecentTemplates) {
  SemanticParams params = no_recent_exclusion();
  params.recent_templates_excluded = 1;
  const auto fe = make_semantic_eval_frontend(small_config(), no_detector(), params);
  for (const cv::Mat& f : {frame_a(), frame_b(), frame_a(), frame_b()}) fe->add_frame(f);
  // Frame 2 (A) may match template 0; frame 3 (B) may not match template 1, the most recent
  // one, and is too far from template 0: a new template 2.
  expect_decisions(fe->replay(0.03), {0, 1, 0, 2}, {true, true, false, true});
}

TEST(SemanticEvalFrontEnd, LabelsInOtherQuadrantsMakeIdenticalPixelsANewPlace) {
  test::TempDir dir("ratslam_semantic_eval");
  const std::string boxes = dir.str("boxes.csv");
  // 64x48 frames: x < 32 is left, y < 24 upper. Frames 0 and 1: a person upper left, a car upper
  // right. Frame 2: the person lower left.
  std::ofstream(boxes) << "frame,label,x,y,width,height\n"
                          "0,person,10,10,4,4\n0,car,50,10,4,4\n"
                          "1,person,10,10,4,4\n1,car,50,10,4,4\n"
                          "2,person,10,40,4,4\n2,car,50,10,4,4\n";
  detection::DetectorOptions from_file;
  from_file.kind = "file";
  from_file.detections_file = boxes;
  const auto fe = make_semantic_eval_frontend(small_config(), from_file, no_recent_exclusion());
  EXPECT_EQ(fe->name(), "semantic");
  for (int k = 0; k < 3; ++k) fe->add_frame(frame_a());
  // Frame 1: same pixels, same labels in the same quadrants: template 0, error 0. Frame 2: with
  // both labels weighted 1 - 3/6 = 0.5, eq. 1 gives 1 in the upper-left quadrant (person only
  // in template 0) and 1 in the lower-left one (person only in frame 2), 0 on the right:
  // Vt_s = 2 > coarse_threshold 1, so template 0 is excluded and frame 2 is a new template.
  const std::vector<ViewMatch> replay = fe->replay(0.03);
  expect_decisions(replay, {0, 0, 1}, {true, false, true});
  EXPECT_EQ(replay[1].error, 0.0);
  // Without the labels the three identical frames are one place.
  const auto blind =
      make_semantic_eval_frontend(small_config(), no_detector(), no_recent_exclusion());
  for (int k = 0; k < 3; ++k) blind->add_frame(frame_a());
  expect_decisions(blind->replay(0.03), {0, 0, 0}, {true, false, false});
}

TEST(SemanticEvalFrontEnd, AcceptsGreyFramesAndRefusesBadParameters) {
  const auto fe = make_semantic_eval_frontend(small_config(), no_detector(), no_recent_exclusion());
  cv::Mat grey(48, 64, CV_8UC1, cv::Scalar(50));
  grey.colRange(0, 32).setTo(200);
  fe->add_frame(grey);
  fe->add_frame(frame_a());  // the same picture in colour
  expect_decisions(fe->replay(0.03), {0, 0}, {true, false});
  SemanticParams bad;
  bad.alpha = -1.0;
  EXPECT_ERROR_MENTIONING(std::invalid_argument,
                          make_semantic_eval_frontend(small_config(), no_detector(), bad),
                          "semantic_alpha");
}

}  // namespace
}  // namespace ratslam::eval
