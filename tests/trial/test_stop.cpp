// Stop conditions on hand-made snapshots and Observer points.
#include <gtest/gtest.h>

#include <cmath>

#include "coop/platform/math.hpp"
#include "coop/sim/scenario_loader.hpp"
#include "coop/trial/stop.hpp"
#include "coop/trial/trial.hpp"

namespace coop::trial {
namespace {

ObserverPoints points(double ax, double ay, double bx, double by, double gx, double gy) {
  ObserverPoints p;
  p.marker_a = PixelPoint{ax, ay, true};
  p.marker_b = PixelPoint{bx, by, true};
  p.goal = PixelPoint{gx, gy, true};
  p.seq = 1;
  return p;
}

// Box along x at (1.8, 1.0), goal straight up (+y): the pushing side is −y.
sim::WorldSnapshot snapshot_with_robot(double x, double y, double theta, bool touching) {
  sim::WorldSnapshot s;
  s.box.pose = sim::Pose2{1.8, 1.0, 0.0};
  s.goal = sim::Pose2{1.8, 3.0, 0.0};
  sim::RobotSnapshot r;
  r.id = 0;
  r.pose = sim::Pose2{x, y, theta};
  r.touching_box = touching;
  s.robots.push_back(r);
  return s;
}

TEST(Stop, CentroidWithinPixels) {
  // Markers at (100,100) and (300,100): centroid (200,100); goal 150 px below it.
  EXPECT_TRUE(centroid_within_px(points(100, 100, 300, 100, 200, 250), 160));
  EXPECT_FALSE(centroid_within_px(points(100, 100, 300, 100, 200, 250), 140));
  ObserverPoints p = points(100, 100, 300, 100, 200, 150);
  p.goal.valid = false;  // an undetected goal never stops a trial
  EXPECT_FALSE(centroid_within_px(p, 1000));
}

TEST(Stop, DockedOnTheCorrectSideOnly) {
  const sim::Scenario sc = sim::load_scenario("scenarios/exp_e.yaml");
  const double behind = 1.0 - sc.box.width_m / 2 - sc.robot_model.body_radius_m;
  const double up = coop::kPi / 2;
  EXPECT_TRUE(robot_docked_correct_side(sc, snapshot_with_robot(1.9, behind, up, true), 0));
  EXPECT_TRUE(robot_docked_correct_side(sc, snapshot_with_robot(1.6, behind, up + 0.4, true), 0));
  // Docked by its IR a few centimetres off the face, as REPOSITION leaves it: docked.
  EXPECT_TRUE(robot_docked_correct_side(sc, snapshot_with_robot(1.9, behind - 0.03, up, false), 0));
  // Too far off the face, facing away, too skewed, on the goal's side, past the end of the box.
  EXPECT_FALSE(robot_docked_correct_side(
      sc, snapshot_with_robot(1.9, behind - kDockedGapM - 0.01, up, false), 0));
  EXPECT_FALSE(robot_docked_correct_side(sc, snapshot_with_robot(1.9, behind, -up, true), 0));
  EXPECT_FALSE(robot_docked_correct_side(sc, snapshot_with_robot(1.9, behind, up + 0.7, true), 0));
  EXPECT_FALSE(robot_docked_correct_side(sc, snapshot_with_robot(1.9, 2.0 - behind, -up, true), 0));
  EXPECT_FALSE(robot_docked_correct_side(sc, snapshot_with_robot(1.8 + 0.5, behind, up, true), 0));
}

TEST(Stop, EachKindChecksItsCondition) {
  sim::Scenario sc = sim::load_scenario("scenarios/exp_a.yaml");
  sim::WorldSnapshot s = snapshot_with_robot(1.0, 0.5, 0.0, false);
  const ObserverPoints near = points(100, 100, 300, 100, 200, 150);

  sc.experiment.stop.kind = sim::StopKind::kBoxTouchesGoal;
  EXPECT_FALSE(check_stop(sc, s, &near).stop);  // pixels do not count for A
  s.box_touches_goal = true;
  EXPECT_EQ(check_stop(sc, s, nullptr).reason, "box touches goal");

  sc.experiment.stop.kind = sim::StopKind::kCentroidWithinPx;
  sc.experiment.stop.within_px = 160;
  sc.experiment.stop.or_touches = false;
  EXPECT_FALSE(check_stop(sc, s, nullptr).stop);
  EXPECT_TRUE(check_stop(sc, s, &near).stop);
  sc.experiment.stop.or_touches = true;
  EXPECT_TRUE(check_stop(sc, s, nullptr).stop);

  sc.experiment.stop.kind = sim::StopKind::kRobotDocked;
  EXPECT_FALSE(check_stop(sc, s, &near).stop);  // touching the goal does not end E
  const double behind = 1.0 - sc.box.width_m / 2 - sc.robot_model.body_radius_m;
  EXPECT_TRUE(check_stop(sc, snapshot_with_robot(1.9, behind, coop::kPi / 2, true), nullptr).stop);
}

}  // namespace
}  // namespace coop::trial
