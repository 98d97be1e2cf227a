#include "eval/eval_frontend.hpp"

#include <gtest/gtest.h>

#include "eval/tiny_traversals.hpp"
#include "registry/frontend_registry.hpp"
#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"

namespace ratslam::eval {
namespace {

// Replaying stored templates at threshold t must decide exactly what fresh view cells with
// vt_match_threshold = t decide on the images.
TEST(RawFrontEnd, ReplayEqualsViewCellsAtEachThreshold) {
  test::TempDir dir;
  const auto data = test::make_tiny_traversals(dir.path(), 8);
  const SystemConfig config = test::tiny_config();
  auto fe = make_eval_frontend("raw", config);
  EXPECT_EQ(fe->name(), "raw");
  EXPECT_DOUBLE_EQ(fe->configured_threshold(), 0.1);
  std::vector<cv::Mat> images;
  for (const std::string& folder : {data.lap_a, data.lap_b})
    for (int i = 0; i < 8; ++i)
      images.push_back(
          cv::imread(folder + "/img" + std::to_string(i) + ".png", cv::IMREAD_ANYCOLOR));
  for (const cv::Mat& im : images) fe->add_frame(im);
  for (double t : {0.0, 0.05, 0.2, 0.35, 1.0}) {
    const std::vector<ViewMatch> replay = fe->replay(t);
    auto cells = fe->make_view_cells(config, t);
    ASSERT_EQ(replay.size(), images.size());
    for (std::size_t i = 0; i < images.size(); ++i) {
      const ViewMatch m = cells->process(images[i], ChannelOrder::kBGR);
      EXPECT_EQ(m.id, replay[i].id) << "threshold " << t << " frame " << i;
      EXPECT_EQ(m.is_new, replay[i].is_new) << "threshold " << t << " frame " << i;
    }
  }
  // The tiny data's two laps: at 0.05 every lap_b frame matches its lap_a template.
  const auto at = fe->replay(0.05);
  for (int i = 0; i < 8; ++i) {
    EXPECT_TRUE(at[static_cast<std::size_t>(i)].is_new);
    EXPECT_FALSE(at[static_cast<std::size_t>(8 + i)].is_new);
    EXPECT_EQ(at[static_cast<std::size_t>(8 + i)].id, i);
  }
}

TEST(MakeEvalFrontend, UnknownNameListsTheValidOnes) {
  EXPECT_ERROR_MENTIONING(std::invalid_argument, make_eval_frontend("bogus", SystemConfig{}),
                          {"'bogus'", "raw", "hsi", "ft"});
}

}  // namespace
}  // namespace ratslam::eval
