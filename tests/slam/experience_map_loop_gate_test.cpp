// The experience map's loop-link gate (exp_loop_gate_m, exp_loop_gate_fraction; the heading
// part exp_loop_gate_rad, exp_loop_gate_rad_per_m) and the selector's use of it. Hand-made route:
// 10 experiences 1 m apart going east from the origin, a half turn on the spot, then 9.5 m back
// west, so the robot ends 0.5 m from experience 0.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "common/parameter_check.hpp"
#include "config/ini_config.hpp"
#include "slam/experience_action_selector.hpp"
#include "slam/experience_map.hpp"
#include "support/expect_error.hpp"

namespace ratslam {
namespace {

constexpr double kPi = 3.14159265358979323846;

ExperienceMapParams gated(double gate_m, double fraction) {
  ExperienceMapParams p;
  p.exp_initial_em_deg = 0.0;
  p.exp_loops = 0;
  p.exp_loop_gate_m = gate_m;
  p.exp_loop_gate_fraction = fraction;
  return p;
}

// Experience i at (i, 0) for i = 0..10, links of 1 m each; then the robot turns round and
// drives 9.5 m west without making an experience: it is at (0.5, 0), still at experience 10.
ExperienceMap out_and_back(const ExperienceMapParams& p) {
  ExperienceMap map(p);
  map.apply({ExperienceActionType::kCreateNode, -1, 0, 0.0}, 0);
  for (int i = 1; i <= 10; ++i) {
    map.on_odometry(1.0, 0.0, 1.0);
    map.apply({ExperienceActionType::kCreateNode, i - 1, i, 0.0}, i);
  }
  map.on_odometry(0.0, kPi, 1.0);
  for (int i = 0; i < 19; ++i) map.on_odometry(1.0, 0.0, 0.5);
  return map;
}

TEST(ExperienceMapLoopGate, TravelledSinceSumsTheLinksAfterAnExperienceAndTheDeadReckoning) {
  const ExperienceMap map = out_and_back(gated(0.0, 0.1));
  ASSERT_EQ(map.experiences().size(), 11u);
  EXPECT_NEAR(map.robot_x(), 0.5, 1e-9);
  // 10 links of 1 m, then 9.5 m of dead reckoning since experience 10.
  EXPECT_NEAR(map.travelled_since(0), 19.5, 1e-9);
  EXPECT_NEAR(map.travelled_since(4), 15.5, 1e-9);
  EXPECT_NEAR(map.travelled_since(10), 9.5, 1e-9);
  EXPECT_THROW(map.travelled_since(11), std::out_of_range);
}

TEST(ExperienceMapLoopGate, KeepsATrueLinkAndRejectsAFarFalseOne) {
  // Bound 1 m + 10 % of the distance travelled since the experience.
  const ExperienceMap map = out_and_back(gated(1.0, 0.1));
  // Experience 0: 0.5 m away, bound 1 + 1.95 m: true, kept.
  EXPECT_TRUE(map.loop_link_consistent(0));
  // Experience 10: 9.5 m away (the place the robot would alias with on a 9.5 m torus), bound
  // 1 + 0.95 m: rejected.
  EXPECT_FALSE(map.loop_link_consistent(10));
  // Experience 3: 2.5 m away, bound 1 + 1.65 = 2.65 m: kept; experience 4: 3.5 m against 2.55 m.
  EXPECT_TRUE(map.loop_link_consistent(3));
  EXPECT_FALSE(map.loop_link_consistent(4));
  EXPECT_THROW(map.loop_link_consistent(11), std::out_of_range);
}

TEST(ExperienceMapLoopGate, BoundGrowsWithTheDistanceTravelled) {
  // Experience 4 is 3.5 m away after 15.5 m: 1 + 0.15 * 15.5 = 3.325 m rejects it,
  // 1 + 0.17 * 15.5 = 3.635 m keeps it.
  EXPECT_FALSE(out_and_back(gated(1.0, 0.15)).loop_link_consistent(4));
  EXPECT_TRUE(out_and_back(gated(1.0, 0.17)).loop_link_consistent(4));
  // Without growth only the fixed part counts: 0.5 m passes a 1 m gate, 2.5 m does not.
  EXPECT_TRUE(out_and_back(gated(1.0, 0.0)).loop_link_consistent(0));
  EXPECT_FALSE(out_and_back(gated(1.0, 0.0)).loop_link_consistent(3));
}

TEST(ExperienceMapLoopGate, OffAcceptsEveryLink) {
  const ExperienceMap map = out_and_back(gated(0.0, 0.0));
  for (int id = 0; id <= 10; ++id) EXPECT_TRUE(map.loop_link_consistent(id)) << id;
}

TEST(ExperienceMapLoopGate, AfterALoopLinkTheRobotIsAtTheLinkedExperience) {
  ExperienceMap map = out_and_back(gated(0.1, 0.1));
  map.apply({ExperienceActionType::kCreateEdge, 10, 0, 0.0}, 0);
  EXPECT_EQ(map.current_id(), 0);
  // The loop link's 9.5 m counts as travelled: 9 links of 1 m + 9.5 m since experience 1.
  EXPECT_NEAR(map.travelled_since(1), 18.5, 1e-9);
  EXPECT_NEAR(map.travelled_since(10), 9.5, 1e-9);
  // From experience 0 itself: experience 1 is 1 m away against 0.1 + 1.85 m, kept; experience
  // 10 is 10 m away against 0.1 + 0.95 m, rejected.
  EXPECT_TRUE(map.loop_link_consistent(1));
  EXPECT_FALSE(map.loop_link_consistent(10));
}

TEST(ExperienceMapLoopGate, RestoreRebuildsTheDistancesFromTheLinks) {
  ExperienceMap map = out_and_back(gated(1.0, 0.1));
  map.apply({ExperienceActionType::kCreateEdge, 10, 0, 0.0}, 0);
  map.on_odometry(0.3, 0.0, 1.0);
  ExperienceMap restored(gated(1.0, 0.1));
  restored.restore(map.state());
  for (int id = 0; id <= 10; ++id) {
    EXPECT_DOUBLE_EQ(restored.travelled_since(id), map.travelled_since(id)) << id;
    EXPECT_EQ(restored.loop_link_consistent(id), map.loop_link_consistent(id)) << id;
  }
}

// A new session (detach) makes experiences without a creating link; restored, their distances
// must still be those of the live map (the restore reads them from the link order).
TEST(ExperienceMapLoopGate, RestoreKeepsTheDistancesOfExperiencesMadeDetached) {
  ExperienceMap map = out_and_back(gated(1.0, 0.1));
  map.detach();
  map.on_odometry(2.0, 0.0, 1.0);
  map.apply({ExperienceActionType::kCreateNode, -1, 11, 0.0}, 11);  // unlinked: id 11
  map.on_odometry(1.0, 0.0, 1.0);
  map.apply({ExperienceActionType::kCreateNode, 11, 12, 0.0}, 12);  // linked from 11
  map.detach();
  map.apply({ExperienceActionType::kCreateNode, -1, 13, 0.0}, 13);  // unlinked, made last
  map.on_odometry(0.7, 0.0, 1.0);
  ASSERT_EQ(map.experiences().size(), 14u);
  ExperienceMap restored(gated(1.0, 0.1));
  restored.restore(map.state());
  for (int id = 0; id <= 13; ++id)
    EXPECT_DOUBLE_EQ(restored.travelled_since(id), map.travelled_since(id)) << id;
}

ExperienceMapParams heading_gated(double gate_rad, double per_m) {
  ExperienceMapParams p = gated(0.0, 0.1);
  p.exp_loop_gate_rad = gate_rad;
  p.exp_loop_gate_rad_per_m = per_m;
  return p;
}

// On the way back the robot faces west (pi), every experience east (0): a link to experience 0,
// 0.5 m away, would join two poses half a turn apart. The bound 1 rad + per_m * 19.5 m.
TEST(ExperienceMapLoopGate, TheHeadingGateRejectsAPlaceSeenFromTheOtherDirection) {
  EXPECT_TRUE(out_and_back(gated(1.0, 0.1)).loop_link_consistent(0));  // position alone: kept
  EXPECT_FALSE(out_and_back(heading_gated(1.0, 0.0)).loop_link_consistent(0));
  // pi against 1 + 0.1 * 19.5 = 2.95 rad: rejected; against 1 + 0.11 * 19.5 = 3.145: kept.
  EXPECT_FALSE(out_and_back(heading_gated(1.0, 0.1)).loop_link_consistent(0));
  EXPECT_TRUE(out_and_back(heading_gated(1.0, 0.11)).loop_link_consistent(0));
  // Both parts on: each must pass (0.5 m passes 1 m, pi fails 1 rad).
  ExperienceMapParams both = heading_gated(1.0, 0.0);
  both.exp_loop_gate_m = 1.0;
  EXPECT_FALSE(out_and_back(both).loop_link_consistent(0));
}

TEST(ExperienceMapLoopGate, TheHeadingGateKeepsAPlaceSeenFacingTheSameWay) {
  ExperienceMap map(heading_gated(1.0, 0.0));
  map.apply({ExperienceActionType::kCreateNode, -1, 0, 0.0}, 0);
  for (int i = 1; i <= 3; ++i) {
    map.on_odometry(1.0, 0.0, 1.0);
    map.apply({ExperienceActionType::kCreateNode, i - 1, i, 0.0}, i);
  }
  EXPECT_TRUE(map.loop_link_consistent(1));  // heading 0 against 0
  map.on_odometry(0.0, 0.9, 1.0);            // 0.9 rad: within 1
  EXPECT_TRUE(map.loop_link_consistent(1));
  map.on_odometry(0.0, 0.2, 1.0);  // 1.1 rad: beyond
  EXPECT_FALSE(map.loop_link_consistent(1));
  map.on_odometry(0.0, -2.2, 1.0);  // -1.1 rad: beyond, the other way
  EXPECT_FALSE(map.loop_link_consistent(1));
  map.on_odometry(0.0, 2.0 * kPi + 1.1, 1.0);  // a full turn more and back to 0: kept
  EXPECT_TRUE(map.loop_link_consistent(1));
}

TEST(ExperienceMapLoopGate, BadValuesAreErrorsNamingTheKey) {
  EXPECT_ERROR_MENTIONING(ParameterError, gated(-1.0, 0.1).validate(), "exp_loop_gate_m");
  EXPECT_ERROR_MENTIONING(ParameterError,
                          gated(std::numeric_limits<double>::quiet_NaN(), 0.1).validate(),
                          "exp_loop_gate_m");
  EXPECT_ERROR_MENTIONING(ParameterError, gated(1e-6, 0.1).validate(), "exp_loop_gate_m");
  EXPECT_ERROR_MENTIONING(ParameterError, gated(2.0, -0.1).validate(), "exp_loop_gate_fraction");
  EXPECT_ERROR_MENTIONING(ParameterError, ExperienceMap{gated(2.0, -0.1)},
                          "exp_loop_gate_fraction");
  EXPECT_NO_THROW(gated(0.0, 0.1).validate());
  EXPECT_NO_THROW(gated(5.0, 0.0).validate());
  EXPECT_ERROR_MENTIONING(ParameterError, heading_gated(-1.0, 0.0).validate(), "exp_loop_gate_rad");
  EXPECT_ERROR_MENTIONING(ParameterError, heading_gated(3.2, 0.0).validate(), "exp_loop_gate_rad");
  EXPECT_ERROR_MENTIONING(ParameterError,
                          heading_gated(std::numeric_limits<double>::quiet_NaN(), 0.0).validate(),
                          "exp_loop_gate_rad");
  EXPECT_ERROR_MENTIONING(ParameterError, heading_gated(1.0, -0.01).validate(),
                          "exp_loop_gate_rad_per_m");
  EXPECT_NO_THROW(heading_gated(kPi, 0.0).validate());
}

TEST(ExperienceMapLoopGate, IniKeysAreReadAndCheckedByName) {
  const SystemConfig c =
      parse_ini_config("[ratslam]\nexp_loop_gate_m = 5\nexp_loop_gate_fraction = 0.2\n", "t.ini",
                       preset_config("tuc"));
  EXPECT_EQ(c.experience_map.exp_loop_gate_m, 5.0);
  EXPECT_EQ(c.experience_map.exp_loop_gate_fraction, 0.2);
  EXPECT_EQ(SystemConfig{}.experience_map.exp_loop_gate_m, 0.0);  // off unless asked for
  EXPECT_EQ(SystemConfig{}.experience_map.exp_loop_gate_rad, 0.0);
  const SystemConfig h =
      parse_ini_config("[ratslam]\nexp_loop_gate_rad = 1\nexp_loop_gate_rad_per_m = 0.01\n",
                       "t.ini", preset_config("tuc"));
  EXPECT_EQ(h.experience_map.exp_loop_gate_rad, 1.0);
  EXPECT_EQ(h.experience_map.exp_loop_gate_rad_per_m, 0.01);
  EXPECT_ERROR_MENTIONING(
      ConfigError,
      parse_ini_config("[ratslam]\nexp_loop_gate_rad = 4\n", "t.ini", preset_config("tuc")),
      "exp_loop_gate_rad");
  EXPECT_ERROR_MENTIONING(
      ConfigError,
      parse_ini_config("[ratslam]\nexp_loop_gate_m = -5\n", "t.ini", preset_config("tuc")),
      "exp_loop_gate_m");
  EXPECT_ERROR_MENTIONING(
      ConfigError,
      parse_ini_config("[ratslam]\nexp_loop_gate_fraction = x\n", "t.ini", preset_config("tuc")),
      "exp_loop_gate_fraction");
}

// ---- the selector's side ------------------------------------------------------------------

// Default pose cells: threshold 2 cells.
TEST(ExperienceActionSelectorGate, RejectedNearestFallsBackToTheNextWithinTheThreshold) {
  ExperienceActionSelector s{PoseCellParams{}};
  s.select({10, 10, 18}, 0, 0.0);  // experience 0, view 0
  s.select({10, 14, 18}, 1, 0.0);  // 1, view 1
  s.select({11, 14, 18}, 0, 0.0);  // 2, view 0 (4.1 cells from 0)
  s.select({11, 20, 18}, 2, 0.0);  // 3, view 2
  // Back on view 0 at (10.5, 12): 2.06 cells from 0 (outside), 2.0 from 2 (not within).
  // At (10.8, 12.2): 2.35 from 0, 1.81 from 2: only 2 is within the threshold.
  std::vector<int> asked;
  const LoopLinkGate reject_all = [&](int id) {
    asked.push_back(id);
    return false;
  };
  const ExperienceAction a = s.select({10.8, 12.2, 18}, 0, 0.0, reject_all);
  EXPECT_EQ(a.type, ExperienceActionType::kCreateNode);  // the only candidate was vetoed
  EXPECT_EQ(asked, std::vector<int>{2});                 // 0 is beyond the threshold: not asked
}

TEST(ExperienceActionSelectorGate, GateChoosesAmongExperiencesInOrderOfDistance) {
  ExperienceActionSelector s{PoseCellParams{}};
  s.select({10, 10, 18}, 0, 0.0);  // 0, view 0
  s.select({10, 13, 18}, 1, 0.0);  // 1, view 1
  s.select({10, 13, 18}, 0, 0.0);  // 2, view 0 (3 cells from 0)
  s.select({10, 20, 18}, 2, 0.0);  // 3, view 2
  // View 0 at (10, 11.6): 1.6 cells from 0, 1.4 from 2: both within, 2 nearer.
  std::vector<int> asked;
  const LoopLinkGate not_two = [&](int id) {
    asked.push_back(id);
    return id != 2;
  };
  const ExperienceAction a = s.select({10, 11.6, 18}, 0, 0.0, not_two);
  EXPECT_EQ(a.type, ExperienceActionType::kCreateEdge);
  EXPECT_EQ(a.dest_id, 0);
  EXPECT_EQ(asked, (std::vector<int>{2, 0}));
  EXPECT_EQ(s.current_experience(), 0);

  // The same decision without a gate, on a selector in the same state, links to 2.
  ExperienceActionSelector t{PoseCellParams{}};
  t.select({10, 10, 18}, 0, 0.0);
  t.select({10, 13, 18}, 1, 0.0);
  t.select({10, 13, 18}, 0, 0.0);
  t.select({10, 20, 18}, 2, 0.0);
  EXPECT_EQ(t.select({10, 11.6, 18}, 0, 0.0).dest_id, 2);
}

}  // namespace
}  // namespace ratslam
