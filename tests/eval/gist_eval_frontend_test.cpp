#include "eval/gist_eval_frontend.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <vector>

#include "eval/eval_frontend.hpp"
#include "registry/frontend_registry.hpp"

namespace ratslam::frontends {
namespace {

std::vector<cv::Mat> frames() {
  std::vector<cv::Mat> out;
  cv::RNG rng(7);
  for (int i = 0; i < 3; ++i) {
    cv::Mat m(48, 64, CV_8UC3);
    rng.fill(m, cv::RNG::UNIFORM, 0, 255);
    out.push_back(m);
  }
  out.push_back(out[0].clone());  // a revisit of frame 0
  return out;
}

TEST(GistEvalFrontEnd, ReplayMakesTheGsomDecisionsAtTheNoveltyThreshold) {
  const auto fe = eval::make_eval_frontend("gist", SystemConfig{});
  EXPECT_EQ(fe->name(), "gist");
  EXPECT_DOUBLE_EQ(fe->configured_threshold(), GsomParams{}.novelty_threshold);
  for (const cv::Mat& f : frames()) fe->add_frame(f);
  const double t = 0.05;
  const std::vector<ViewMatch> replay = fe->replay(t);
  ASSERT_EQ(replay.size(), 4u);
  auto cells = fe->make_view_cells(SystemConfig{}, t);
  for (std::size_t i = 0; i < replay.size(); ++i) {
    const ViewMatch m = cells->process(frames()[i], ChannelOrder::kBGR);
    EXPECT_EQ(m.id, replay[i].id) << i;
    EXPECT_EQ(m.is_new, replay[i].is_new) << i;
  }
  EXPECT_EQ(replay[3].id, 0);  // the revisit is recognised
  EXPECT_FALSE(replay[3].is_new);
  // A threshold above every distance: everything maps onto the first neuron.
  for (const ViewMatch& m : fe->replay(4.0)) EXPECT_EQ(m.id, 0);
}

}  // namespace
}  // namespace ratslam::frontends
