#include "eval/loop_closure_metrics.hpp"

#include <gtest/gtest.h>

namespace ratslam::eval {
namespace {

ViewMatch made(int id) {
  ViewMatch m;
  m.id = id;
  m.is_new = true;
  return m;
}
ViewMatch matched(int id) {
  ViewMatch m;
  m.id = id;
  return m;
}

// Two traversals of places 0..3. Frames 0-3 make templates 0-3; frame 4 (place 0) matches
// template 0 (true); frame 5 (place 1) matches template 2 (place 2: false at tolerance 0, true at
// tolerance 1); frame 6 makes template 4; frame 7 matches template 4 (same traversal: no loop).
const std::vector<ViewMatch> kDecisions = {made(0),    made(1),    made(2), made(3),
                                           matched(0), matched(2), made(4), matched(4)};

TEST(ScoreMatches, HandMadeTraversalsAtToleranceZero) {
  const auto truth =
      LoopGroundTruth::traversals({0, 0, 0, 0, 1, 1, 1, 1}, {0, 1, 2, 3, 0, 1, 2, 3}, 0);
  std::vector<FrameScore> frames;
  const MatchCounts c = score_matches(kDecisions, truth, &frames);
  EXPECT_EQ(c.true_matches, 1u);
  EXPECT_EQ(c.false_matches, 1u);
  EXPECT_EQ(c.positives, 4u);
  EXPECT_EQ(c.view_cells, 5u);
  EXPECT_DOUBLE_EQ(c.precision(), 0.5);
  EXPECT_DOUBLE_EQ(c.recall(), 0.25);
  EXPECT_DOUBLE_EQ(c.f1(), 1.0 / 3.0);  // 2 * 0.5 * 0.25 / 0.75
  EXPECT_EQ(frames[4].outcome, FrameOutcome::kTrueLoop);
  EXPECT_EQ(frames[5].outcome, FrameOutcome::kFalseLoop);
  EXPECT_EQ(frames[5].reference, 2);
  EXPECT_EQ(frames[6].outcome, FrameOutcome::kNewTemplate);
  EXPECT_EQ(frames[7].outcome, FrameOutcome::kNotLoop);
  EXPECT_EQ(frames[7].reference, 6);
}

TEST(ScoreMatches, HandMadeTraversalsAtToleranceOne) {
  const auto truth =
      LoopGroundTruth::traversals({0, 0, 0, 0, 1, 1, 1, 1}, {0, 1, 2, 3, 0, 1, 2, 3}, 1);
  const MatchCounts c = score_matches(kDecisions, truth);
  EXPECT_EQ(c.true_matches, 2u);
  EXPECT_EQ(c.false_matches, 0u);
  EXPECT_DOUBLE_EQ(c.precision(), 1.0);
  EXPECT_DOUBLE_EQ(c.recall(), 0.5);
  EXPECT_DOUBLE_EQ(c.f1(), 2.0 / 3.0);
}

TEST(ScoreMatches, HandMadeSequenceWithMinimumGap) {
  // 10 frames; true pairs (8,1) and (9,2); min gap 3. Frame 8 -> template of frame 1 (true),
  // frame 9 -> template of frame 7 (gap 2: not counted), frame 6 -> template of frame 0 (false).
  const auto truth = LoopGroundTruth::sequence(10, {{8, 1}, {9, 2}}, 3, 0);
  std::vector<ViewMatch> d = {made(0), made(1),    made(2), made(3),    made(4),
                              made(5), matched(0), made(6), matched(1), matched(6)};
  const MatchCounts c = score_matches(d, truth);
  EXPECT_EQ(c.true_matches, 1u);
  EXPECT_EQ(c.false_matches, 1u);
  EXPECT_EQ(c.positives, 2u);
  EXPECT_DOUBLE_EQ(c.precision(), 0.5);
  EXPECT_DOUBLE_EQ(c.recall(), 0.5);
  EXPECT_DOUBLE_EQ(c.f1(), 0.5);
}

TEST(ScoreMatches, NoLoopClosureMeansPrecisionOneRecallZero) {
  const auto truth = LoopGroundTruth::traversals({0, 1}, {0, 0}, 0);
  const MatchCounts c = score_matches({made(0), made(1)}, truth);
  EXPECT_DOUBLE_EQ(c.precision(), 1.0);
  EXPECT_DOUBLE_EQ(c.recall(), 0.0);
  EXPECT_DOUBLE_EQ(c.f1(), 0.0);
}

TEST(ScoreMatches, RejectsInconsistentDecisions) {
  const auto truth = LoopGroundTruth::traversals({0, 1}, {0, 0}, 0);
  EXPECT_THROW(score_matches({made(0)}, truth), std::invalid_argument);
  EXPECT_THROW(score_matches({made(0), matched(3)}, truth), std::invalid_argument);
  EXPECT_THROW(score_matches({made(1), made(0)}, truth), std::invalid_argument);
}

PrPoint point(double t, std::size_t tp, std::size_t fp, std::size_t positives) {
  MatchCounts c;
  c.true_matches = tp;
  c.false_matches = fp;
  c.positives = positives;
  c.view_cells = 100 - static_cast<std::size_t>(t * 100);
  return make_pr_point(t, c);
}

TEST(PrAuc, KnownCurve) {
  // (recall 0.5, precision 1) and (recall 1, precision 0.5): flat 0.5 * 1 + trapezoid 0.5 * 0.75.
  EXPECT_DOUBLE_EQ(pr_auc({point(0.1, 2, 0, 4), point(0.2, 4, 4, 4)}), 0.875);
  // A point without loop closures does not take part; equal recall keeps the best precision.
  EXPECT_DOUBLE_EQ(
      pr_auc({point(0.0, 0, 0, 4), point(0.1, 2, 0, 4), point(0.15, 2, 2, 4), point(0.2, 4, 4, 4)}),
      0.875);
  EXPECT_DOUBLE_EQ(pr_auc({point(0.0, 0, 0, 4)}), 0.0);
  EXPECT_DOUBLE_EQ(pr_auc({point(0.1, 4, 0, 4)}), 1.0);  // perfect
}

TEST(SummariseCurve, BestF1AndRecallAtFullPrecision) {
  const std::vector<PrPoint> curve = {point(0.05, 0, 0, 10), point(0.1, 3, 0, 10),
                                      point(0.2, 6, 2, 10), point(0.3, 7, 13, 10)};
  const PrSummary s = summarise_curve(curve);
  // F1: 0, 2*1*0.3/1.3 = 0.4615, 2*0.75*0.6/1.35 = 0.6667, 2*0.35*0.7/1.05 = 0.4667
  EXPECT_EQ(s.best_index, 2u);
  EXPECT_NEAR(s.best_f1, 2.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.precision_at_best_f1, 0.75);
  EXPECT_DOUBLE_EQ(s.recall_at_best_f1, 0.6);
  EXPECT_DOUBLE_EQ(s.threshold_at_best_f1, 0.2);
  EXPECT_EQ(s.view_cells, 80u);
  EXPECT_DOUBLE_EQ(s.recall_at_100_precision, 0.3);
  // 0.3*1 + (0.6-0.3)*(1+0.75)/2 + (0.7-0.6)*(0.75+0.35)/2
  EXPECT_NEAR(s.auc, 0.3 + 0.2625 + 0.055, 1e-12);
  EXPECT_DOUBLE_EQ(summarise_curve({}).best_f1, 0.0);
}

}  // namespace
}  // namespace ratslam::eval
