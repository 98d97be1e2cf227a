// Tests of the experience-level loop-closure score on a hand-made run of two traversals.
#include "eval/experience_loop_closures.hpp"

#include <gtest/gtest.h>

namespace ratslam::eval {
namespace {

FrameResult frame(int experience, ExperienceActionType action) {
  FrameResult r;
  r.experience_id = experience;
  r.action.type = action;
  return r;
}

TEST(ExperienceLoopClosures, LinksOntoEarlierExperiencesAreJudgedByTheirMakingFrame) {
  // Two traversals of places 0, 1, 2 (exact places, tolerance 0).
  const LoopGroundTruth truth =
      LoopGroundTruth::traversals({0, 0, 0, 1, 1, 1}, {0, 1, 2, 0, 1, 2}, 0);
  using A = ExperienceActionType;
  const std::vector<FrameResult> run = {
      frame(0, A::kCreateNode), frame(1, A::kCreateNode), frame(2, A::kCreateNode),
      frame(0, A::kCreateEdge),  // frame 3 -> experience 0 (made at frame 0, place 0): true
      frame(0, A::kNone),        // staying on it: no decision
      frame(1, A::kCreateEdge),  // frame 5 (place 2) -> experience 1 (place 1): false
  };
  const MatchCounts c = score_experience_loop_closures(run, truth);
  EXPECT_EQ(c.true_matches, 1u);
  EXPECT_EQ(c.false_matches, 1u);
  EXPECT_EQ(c.positives, 3u);
  EXPECT_EQ(c.view_cells, 3u);
  EXPECT_DOUBLE_EQ(c.precision(), 0.5);
  EXPECT_DOUBLE_EQ(c.recall(), 1.0 / 3.0);
  // A link within the same traversal is no loop closure by the traversal rule.
  const std::vector<FrameResult> same = {frame(0, A::kCreateNode), frame(1, A::kCreateNode),
                                         frame(0, A::kCreateEdge), frame(3, A::kCreateNode),
                                         frame(4, A::kCreateNode), frame(5, A::kCreateNode)};
  const MatchCounts none = score_experience_loop_closures(same, truth);
  EXPECT_EQ(none.true_matches + none.false_matches, 0u);
  EXPECT_DOUBLE_EQ(none.precision(), 1.0);
  EXPECT_THROW(score_experience_loop_closures({frame(0, A::kCreateNode)}, truth),
               std::invalid_argument);
}

}  // namespace
}  // namespace ratslam::eval
