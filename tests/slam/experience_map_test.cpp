// Experience map: dead reckoning, node and link creation, loop closure, relaxation, angles.
// Expected values are worked out by hand in the comments.
#include "slam/experience_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/parameter_check.hpp"
#include "support/expect_error.hpp"

namespace ratslam {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTol = 1e-12;

ExperienceMapParams params(double initial_deg = 0.0, int loops = 0, double correction = 0.5) {
  ExperienceMapParams p;
  p.exp_initial_em_deg = initial_deg;
  p.exp_loops = loops;
  p.exp_correction = correction;
  return p;
}

ExperienceAction create_node(int src, int dest) {
  return {ExperienceActionType::kCreateNode, src, dest, 0.0};
}
ExperienceAction create_edge(int src, int dest, double rel) {
  return {ExperienceActionType::kCreateEdge, src, dest, rel};
}

void expect_pose(const Experience& e, double x, double y, double th) {
  EXPECT_NEAR(e.x, x, kTol) << "experience " << e.id;
  EXPECT_NEAR(e.y, y, kTol) << "experience " << e.id;
  EXPECT_NEAR(e.th, th, kTol) << "experience " << e.id;
}

// ---- angles ---------------------------------------------------------------------------------

TEST(WrapPi, RangeIsHalfOpenAtMinusPi) {
  EXPECT_EQ(wrap_pi(kPi), kPi);
  EXPECT_EQ(wrap_pi(-kPi), kPi);  // -pi is outside (-pi, pi]
  EXPECT_EQ(wrap_pi(0.0), 0.0);
  EXPECT_EQ(wrap_pi(0.1), 0.1);  // in-range values are returned unchanged
  EXPECT_EQ(wrap_pi(-3.0), -3.0);
}

TEST(WrapPi, MultiplesOfTwoPiAreRemoved) {
  EXPECT_NEAR(std::fabs(wrap_pi(3 * kPi)), kPi, kTol);
  EXPECT_NEAR(std::fabs(wrap_pi(-3 * kPi)), kPi, kTol);
  EXPECT_NEAR(wrap_pi(2 * kPi), 0.0, kTol);
  EXPECT_NEAR(wrap_pi(kPi + 0.1), -kPi + 0.1, kTol);
  EXPECT_NEAR(wrap_pi(-kPi - 0.1), kPi - 0.1, kTol);
  EXPECT_NEAR(wrap_pi(7 * kPi / 2), -kPi / 2, kTol);
  EXPECT_NEAR(wrap_pi(100 * kPi + 0.25), 0.25, 1e-10);
  for (double a : {3 * kPi, -3 * kPi, 5.0, -5.0, 1e3}) {
    const double w = wrap_pi(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
  }
}

TEST(AngleDifference, SignedShortestWay) {
  EXPECT_NEAR(angle_difference(0.1, -0.1), -0.2, kTol);
  EXPECT_NEAR(angle_difference(kPi - 0.1, -kPi + 0.1), 0.2, kTol);  // across the cut
  EXPECT_NEAR(angle_difference(-kPi + 0.1, kPi - 0.1), -0.2, kTol);
  EXPECT_EQ(angle_difference(0.0, kPi), kPi);
  EXPECT_EQ(angle_difference(kPi, 0.0), kPi);  // wrap(-pi) = pi
  EXPECT_NEAR(angle_difference(-kPi / 2, kPi / 2), kPi, kTol);
  EXPECT_NEAR(angle_difference(0.0, 3 * kPi / 2), -kPi / 2, kTol);
}

// ---- parameters -----------------------------------------------------------------------------

TEST(ExperienceMapParams, Validate) {
  ExperienceMapParams ok;
  EXPECT_NO_THROW(ok.validate());
  EXPECT_NO_THROW(params(-360, 0, 0.0).validate());
  EXPECT_NO_THROW(params(360, 100, 1.0).validate());
  EXPECT_ERROR_MENTIONING(ParameterError, params(0, 10, 1.5).validate(), "exp_correction");
  EXPECT_ERROR_MENTIONING(ParameterError, params(0, 10, -0.1).validate(), "exp_correction");
  EXPECT_ERROR_MENTIONING(ParameterError, params(0, 10, std::nan("")).validate(), "exp_correction");
  EXPECT_ERROR_MENTIONING(ParameterError, params(0, -1).validate(), "exp_loops");
  EXPECT_ERROR_MENTIONING(ParameterError, params(400).validate(), "exp_initial_em_deg");
  EXPECT_ERROR_MENTIONING(ParameterError, params(std::nan("")).validate(), "exp_initial_em_deg");
  EXPECT_ERROR_MENTIONING(ParameterError, params(HUGE_VAL).validate(), "exp_initial_em_deg");
  EXPECT_THROW(ExperienceMap(params(0, -1)), ParameterError);
}

// ---- dead reckoning and node creation -------------------------------------------------------

TEST(ExperienceMap, InitialFacingAndEmptyMap) {
  ExperienceMap map(params(90));
  EXPECT_EQ(map.current_id(), -1);
  EXPECT_TRUE(map.experiences().empty());
  EXPECT_NEAR(map.robot_th(), kPi / 2, kTol);
  // 2 m along the initial facing (north): robot at (0, 2) before any experience exists.
  map.on_odometry(1.0, 0.0, 2.0);
  EXPECT_NEAR(map.robot_x(), 0.0, kTol);
  EXPECT_NEAR(map.robot_y(), 2.0, kTol);
}

TEST(ExperienceMap, TurnIsAppliedBeforeTheStep) {
  ExperienceMap map(params(0));
  // One frame turning pi/2 in 1 s while moving 1 m: the step goes along the new facing (north).
  map.on_odometry(1.0, kPi / 2, 1.0);
  EXPECT_NEAR(map.robot_x(), 0.0, kTol);
  EXPECT_NEAR(map.robot_y(), 1.0, kTol);
  EXPECT_NEAR(map.robot_th(), kPi / 2, kTol);
}

TEST(ExperienceMap, NodesArePlacedByDeadReckoning) {
  ExperienceMap map(params(0, 10));
  map.on_odometry(1.0, 0.0, 1.0);  // 1 m east, t = 1
  ASSERT_TRUE(map.apply(create_node(-1, 0), 7));
  // First node: origin + accumulated offset.
  ASSERT_EQ(map.experiences().size(), 1u);
  expect_pose(map.experiences()[0], 1.0, 0.0, 0.0);
  EXPECT_EQ(map.experiences()[0].view_id, 7);
  EXPECT_DOUBLE_EQ(map.experiences()[0].time, 1.0);
  EXPECT_TRUE(map.links().empty());
  EXPECT_EQ(map.current_id(), 0);
  // The switch to the new node reset the offset.
  EXPECT_NEAR(map.robot_x(), 1.0, kTol);
  EXPECT_NEAR(map.robot_y(), 0.0, kTol);

  map.on_odometry(0.0, kPi / 2, 1.0);  // turn left on the spot, t = 2
  map.on_odometry(2.0, 0.0, 1.0);      // 2 m north, t = 3
  EXPECT_NEAR(map.robot_x(), 1.0, kTol);
  EXPECT_NEAR(map.robot_y(), 2.0, kTol);
  ASSERT_TRUE(map.apply(create_node(0, 1), 8));
  expect_pose(map.experiences()[1], 1.0, 2.0, kPi / 2);
  EXPECT_EQ(map.experiences()[1].view_id, 8);
  EXPECT_DOUBLE_EQ(map.experiences()[1].time, 3.0);
  EXPECT_EQ(map.current_id(), 1);

  map.on_odometry(0.5, 0.0, 0.5);  // 0.25 m north, t = 3.5
  ASSERT_TRUE(map.apply(create_node(1, 2), 8));
  expect_pose(map.experiences()[2], 1.0, 2.25, kPi / 2);

  // Link fields from the dead reckoning since each link's `from`.
  ASSERT_EQ(map.links().size(), 2u);
  const ExperienceLink& a = map.links()[0];
  EXPECT_EQ(a.from, 0);
  EXPECT_EQ(a.to, 1);
  EXPECT_NEAR(a.d, 2.0, kTol);
  EXPECT_NEAR(a.heading_rad, kPi / 2, kTol);  // north, seen from a node facing east
  EXPECT_NEAR(a.facing_rad, kPi / 2, kTol);
  EXPECT_DOUBLE_EQ(a.dt, 2.0);  // since leaving node 0 at t = 1, not since start (3)
  const ExperienceLink& b = map.links()[1];
  EXPECT_EQ(b.from, 1);
  EXPECT_EQ(b.to, 2);
  EXPECT_NEAR(b.d, 0.25, kTol);
  EXPECT_NEAR(b.heading_rad, 0.0, kTol);  // straight ahead of node 1
  EXPECT_NEAR(b.facing_rad, 0.0, kTol);
  EXPECT_DOUBLE_EQ(b.dt, 0.5);
  // Consistent links: 10 relaxation passes after each action moved nothing.
  expect_pose(map.experiences()[0], 1.0, 0.0, 0.0);
  expect_pose(map.experiences()[1], 1.0, 2.0, kPi / 2);
}

TEST(ExperienceMap, NoneDoesNothing) {
  ExperienceMap map(params(0, 1));
  map.on_odometry(1.0, 0.0, 1.0);
  EXPECT_FALSE(map.apply(ExperienceAction{}, 3));
  EXPECT_TRUE(map.experiences().empty());
  EXPECT_NEAR(map.robot_x(), 1.0, kTol);  // dead reckoning kept
}

TEST(ExperienceMap, RejectsInconsistentActions) {
  ExperienceMap map(params(0));
  EXPECT_THROW(map.apply(create_node(-1, 5), 0), std::invalid_argument);  // id must be size()
  ASSERT_TRUE(map.apply(create_node(-1, 0), 0));
  EXPECT_THROW(map.apply(create_edge(0, 3, 0.0), 0), std::invalid_argument);  // unknown dest
  EXPECT_THROW(map.apply(create_node(4, 1), 0), std::invalid_argument);       // src is not current
  EXPECT_EQ(map.experiences().size(), 1u);
}

// The start of both test drives below: e0 (0,0,0) -> e1 (1,0,0) -> e2 (1,1,pi/2), standing at e2.
ExperienceMap drive_to_e2(int loops) {
  ExperienceMap map(params(0, loops));
  map.apply(create_node(-1, 0), 0);
  map.on_odometry(1.0, 0.0, 1.0);
  map.apply(create_node(0, 1), 1);
  map.on_odometry(0.0, kPi / 2, 1.0);
  map.on_odometry(1.0, 0.0, 1.0);
  map.apply(create_node(1, 2), 2);
  return map;
}

// Square-ish drive used below: e0 (0,0,0) -> e1 (1,0,0) -> e2 (1,1,pi/2) -> e3 (0,1,pi); then a
// left turn and 0.9 m south, 2 s after leaving e3.
ExperienceMap drive_square(int loops) {
  ExperienceMap map = drive_to_e2(loops);
  map.on_odometry(0.0, kPi / 2, 1.0);
  map.on_odometry(1.0, 0.0, 1.0);
  map.apply(create_node(2, 3), 3);
  map.on_odometry(0.0, kPi / 2, 1.0);  // facing wrap(3pi/2) = -pi/2
  map.on_odometry(0.9, 0.0, 1.0);
  return map;
}

TEST(ExperienceMap, CreateEdgeLinksFromDeadReckoningAndSwitches) {
  ExperienceMap map = drive_square(0);
  expect_pose(map.experiences()[3], 0.0, 1.0, kPi);
  ASSERT_TRUE(map.apply(create_edge(3, 0, 0.1), 0));
  ASSERT_EQ(map.links().size(), 4u);
  const ExperienceLink& link = map.links()[3];
  EXPECT_EQ(link.from, 3);
  EXPECT_EQ(link.to, 0);
  // From the accumulated (0, -0.9), not from the stored poses (which are 1 m apart).
  EXPECT_NEAR(link.d, 0.9, kTol);
  // South seen from a node facing west: angle_difference(pi, -pi/2) = pi/2 (to its left).
  EXPECT_NEAR(link.heading_rad, kPi / 2, kTol);
  // Facing at arrival + rel_rad = -pi/2 + 0.1, relative to pi: wrap(-3pi/2 + 0.1).
  EXPECT_NEAR(link.facing_rad, kPi / 2 + 0.1, kTol);
  EXPECT_DOUBLE_EQ(link.dt, 2.0);
  // Switched: at e0 with no offset, facing e0.th + rel_rad.
  EXPECT_EQ(map.current_id(), 0);
  EXPECT_NEAR(map.robot_x(), 0.0, kTol);
  EXPECT_NEAR(map.robot_y(), 0.0, kTol);
  EXPECT_NEAR(map.robot_th(), 0.1, kTol);
  // The next link out of e0 counts time from the switch.
  map.on_odometry(1.0, 0.0, 0.25);
  map.apply(create_node(0, 4), 4);
  EXPECT_DOUBLE_EQ(map.links().back().dt, 0.25);
  EXPECT_NEAR(map.links().back().d, 0.25, kTol);
  EXPECT_NEAR(map.links().back().heading_rad, 0.1, kTol);
  expect_pose(map.experiences()[4], 0.25 * std::cos(0.1), 0.25 * std::sin(0.1), 0.1);
}

TEST(ExperienceMap, DuplicateLinksRefusedInEitherDirection) {
  ExperienceMap map = drive_square(0);
  ASSERT_TRUE(map.apply(create_edge(3, 0, 0.0), 0));  // 3 -> 0
  ASSERT_EQ(map.links().size(), 4u);
  // 0 -> 3 would duplicate 3 -> 0 backwards; 0 -> 1 exists forwards. Both still switch.
  map.on_odometry(1.0, 0.0, 1.0);
  ASSERT_TRUE(map.apply(create_edge(0, 3, 0.0), 0));
  EXPECT_EQ(map.links().size(), 4u);
  EXPECT_EQ(map.current_id(), 3);
  EXPECT_NEAR(map.robot_th(), kPi, kTol);
  ASSERT_TRUE(map.apply(create_edge(3, 2, 0.0), 0));  // 2 -> 3 exists
  EXPECT_EQ(map.links().size(), 4u);
  ASSERT_TRUE(map.apply(create_edge(2, 1, 0.0), 0));  // 1 -> 2 exists
  EXPECT_EQ(map.current_id(), 1);
  EXPECT_EQ(map.links().size(), 4u);
  ASSERT_TRUE(map.apply(create_edge(1, 3, 0.0), 0));  // new: 1 -> 3
  EXPECT_EQ(map.links().size(), 5u);
  EXPECT_EQ(map.links().back().from, 1);
  EXPECT_EQ(map.links().back().to, 3);
}

TEST(ExperienceMap, SetNodeSwitchesWithoutLink) {
  ExperienceMap map = drive_square(0);
  ASSERT_TRUE(map.apply({ExperienceActionType::kSetNode, 3, 1, -0.2}, 0));
  EXPECT_EQ(map.links().size(), 3u);
  EXPECT_EQ(map.current_id(), 1);
  EXPECT_NEAR(map.robot_x(), 1.0, kTol);
  EXPECT_NEAR(map.robot_y(), 0.0, kTol);
  EXPECT_NEAR(map.robot_th(), -0.2, kTol);
  // Switching to where we are keeps the dead reckoning.
  map.on_odometry(1.0, 0.0, 1.0);
  ASSERT_TRUE(map.apply({ExperienceActionType::kSetNode, 1, 1, 0.5}, 0));
  EXPECT_NEAR(map.robot_x(), 1.0 + std::cos(-0.2), kTol);
  EXPECT_NEAR(map.robot_th(), -0.2, kTol);
}

// ---- relaxation -----------------------------------------------------------------------------

// Triangle e0 (0,0,0) -> e1 (1,0,0) -> e2 (1,1,pi/2), closed by turning 3pi/4 (facing -3pi/4)
// and driving only 1.2 m back to e0 (the true distance is sqrt 2): link 2 -> 0 has d = 1.2,
// heading = facing = angle_difference(pi/2, -3pi/4) = 3pi/4.
ExperienceMap triangle(int loops, double close_m = 1.2, double close_rel = 0.0) {
  ExperienceMap map = drive_to_e2(loops);
  map.on_odometry(0.0, 3 * kPi / 4, 1.0);
  map.on_odometry(close_m, 0.0, 1.0);
  map.apply(create_edge(2, 0, close_rel), 0);
  return map;
}

struct Residual {
  double position = 0.0, angle = 0.0;  // largest over the links
};

Residual residuals(const ExperienceMap& map) {
  Residual r;
  for (const ExperienceLink& l : map.links()) {
    const Experience& f = map.experiences()[l.from];
    const Experience& t = map.experiences()[l.to];
    const double px = f.x + l.d * std::cos(f.th + l.heading_rad);
    const double py = f.y + l.d * std::sin(f.th + l.heading_rad);
    r.position = std::max(r.position, std::hypot(t.x - px, t.y - py));
    r.angle = std::max(r.angle, std::fabs(angle_difference(f.th + l.facing_rad, t.th)));
  }
  return r;
}

// Heading residual of link i: where `from` puts `to`'s heading, minus where it is.
double link_angle(const ExperienceMap& map, int i) {
  const ExperienceLink& l = map.links()[i];
  return angle_difference(map.experiences()[l.from].th + l.facing_rad, map.experiences()[l.to].th);
}

TEST(ExperienceMap, OneRelaxationPassOnATriangle) {
  ExperienceMap map = triangle(0);
  const ExperienceLink& close = map.links()[2];
  EXPECT_NEAR(close.d, 1.2, kTol);
  EXPECT_NEAR(close.heading_rad, 3 * kPi / 4, kTol);
  EXPECT_NEAR(close.facing_rad, 3 * kPi / 4, kTol);
  expect_pose(map.experiences()[2], 1.0, 1.0, kPi / 2);  // no relaxation yet (exp_loops 0)

  map.relax_once();
  // Links 0->1 and 1->2 are consistent and change nothing. Link 2->0 predicts e0 at
  // (1,1) + 1.2 (cos, sin)(5pi/4) = (a, a), a = 1 - 0.6 sqrt 2; the error (-a, -a) moves e2 by
  // half of it and e0 by minus half. Heading: e0 predicted at pi/2 + 3pi/4, so
  // delta = wrap(0 - 5pi/4) = 3pi/4, e2.th = pi/2 + 3pi/8, e0.th = -3pi/8.
  const double a = 1.0 - 0.6 * std::sqrt(2.0);
  expect_pose(map.experiences()[0], a / 2, a / 2, -3 * kPi / 8);
  expect_pose(map.experiences()[1], 1.0, 0.0, 0.0);
  expect_pose(map.experiences()[2], 1.0 - a / 2, 1.0 - a / 2, 7 * kPi / 8);
}

TEST(ExperienceMap, RelaxationRunsExpLoopsPassesAfterEachAction) {
  ExperienceMap manual = triangle(0);
  manual.relax_once();
  manual.relax_once();
  manual.relax_once();
  ExperienceMap automatic = triangle(3);  // consistent before the closure: only it matters
  for (int i = 0; i < 3; ++i) {
    const Experience& m = manual.experiences()[i];
    expect_pose(automatic.experiences()[i], m.x, m.y, m.th);
  }
  // kNone relaxes nothing.
  const Experience before = automatic.experiences()[0];
  EXPECT_FALSE(automatic.apply(ExperienceAction{}, 0));
  expect_pose(automatic.experiences()[0], before.x, before.y, before.th);
}

TEST(ExperienceMap, RelaxationConvergesAndSpreadsTheError) {
  // A realistic closure: the consistent one would drive sqrt 2 = 1.414 m and have the view
  // report rel_rad = 3pi/4 (e0 faces east, the robot arrives facing -3pi/4); this one is 0.1 m
  // short and 0.1 rad off.
  ExperienceMap map = triangle(0, 1.3, 3 * kPi / 4 + 0.1);
  const Residual initial = residuals(map);
  EXPECT_NEAR(initial.angle, 0.1, 1e-9);
  EXPECT_NEAR(initial.position, std::sqrt(2.0) - 1.3, 1e-9);
  // Equal and opposite moves keep the centroid and the heading sum fixed.
  double cx = 0.0, cy = 0.0, cth = 0.0;
  for (const Experience& e : map.experiences()) cx += e.x, cy += e.y, cth += e.th;

  std::vector<double> angle_after, position_after;
  for (int i = 0; i < 200; ++i) {
    map.relax_once();
    const Residual r = residuals(map);
    angle_after.push_back(r.angle);
    position_after.push_back(r.position);
  }
  // Headings relax independently of positions. Projecting link l zeroes its residual r_l and
  // adds r_l / 2 to each of the other two, while r01 + r12 + r20 stays -0.1 (the loop's
  // inconsistency). Passes visit 0->1, 1->2, 2->0; their fixpoint is (a, b, 0) with
  // a = x + y/2, b = y/2, x = (b + a/2)/2, y = a/2 + x, a + b = -0.1: a = -0.2/3, b = -0.1/3.
  EXPECT_NEAR(angle_after.back(), 0.2 / 3, 1e-9);
  EXPECT_LT(angle_after.back(), initial.angle);
  EXPECT_NEAR(std::fabs(link_angle(map, 0)), 0.2 / 3, 1e-9);
  EXPECT_NEAR(std::fabs(link_angle(map, 1)), 0.1 / 3, 1e-9);
  EXPECT_NEAR(link_angle(map, 2), 0.0, 1e-9);
  // Positions settle too, with the worst link better than the unrelaxed closure.
  EXPECT_LT(position_after.back(), initial.position);
  EXPECT_NEAR(position_after[20], position_after.back(), 1e-9);
  double rx = 0.0, ry = 0.0, rth = 0.0;
  for (const Experience& e : map.experiences()) rx += e.x, ry += e.y, rth += e.th;
  EXPECT_NEAR(rx, cx, 1e-9);
  EXPECT_NEAR(ry, cy, 1e-9);
  EXPECT_NEAR(rth, cth, 1e-9);

  // A fixpoint of the pass: one more changes nothing.
  const std::vector<Experience> settled = map.experiences();
  map.relax_once();
  for (std::size_t i = 0; i < settled.size(); ++i)
    expect_pose(map.experiences()[i], settled[i].x, settled[i].y, settled[i].th);
}

TEST(ExperienceMap, ZeroCorrectionFreezesTheMap) {
  ExperienceMap map(params(0, 5, 0.0));
  map.apply(create_node(-1, 0), 0);
  map.on_odometry(1.0, 0.0, 1.0);
  map.apply(create_node(0, 1), 1);
  map.on_odometry(1.0, 0.0, 1.0);
  map.apply(create_edge(1, 0, 0.0), 0);  // claims e0 lies 1 m ahead of e1: inconsistent
  expect_pose(map.experiences()[0], 0.0, 0.0, 0.0);
  expect_pose(map.experiences()[1], 1.0, 0.0, 0.0);
}

TEST(ExperienceMap, ObjectsFollowTheirExperienceThroughRelaxation) {
  ExperienceMap map(params(0, 0));
  map.on_odometry(1.0, 0.0, 1.0);
  ASSERT_TRUE(map.apply(create_node(-1, 0), 0));  // experience 0 at (1, 0), facing east
  MapObject chair;
  chair.experience_id = 0;
  chair.label = "chair";
  chair.bearing_rad = kPi / 2;  // to the left of an east-facing experience: north
  chair.has_range = true;
  chair.range_m = 2.0;
  map.add_object(chair);
  MapObject ray = chair;
  ray.has_range = false;
  ray.range_m = 0.0;
  map.add_object(ray);
  ASSERT_EQ(map.objects().size(), 2u);

  MapObjectPlacement p = map.place(map.objects()[0]);
  EXPECT_TRUE(p.has_range);
  EXPECT_NEAR(p.x, 1.0, kTol);
  EXPECT_NEAR(p.y, 2.0, kTol);
  EXPECT_NEAR(p.th, kPi / 2, kTol);
  MapObjectPlacement r = map.place(map.objects()[1]);
  EXPECT_FALSE(r.has_range);  // a bearing: the ray starts at the experience
  EXPECT_NEAR(r.x, 1.0, kTol);
  EXPECT_NEAR(r.y, 0.0, kTol);
  EXPECT_NEAR(r.th, kPi / 2, kTol);

  // A loop that moves experience 0 moves its object with it.
  map.on_odometry(0.0, kPi / 2, 1.0);
  map.on_odometry(1.0, 0.0, 1.0);
  ASSERT_TRUE(map.apply(create_node(0, 1), 1));  // experience 1 at (1, 1), facing north
  map.on_odometry(0.0, kPi / 2, 1.0);
  map.on_odometry(1.0, 0.0, 1.0);
  ASSERT_TRUE(map.apply(create_node(1, 2), 2));  // experience 2 at (0, 1), facing west
  map.on_odometry(0.5, 0.0, 1.0);                // on west: the loop closes 1.5 m short
  ASSERT_TRUE(map.apply(create_edge(2, 0, 0.0), 0));
  for (int i = 0; i < 20; ++i) map.relax_once();
  const Experience& e0 = map.experiences()[0];
  ASSERT_GT(std::abs(e0.x - 1.0) + std::abs(e0.y), 1e-3);  // the loop did move experience 0
  p = map.place(map.objects()[0]);
  EXPECT_NEAR(p.x, e0.x + 2.0 * std::cos(e0.th + kPi / 2), kTol);
  EXPECT_NEAR(p.y, e0.y + 2.0 * std::sin(e0.th + kPi / 2), kTol);
}

TEST(ExperienceMap, RejectsBadObjects) {
  ExperienceMap map(params(0, 0));
  MapObject object;
  object.label = "person";
  object.experience_id = 0;  // no experience yet
  test::expect_error_mentioning<std::invalid_argument>([&] { map.add_object(object); },
                                                       {"person", "experience 0"});
  map.on_odometry(1.0, 0.0, 1.0);
  ASSERT_TRUE(map.apply(create_node(-1, 0), 0));
  object.range_m = -1.0;
  test::expect_error_mentioning<std::invalid_argument>([&] { map.add_object(object); },
                                                       {"person", "negative"});
  object.range_m = 1.0;
  object.bearing_rad = std::nan("");
  test::expect_error_mentioning<std::invalid_argument>([&] { map.add_object(object); },
                                                       {"non-finite"});
  EXPECT_TRUE(map.objects().empty());
}

TEST(ExperienceMap, DetachedDeadReckoningStartsAfreshAndASwitchMakesNoLink) {
  ExperienceMap map(params(0));
  map.on_odometry(1.0, 0.0, 1.0);
  ASSERT_TRUE(map.apply(create_node(-1, 0), 0));  // at (1, 0)
  map.on_odometry(1.0, kPi / 2, 2.0);             // turn north, 2 m
  ASSERT_TRUE(map.apply(create_node(0, 1), 1));   // at (1, 2)
  ASSERT_EQ(map.links().size(), 1u);
  map.on_odometry(3.0, 0.0, 1.0);  // 3 m further north, not yet an experience
  map.detach();                    // a new session: from the origin, facing east again
  EXPECT_EQ(map.current_id(), -1);
  EXPECT_NEAR(map.robot_x(), 0.0, kTol);
  EXPECT_NEAR(map.robot_y(), 0.0, kTol);
  EXPECT_NEAR(map.robot_th(), 0.0, kTol);
  map.on_odometry(0.5, 0.0, 1.0);
  // A new experience of the session: at the origin plus the 0.5 m since, and unlinked.
  ASSERT_TRUE(map.apply(create_node(-1, 2), 2));
  expect_pose(map.experiences()[2], 0.5, 0.0, 0.0);
  EXPECT_EQ(map.links().size(), 1u);
  map.detach();
  // A recognised place switches to its experience without a link (kCreateEdge too, detached).
  ExperienceAction set_node;
  set_node.type = ExperienceActionType::kSetNode;
  set_node.dest_id = 1;
  ASSERT_TRUE(map.apply(set_node, 1));
  EXPECT_EQ(map.current_id(), 1);
  map.detach();
  ASSERT_TRUE(map.apply(create_edge(-1, 0, 0.0), 0));
  EXPECT_EQ(map.current_id(), 0);
  EXPECT_EQ(map.links().size(), 1u);
  EXPECT_EQ(map.experiences().size(), 3u);
}

}  // namespace
}  // namespace ratslam
