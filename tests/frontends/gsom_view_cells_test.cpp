#include "frontends/gsom_view_cells.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <vector>

namespace ratslam::frontends {
namespace {

// 4-D descriptors: one scale with 4 orientations, one block, grey.
GsomParams small_params(double threshold = 0.1) {
  GsomParams p;
  p.gist.orientations_per_scale = {4};
  p.gist.blocks = 1;
  p.novelty_threshold = threshold;
  p.rho = 2.0;
  return p;
}

std::vector<float> unit(std::vector<float> v) {
  normalise_l2(v);
  return v;
}

double sqdist(const std::vector<float>& a, const std::vector<float>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return s;
}

TEST(GsomViewCells, FirstInputBecomesTheFirstNeuron) {
  GsomViewCells g(small_params());
  const auto v = unit({1, 2, 3, 4});
  const ViewMatch m = g.process_descriptor(v);
  EXPECT_EQ(m.id, 0);
  EXPECT_TRUE(m.is_new);
  EXPECT_EQ(g.size(), 1u);
  EXPECT_EQ(g.weights(0), v);
  EXPECT_EQ(g.activation_count(0), 1u);
}

TEST(GsomViewCells, Eq5DistanceIsSquaredL2AndEq7AdaptsTheWinnerOnly) {
  GsomViewCells g(small_params(0.5));
  const auto w0 = unit({1, 0, 0, 0});
  const auto w1 = unit({0, 0, 0, 1});
  g.process_descriptor(w0);
  ASSERT_TRUE(g.process_descriptor(w1).is_new);  // distance 2 > 0.5
  const auto v = unit({1, 0.3f, 0, 0});
  const ViewMatch m = g.process_descriptor(v);
  EXPECT_EQ(m.id, 0);
  EXPECT_FALSE(m.is_new);
  EXPECT_NEAR(m.error, sqdist(v, w0), 1e-6);  // eq. (5)
  // Eq. (8): one neuron was grown next to neuron 0, so alpha = 0.1 exp(-1/2).
  const double alpha = 0.1 * std::exp(-1.0 / 2.0);
  EXPECT_NEAR(g.learning_rate(0), alpha, 1e-12);
  std::vector<float> expect(4);
  for (int j = 0; j < 4; ++j) expect[j] = static_cast<float>(w0[j] + alpha * (v[j] - w0[j]));
  expect = unit(expect);  // ||w|| = 1
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(g.weights(0)[j], expect[j], 1e-6);
  EXPECT_EQ(g.weights(1), w1);  // not the winner: unchanged
  EXPECT_EQ(g.activation_count(0), 2u);
  EXPECT_EQ(g.activation_count(1), 1u);
}

TEST(GsomViewCells, Eq8LearningRateDecaysWithNodesGrownNearby) {
  GsomViewCells g(small_params(0.01));
  g.process_descriptor(unit({1, 0, 0, 0}));
  EXPECT_DOUBLE_EQ(g.learning_rate(0), 0.1);
  g.process_descriptor(unit({1, 1, 0, 0}));  // grown next to 0
  EXPECT_EQ(g.grown_near(0), 1u);
  EXPECT_NEAR(g.learning_rate(0), 0.1 * std::exp(-0.5), 1e-12);
  EXPECT_NEAR(g.learning_rate(1), 0.1, 1e-12);
}

TEST(GsomViewCells, NovelInputGrowsNextToTheClosestNeuron) {
  GsomViewCells g(small_params(0.1));
  g.process_descriptor(unit({1, 0, 0, 0}));
  g.process_descriptor(unit({0, 0, 0, 1}));  // next to 0
  const auto far = unit({0, 1, 0, 1});       // d to 1 = 0.586 (novel), to 0 = 2
  const ViewMatch m = g.process_descriptor(far);
  EXPECT_TRUE(m.is_new);
  EXPECT_EQ(m.id, 2);
  EXPECT_EQ(g.weights(2), far);
  EXPECT_EQ(g.neighbours(2), std::vector<std::size_t>{1});
  EXPECT_EQ(g.neighbours(1), (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(g.grown_near(1), 1u);
}

TEST(GsomViewCells, EquidistantInputGrowsBetweenTheTwoNeurons) {
  GsomViewCells g(small_params(0.1));
  g.process_descriptor(unit({1, 0, 0, 0}));
  g.process_descriptor(unit({0, 1, 0, 0}));  // linked to 0
  ASSERT_EQ(g.neighbours(0), std::vector<std::size_t>{1});
  const ViewMatch m = g.process_descriptor(unit({1, 1, 0, 0}));  // equally far from both
  EXPECT_TRUE(m.is_new);
  EXPECT_EQ(m.id, 2);
  EXPECT_EQ(g.neighbours(2), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(g.neighbours(0), std::vector<std::size_t>{2});  // the 0 -- 1 edge is replaced
  EXPECT_EQ(g.neighbours(1), std::vector<std::size_t>{2});
  EXPECT_EQ(g.grown_near(0), 2u);
  EXPECT_EQ(g.grown_near(1), 1u);
}

TEST(GsomViewCells, Eq6ObjectiveIsDistancePlusMeanNeighbourDistance) {
  GsomViewCells g(small_params(0.3));
  const auto a = unit({1, 0, 0, 0});
  const auto b = unit({0, 0, 1, 0});
  g.process_descriptor(a);                      // 0
  g.process_descriptor(b);                      // 1, next to 0
  g.process_descriptor(unit({1, 0, 0, 0.9f}));  // 2 (d to 0 = 0.51: novel), next to 0
  // Eq. (6) objective = d_i + mean_{p in N_i} d_p for every neuron.
  const auto v = unit({1, 0.1f, 0.1f, 0});
  std::vector<float> d(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) d[i] = static_cast<float>(sqdist(v, g.weights(i)));
  for (std::size_t i = 0; i < g.size(); ++i) {
    double pen = 0.0;
    for (std::size_t p : g.neighbours(i)) pen += d[p];
    if (!g.neighbours(i).empty()) pen /= static_cast<double>(g.neighbours(i).size());
    EXPECT_NEAR(g.objective(i, d), d[i] + pen, 1e-9);
  }
}

TEST(GsomViewCells, Eq6WinnerIsTheMinimumOfTheObjective) {
  // Neuron 0 = e0 with the far neighbour e3 (1); p (2) grown next to 0; q (3) next to 2.
  GsomViewCells g(small_params(0.15));
  g.process_descriptor(unit({1, 0, 0, 0}));
  g.process_descriptor(unit({0, 0, 0, 1}));
  const auto p = unit({1, 0.45f, 0, 0});
  ASSERT_TRUE(g.process_descriptor(p).is_new);
  const auto q = unit({1, 0.45f, 0.6f, 0});
  ASSERT_TRUE(g.process_descriptor(q).is_new);
  // Input closest (eq. 5) to neuron 0, but neuron 0's neighbourhood {1, 2} contains the far e3.
  const auto v = unit({1, 0.2f, 0, 0});
  std::vector<float> d(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) d[i] = static_cast<float>(sqdist(v, g.weights(i)));
  ASSERT_LT(d[0], d[2]);  // plain nearest is 0
  std::size_t best = 0;
  for (std::size_t i = 1; i < g.size(); ++i)
    if (g.objective(i, d) < g.objective(best, d)) best = i;
  ASSERT_EQ(best, 2u);  // the penalty moves the winner
  const ViewMatch m = g.process_descriptor(v);
  EXPECT_EQ(m.id, 2);
  EXPECT_FALSE(m.is_new);
  EXPECT_NEAR(m.error, d[2], 1e-6);
}

TEST(GsomViewCells, ProcessesImagesWithThe512DGist) {
  GsomViewCells g;
  cv::Mat a(120, 160, CV_8UC3), b(120, 160, CV_8UC3);
  cv::randu(a, 0, 255);
  cv::randu(b, 0, 255);
  EXPECT_EQ(g.process(a, ChannelOrder::kBGR).id, 0);
  const ViewMatch again = g.process(a, ChannelOrder::kBGR);
  EXPECT_EQ(again.id, 0);
  EXPECT_FALSE(again.is_new);
  EXPECT_NEAR(again.error, 0.0, 1e-5);
  EXPECT_EQ(g.weights(0).size(), 512u);
}

TEST(GsomViewCells, ValidateRejectsBadParameters) {
  GsomParams p;
  p.rho = 0.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.novelty_threshold = -1.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.initial_learning_rate = 2.0;
  EXPECT_THROW(GsomViewCells{p}, std::invalid_argument);
}

}  // namespace
}  // namespace ratslam::frontends
