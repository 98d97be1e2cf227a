#include "slam/experience_action_selector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace ratslam {
namespace {

using Type = ExperienceActionType;

// Defaults: 21 x 21 x 36 cells, threshold 2 cells.
PoseCellPose pose(double x, double y, double th) { return PoseCellPose{x, y, th}; }

void expect_action(const ExperienceAction& a, Type type, int src, int dest) {
  EXPECT_EQ(a.type, type);
  EXPECT_EQ(a.src_id, src);
  EXPECT_EQ(a.dest_id, dest);
}

TEST(ExperienceActionSelector, NoViewDoesNothing) {
  ExperienceActionSelector s{PoseCellParams{}};
  const auto a = s.select(pose(10, 10, 18), -1, 0.0);
  EXPECT_EQ(a.type, Type::kNone);
  EXPECT_EQ(s.size(), 0u);
  EXPECT_EQ(s.current_experience(), -1);
}

TEST(ExperienceActionSelector, ScriptedRouteCreatesRevisitsAndBranches) {
  ExperienceActionSelector s{PoseCellParams{}};
  expect_action(s.select(pose(10, 10, 18), 0, 0.0), Type::kCreateNode, -1, 0);
  // Same view, still within 2 cells of experience 0: nothing.
  expect_action(s.select(pose(10, 10, 18), 0, 0.0), Type::kNone, 0, -1);
  expect_action(s.select(pose(11, 10, 18), 0, 0.0), Type::kNone, 0, -1);
  // Same view, 3 cells away and no other experience of it: a new node.
  expect_action(s.select(pose(13, 10, 18), 0, 0.0), Type::kCreateNode, 0, 1);
  // A view with no experience: a new node.
  expect_action(s.select(pose(13.5, 10, 18), 1, 0.0), Type::kCreateNode, 1, 2);
  // Back to view 0 near experience 0 (0.5 cells; experience 1 is 2.5 away): loop closure.
  expect_action(s.select(pose(10.5, 10, 18), 0, 0.0), Type::kCreateEdge, 2, 0);
  EXPECT_EQ(s.current_experience(), 0);
  expect_action(s.select(pose(10.5, 10, 18), 0, 0.0), Type::kNone, 0, -1);
  // View 0 far from both of its experiences (5 and sqrt(9 + 25) cells): a new node.
  expect_action(s.select(pose(10, 15, 18), 0, 0.0), Type::kCreateNode, 0, 3);
  EXPECT_EQ(s.size(), 4u);
  EXPECT_EQ(s.current_experience(), 3);
}

TEST(ExperienceActionSelector, ViewChangeToAFarExperienceCreatesANode) {
  ExperienceActionSelector s{PoseCellParams{}};
  s.select(pose(10, 10, 18), 0, 0.0);                                                // exp 0
  s.select(pose(10, 10, 18), 1, 0.0);                                                // exp 1
  expect_action(s.select(pose(10, 13, 18), 0, 0.0), Type::kCreateNode, 1, 2);        // 3 away
  expect_action(s.select(pose(10, 13, 18), 1, 0.0), Type::kCreateNode, 2, 3);        // 3 away
  expect_action(s.select(pose(10.2, 10.2, 18.2), 1, 0.0), Type::kCreateEdge, 3, 1);  // d~0.35
}

TEST(ExperienceActionSelector, ThresholdIsStrictOnBothSides) {
  ExperienceActionSelector s{PoseCellParams{}};
  s.select(pose(10, 10, 18), 0, 0.0);
  // Exactly 2 cells on the same view is not beyond the threshold: nothing.
  expect_action(s.select(pose(12, 10, 18), 0, 0.0), Type::kNone, 0, -1);
  s.select(pose(12, 10, 18), 1, 0.0);  // exp 1
  // Exactly 2 cells from experience 0 after a view change is not within it: a new node.
  expect_action(s.select(pose(12, 10, 18), 0, 0.0), Type::kCreateNode, 1, 2);
}

TEST(ExperienceActionSelector, DistancesWrapAroundTheTorus) {
  ExperienceActionSelector s{PoseCellParams{}};
  s.select(pose(0.5, 20.5, 0.5), 0, 0.0);
  // 1 cell in each axis across the edges: sqrt(3) < 2, so nothing.
  expect_action(s.select(pose(20.5, 0.5, 35.5), 0, 0.0), Type::kNone, 0, -1);
  s.select(pose(5, 5, 5), 1, 0.0);  // exp 1
  expect_action(s.select(pose(20.5, 0.5, 35.5), 0, 0.0), Type::kCreateEdge, 1, 0);
}

TEST(ExperienceActionSelector, ViewHeadingOffsetCorrectsThetaAndSetsRelativeRad) {
  ExperienceActionSelector s{PoseCellParams{}};
  s.select(pose(10, 10, 18), 0, 0.0);  // exp 0 stored at th 18
  s.select(pose(10, 10, 18), 1, 0.0);  // exp 1
  // The view is seen rotated by 5 cells: 23 - 5 = 18 matches experience 0.
  const auto a = s.select(pose(10, 10, 23), 0, 5.0);
  expect_action(a, Type::kCreateEdge, 1, 0);
  EXPECT_NEAR(a.relative_rad, 5.0 * 2.0 * M_PI / 36.0, 1e-12);
  // Without the offset the same pose is 5 cells away.
  ExperienceActionSelector t{PoseCellParams{}};
  t.select(pose(10, 10, 18), 0, 0.0);
  t.select(pose(10, 10, 18), 1, 0.0);
  expect_action(t.select(pose(10, 10, 23), 0, 0.0), Type::kCreateNode, 1, 2);
  // The corrected heading wraps: 1 - 3 = -2 -> 34.
  ExperienceActionSelector w{PoseCellParams{}};
  w.select(pose(10, 10, 34), 0, 0.0);
  w.select(pose(10, 10, 34), 1, 0.0);
  expect_action(w.select(pose(10, 10, 1), 0, 3.0), Type::kCreateEdge, 1, 0);
}

TEST(ExperienceActionSelector, NodesStoreTheUncorrectedPose) {
  ExperienceActionSelector s{PoseCellParams{}};
  s.select(pose(10, 10, 18), 0, 0.0);
  // A new view seen with an offset of 4 cells: its node stores th 22 as given.
  expect_action(s.select(pose(10, 10, 22), 1, 4.0), Type::kCreateNode, 0, 1);
  s.select(pose(10, 10, 22), 2, 0.0);  // exp 2
  // Returning to view 1 with no offset at th 22 matches experience 1 exactly.
  expect_action(s.select(pose(10, 10, 22), 1, 0.0), Type::kCreateEdge, 2, 1);
}

TEST(ExperienceActionSelector, RejectsNonFiniteInput) {
  ExperienceActionSelector s{PoseCellParams{}};
  EXPECT_THROW(s.select(pose(NAN, 0, 0), 0, 0.0), std::invalid_argument);
  EXPECT_THROW(s.select(pose(0, 0, 0), 0, INFINITY), std::invalid_argument);
  PoseCellParams bad;
  bad.exp_delta_pc_threshold = -1.0;
  EXPECT_THROW(ExperienceActionSelector{bad}, std::invalid_argument);
}

TEST(ExperienceActionSelector, DetachedARecognisedViewSwitchesWithoutALink) {
  ExperienceActionSelector s{PoseCellParams{}};
  s.select(pose(10, 10, 18), 0, 0.0);  // exp 0
  s.select(pose(14, 10, 18), 1, 0.0);  // exp 1
  s.detach();                          // a new session
  EXPECT_EQ(s.current_experience(), -1);
  // View 0 near experience 0 (1 cell): a switch, with nothing to link from.
  expect_action(s.select(pose(11, 10, 18), 0, 0.0), Type::kSetNode, -1, 0);
  EXPECT_EQ(s.current_experience(), 0);
  s.detach();
  // The same view 3 cells from its experience: a new node (no link from anywhere).
  expect_action(s.select(pose(13, 10, 18), 0, 0.0), Type::kCreateNode, -1, 2);
  // Then as usual: view 1 near experience 1 is a loop closure from experience 2.
  expect_action(s.select(pose(14, 10.5, 18), 1, 0.0), Type::kCreateEdge, 2, 1);
}

// exp_anchor: a sequence match names the experience; the pose-cell distance is not asked.
TEST(ExperienceActionSelector, AnchorLinksToTheNamedExperienceWhereverThePacketIs) {
  ExperienceActionSelector s{PoseCellParams{}};
  expect_action(s.select(pose(10, 10, 18), 0, 0.0), Type::kCreateNode, -1, 0);
  expect_action(s.select(pose(15, 10, 18), 1, 0.0), Type::kCreateNode, 0, 1);
  expect_action(s.select(pose(3, 3, 5), 0, 0.0), Type::kCreateNode, 1, 2);  // view 0 again, far
  // The packet is 7+ cells from experience 0, yet the anchor puts the robot there.
  expect_action(s.select(pose(3, 3, 5), 0, 0.0, {}, 0), Type::kCreateEdge, 2, 0);
  // Already there: nothing, even with the packet far away.
  expect_action(s.select(pose(18, 18, 30), 0, 0.0, {}, 0), Type::kNone, 0, -1);
  // The anchor names the place whatever the view: view 1 seen, experience 2 (of view 0) named.
  expect_action(s.select(pose(3, 15, 5), 1, 0.0, {}, 2), Type::kCreateEdge, 0, 2);
  // Without one, view 1's own rule (the packet far from experience 1): a new experience.
  expect_action(s.select(pose(3, 15, 5), 1, 0.0), Type::kCreateNode, 2, 3);
}

TEST(ExperienceActionSelector, AnchorRefusedByTheGateFallsBackToThePoseCellRule) {
  ExperienceActionSelector s{PoseCellParams{}};
  expect_action(s.select(pose(10, 10, 18), 0, 0.0), Type::kCreateNode, -1, 0);
  expect_action(s.select(pose(15, 10, 18), 1, 0.0), Type::kCreateNode, 0, 1);
  const LoopLinkGate refuse_all = [](int) { return false; };
  // Refused, and the packet is far from experience 0: a new experience of view 0.
  expect_action(s.select(pose(15, 15, 18), 0, 0.0, refuse_all, 0), Type::kCreateNode, 1, 2);
  // Detached, there is no link to gate: the anchor only switches.
  s.detach();
  expect_action(s.select(pose(1, 1, 1), 1, 0.0, refuse_all, 1), Type::kSetNode, -1, 1);
}

}  // namespace
// exp_localise = mapping: what select() would do from a given experience and view, without
// learning: staying is `current`, a switch its destination, a new node -1. Checked against
// select() itself on copies restored to that experience and view, over a scripted map and a
// grid of packets, views and starting points (the distance too).
TEST(ExperienceActionSelector, LocalisingByTheMappingRuleIsSelectWithoutLearning) {
  ExperienceActionSelector s{PoseCellParams{}};
  // Experiences of views 0..2 at a few places (some views at two places).
  const double xs[] = {5, 9, 12, 5.5, 15, 9.5};
  const int views[] = {0, 1, 2, 1, 0, 2};
  for (int k = 0; k < 6; ++k) s.select(pose(xs[k], 10, 18), views[k], 0.0);
  ASSERT_EQ(s.size(), 6u);
  const ExperienceSelectorState base = s.state();
  int stays = 0, switches = 0, nones = 0;
  for (double x = 4.0; x <= 16.0; x += 0.75)
    for (int view = 0; view < 3; ++view)
      for (int current = -1; current < 6; ++current)
        for (int previous = -1; previous < 3; ++previous) {
          ExperienceActionSelector copy{PoseCellParams{}};
          copy.restore({base.experiences, current, previous});
          const PoseCellPose p = pose(x, 10.5, 18);
          double d = 0.0;
          const int got = s.localise_by_mapping_rule(p, view, 0.0, current, previous, &d);
          const ExperienceAction a = copy.select(p, view, 0.0);
          const int want = a.type == Type::kNone         ? current
                           : a.type == Type::kCreateNode ? -1
                                                         : a.dest_id;
          ASSERT_EQ(got, want) << "x " << x << " view " << view << " from " << current
                               << " after view " << previous;
          if (got >= 0)
            EXPECT_DOUBLE_EQ(d, s.distance_to(p, got, 0.0));
          else
            EXPECT_TRUE(std::isinf(d));
          stays += a.type == Type::kNone;
          switches += a.type == Type::kCreateEdge || a.type == Type::kSetNode;
          nones += a.type == Type::kCreateNode;
        }
  EXPECT_GT(stays, 0);  // every branch was reached
  EXPECT_GT(switches, 0);
  EXPECT_GT(nones, 0);
  // An unrecognised view is no place (mapping would make a new template and experience).
  EXPECT_EQ(s.localise_by_mapping_rule(pose(5, 10, 18), -1, 0.0, 0, 0, nullptr), -1);
  // Nothing was learned.
  EXPECT_EQ(s.size(), 6u);
}

}  // namespace ratslam
