// Eq. 1-3 of Deng et al. 2023 on hand-made label sets, expectations computed by hand.
#include "frontends/semantic_descriptor.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace ratslam::frontends {
namespace {

using detection::Detection;

Detection box(const char* label, double x, double y) { return {label, x, y, 10, 10, 1.0}; }

const cv::Size kImage(100, 80);  // centre (50, 40)

TEST(SemanticDescriptor, QuadrantsSplitAtTheImageCentre) {
  EXPECT_EQ(quadrant_of(10, 10, kImage), kLeftUpper);
  EXPECT_EQ(quadrant_of(10, 70, kImage), kLeftDown);
  EXPECT_EQ(quadrant_of(90, 10, kImage), kRightUpper);
  EXPECT_EQ(quadrant_of(90, 70, kImage), kRightDown);
  EXPECT_EQ(quadrant_of(50, 40, kImage), kRightDown);  // on both axes: right, down
  EXPECT_EQ(quadrant_of(49.9, 39.9, kImage), kLeftUpper);
}

TEST(SemanticDescriptor, CountsLabelsPerQuadrant) {
  LabelVocabulary vocab;
  const SemanticDescriptor u = make_semantic_descriptor(
      {box("person", 10, 10), box("person", 20, 30), box("car", 90, 70), box("person", 90, 10)},
      kImage, vocab);
  ASSERT_EQ(vocab.names(), (std::vector<std::string>{"person", "car"}));
  ASSERT_EQ(u.counts.size(), 2u);
  EXPECT_EQ(u.counts[0], (std::array<int, 4>{2, 0, 1, 0}));  // lu, ld, ru, rd
  EXPECT_EQ(u.counts[1], (std::array<int, 4>{0, 0, 0, 1}));
  EXPECT_EQ(u.total(), 4);
}

TEST(SemanticDescriptor, Eq2WeightsFallWithFrequencyAndRareLabelsWeighZero) {
  // c = {6, 3, 1}, sum 10.
  const std::vector<double> w = label_weights({6, 3, 1}, 2);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_DOUBLE_EQ(w[0], 0.4);
  EXPECT_DOUBLE_EQ(w[1], 0.7);
  EXPECT_DOUBLE_EQ(w[2], 0.0);  // rare: 1 < 2
  EXPECT_DOUBLE_EQ(label_weights({6, 3, 1}, 4)[1], 0.0);
  EXPECT_DOUBLE_EQ(label_weights({6, 3, 1}, 1)[2], 0.9);
  EXPECT_DOUBLE_EQ(label_weights({0, 5}, 0)[0], 0.0);  // never seen
  // A single label type weighs 1 - c/c = 0: eq. 2 needs two types to say anything.
  EXPECT_DOUBLE_EQ(label_weights({7}, 1)[0], 0.0);
  EXPECT_THROW(label_weights({-1}, 0), std::invalid_argument);
}

TEST(SemanticDescriptor, Eq1QuadrantDissimilarityByHand) {
  SemanticDescriptor a, b;
  // types: person, car, tree
  a.counts = {{2, 0, 0, 0}, {1, 0, 0, 1}};
  b.counts = {{1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}};
  const std::vector<double> w{0.4, 0.7, 0.0};
  // lu: (0.4*|2-1| + 0.7*|1-1|) / (0.4*3 + 0.7*2) = 0.4 / 2.6; tree weighs 0
  EXPECT_NEAR(quadrant_dissimilarity(a, b, kLeftUpper, w), 0.4 / 2.6, 1e-12);
  EXPECT_DOUBLE_EQ(quadrant_dissimilarity(a, b, kLeftDown, w), 0.0);   // both empty
  EXPECT_DOUBLE_EQ(quadrant_dissimilarity(a, b, kRightDown, w), 1.0);  // car only in a
  // Eq. 3: the sum of the four.
  EXPECT_NEAR(semantic_dissimilarity(a, b, w), 0.4 / 2.6 + 1.0, 1e-12);
  EXPECT_NEAR(semantic_dissimilarity(b, a, w), semantic_dissimilarity(a, b, w), 1e-15);
  EXPECT_DOUBLE_EQ(semantic_dissimilarity(a, a, w), 0.0);
}

TEST(SemanticDescriptor, Eq3IsFourForDisjointLabelsInEveryQuadrant) {
  SemanticDescriptor a, b;
  a.counts = {{1, 1, 1, 1}, {0, 0, 0, 0}};
  b.counts = {{0, 0, 0, 0}, {3, 1, 2, 5}};
  EXPECT_DOUBLE_EQ(semantic_dissimilarity(a, b, {0.5, 0.5}), 4.0);
  // Only rare labels present: nothing weighs, nothing tells the images apart.
  EXPECT_DOUBLE_EQ(semantic_dissimilarity(a, b, {0.0, 0.0}), 0.0);
}

}  // namespace
}  // namespace ratslam::frontends
