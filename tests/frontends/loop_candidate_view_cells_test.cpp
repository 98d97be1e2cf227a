// Tests of the loop-candidate view cells: which frame re-activates which view cell, worked by hand.
#include "frontends/loop_candidate_view_cells.hpp"

#include <gtest/gtest.h>

#include "common/parameter_check.hpp"

namespace ratslam::frontends {
namespace {

// Frames at 0..5 s; frame f covers (f-1, f].
std::vector<TucLoopCandidate> candidates() {
  return {
      {2.5, 2.2, 1.0, 1},   // t1 and t2 both in frame 3: nothing earlier to return to (unused)
      {3.5, 0.5, 0.9, 2},   // frame 4 -> frame 1
      {3.5, 1.5, 0.95, 3},  // frame 4 -> frame 2, more similar: this one wins
      {4.5, 0.2, 0.3, 4},   // below the threshold
      {4.8, 3.9, 0.6, 5},   // frame 5 -> frame 4, which itself re-activated frame 2's cell
      {9.0, 1.0, 1.0, 6},   // after the last frame (unused)
  };
}

TEST(LoopCandidateViewCells, ReactivatesTheViewActiveAtT2) {
  LoopCandidateViewCells cells({0, 1, 2, 3, 4, 5}, candidates(), LoopCandidateParams{0.5, 0.0});
  EXPECT_EQ(cells.matched_frames(), 2u);
  EXPECT_EQ(cells.unused_candidates(), 2u);
  const cv::Mat none;
  for (int f = 0; f < 4; ++f) {
    const ViewMatch m = cells.process(none, ChannelOrder::kBGR);
    EXPECT_EQ(m.id, f);
    EXPECT_TRUE(m.is_new);
  }
  ViewMatch m = cells.process(none, ChannelOrder::kBGR);
  EXPECT_EQ(m.id, 2);
  EXPECT_FALSE(m.is_new);
  EXPECT_NEAR(m.error, 0.05, 1e-12);
  m = cells.process(none, ChannelOrder::kBGR);
  EXPECT_EQ(m.id, 2);
  EXPECT_FALSE(m.is_new);
  EXPECT_EQ(cells.size(), 4u);
  EXPECT_THROW(cells.process(none, ChannelOrder::kBGR), std::out_of_range);
}

TEST(LoopCandidateViewCells, ThresholdDecidesWhichCandidatesAct) {
  LoopCandidateViewCells strict({0, 1, 2, 3, 4, 5}, candidates(), LoopCandidateParams{0.99, 0.0});
  EXPECT_EQ(strict.matched_frames(), 0u);  // only the two unusable perfect scores pass
  EXPECT_EQ(strict.unused_candidates(), 2u);
  LoopCandidateViewCells all({0, 1, 2, 3, 4, 5}, candidates(), LoopCandidateParams{0.0, 0.0});
  EXPECT_EQ(all.matched_frames(), 2u);  // frame 5 keeps 4.8 -> 3.9: 0.6 beats 4.5 -> 0.2 (0.3)
  EXPECT_EQ(all.match_of_frame()[5], 4);
  EXPECT_THROW(LoopCandidateViewCells({0, 1}, {}, LoopCandidateParams{1.5, 0.0}), ParameterError);
  EXPECT_THROW(LoopCandidateViewCells({0, 1}, {}, LoopCandidateParams{0.5, -1.0}), ParameterError);
  EXPECT_THROW(LoopCandidateViewCells({0, 0}, {}, LoopCandidateParams{}), std::invalid_argument);
}

TEST(LoopCandidateViewCells, AViewPeriodHoldsTheCellUntilItIsThatOld) {
  // Period 2.5 s: frame 0 makes cell 0, held at 1 s and 2 s; frame 3 (3 s) makes cell 1; frame
  // 4 re-activates frame 2's cell (0) by the 0.95 candidate; frame 5's candidate points to frame
  // 4, so cell 0 again (a match, not a hold).
  LoopCandidateViewCells cells({0, 1, 2, 3, 4, 5}, candidates(), LoopCandidateParams{0.5, 2.5});
  const cv::Mat none;
  const int expected[] = {0, 0, 0, 1, 0, 0};
  const bool is_new[] = {true, false, false, true, false, false};
  for (int f = 0; f < 6; ++f) {
    const ViewMatch m = cells.process(none, ChannelOrder::kBGR);
    EXPECT_EQ(m.id, expected[f]) << f;
    EXPECT_EQ(m.is_new, is_new[f]) << f;
  }
  EXPECT_EQ(cells.size(), 2u);
  // After a match onto an old cell the next frame does not hold that old cell.
  LoopCandidateViewCells after({0, 1, 2, 3, 4, 5, 6}, {{3.5, 0.5, 1.0, 1}},
                               LoopCandidateParams{0.5, 2.5});
  const int ids[] = {0, 0, 0, 1, 0, 2, 2};
  for (int f = 0; f < 7; ++f) EXPECT_EQ(after.process(none, ChannelOrder::kBGR).id, ids[f]) << f;
}

TEST(LoopCandidateViewCells, RecogniseMakesNothingAndStateRoundTrips) {
  const cv::Mat none;
  LoopCandidateViewCells a({0, 1, 2, 3, 4, 5}, candidates(), LoopCandidateParams{0.5, 0.0});
  for (int f = 0; f < 3; ++f) a.process(none, ChannelOrder::kBGR);
  LoopCandidateViewCells b({0, 1, 2, 3, 4, 5}, candidates(), LoopCandidateParams{0.5, 0.0});
  b.restore(a.state());
  EXPECT_EQ(b.size(), 3u);
  EXPECT_EQ(b.recognise(none, ChannelOrder::kBGR).id, -1);  // frame 3: no match, nothing made
  EXPECT_EQ(b.size(), 3u);
  EXPECT_EQ(b.recognise(none, ChannelOrder::kBGR).id, 2);  // frame 4 -> frame 2's cell
  ViewCellsState other = a.state();
  other.kind = "templates";
  EXPECT_THROW(b.restore(other), std::invalid_argument);
  EXPECT_EQ(b.size(), 0u);
}

}  // namespace
}  // namespace ratslam::frontends
