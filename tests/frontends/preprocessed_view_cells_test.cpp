#include "frontends/preprocessed_view_cells.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "eval/eval_frontend.hpp"
#include "registry/frontend_registry.hpp"

namespace ratslam::frontends {
namespace {

ViewTemplateParams small_params() {
  ViewTemplateParams p;
  p.image_crop_x_min = 0;
  p.image_crop_x_max = -1;
  p.image_crop_y_min = 0;
  p.image_crop_y_max = -1;
  p.template_x_size = 16;
  p.template_y_size = 8;
  p.vt_shift_match = 2;
  p.vt_step_match = 1;
  p.vt_match_threshold = 0.05;
  return p;
}

cv::Mat scene(int seed) {
  cv::Mat coarse(8, 16, CV_8UC3);  // one value per template cell: scenes differ in the template
  cv::RNG rng(static_cast<uint64_t>(seed));
  rng.fill(coarse, cv::RNG::UNIFORM, 0, 256);
  cv::Mat img;
  cv::resize(coarse, img, cv::Size(96, 64), 0, 0, cv::INTER_NEAREST);
  return img;
}

TEST(PreprocessedViewCells, AppliesThePreprocessorThenMatches) {
  int calls = 0;
  Preprocessor count = [&calls](const cv::Mat& bgr) {
    ++calls;
    return bgr;
  };
  PreprocessedViewCells cells(count, small_params());
  const ViewMatch a = cells.process(scene(1), ChannelOrder::kBGR);
  const ViewMatch b = cells.process(scene(2), ChannelOrder::kBGR);
  const ViewMatch c = cells.process(scene(1), ChannelOrder::kRGB);  // same sum of channels
  EXPECT_EQ(calls, 3);
  EXPECT_TRUE(a.is_new);
  EXPECT_TRUE(b.is_new);
  EXPECT_FALSE(c.is_new);
  EXPECT_EQ(c.id, a.id);
  EXPECT_EQ(cells.size(), 2u);
}

// The candidates reach the template scan after the preprocessor: a listed template is found, an
// unlisted one is not (the frame is then new).
TEST(PreprocessedViewCells, MatchesAmongTheCandidatesOnly) {
  int calls = 0;
  Preprocessor count = [&calls](const cv::Mat& bgr) {
    ++calls;
    return bgr;
  };
  PreprocessedViewCells cells(count, small_params());
  EXPECT_TRUE(cells.restricts_to_candidates());
  cells.process(scene(1), ChannelOrder::kBGR);  // template 0
  cells.process(scene(2), ChannelOrder::kBGR);  // template 1
  const ViewMatch listed = cells.process_among(scene(2), ChannelOrder::kBGR, {0, 1});
  EXPECT_FALSE(listed.is_new);
  EXPECT_EQ(listed.id, 1);
  const ViewMatch unlisted = cells.process_among(scene(2), ChannelOrder::kBGR, {0});
  EXPECT_TRUE(unlisted.is_new);
  EXPECT_EQ(unlisted.id, 2);
  EXPECT_EQ(calls, 4);
}

TEST(PreprocessedEvalFrontEnd, ReplayMatchesAFullRunForHsiAndFt) {
  for (const std::string name : {"hsi", "ft"}) {
    SystemConfig config;
    config.view = small_params();
    auto fe = eval::make_eval_frontend(name, config);
    EXPECT_EQ(fe->name(), name);
    std::vector<cv::Mat> frames = {scene(1), scene(2), scene(1), scene(3), scene(2)};
    for (const auto& f : frames) fe->add_frame(f);
    const auto replayed = fe->replay(0.05);
    auto cells = fe->make_view_cells(config, 0.05);
    ASSERT_EQ(replayed.size(), frames.size());
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const ViewMatch m = cells->process(frames[k], ChannelOrder::kBGR);
      EXPECT_EQ(m.id, replayed[k].id) << name << " frame " << k;
      EXPECT_EQ(m.is_new, replayed[k].is_new) << name << " frame " << k;
    }
  }
}

}  // namespace
}  // namespace ratslam::frontends
