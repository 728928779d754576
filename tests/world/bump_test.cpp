// Bumps: a robot whose centre enters one is held until it jerks free.
#include <gtest/gtest.h>

#include "coop/behaviors/params.hpp"
#include "world_test_util.hpp"

namespace coop::sim {
namespace {

using namespace testing;

Scenario bump_scenario() {
  Scenario s = quiet_arena();
  s.floor.bumps.push_back(Bump{Vec2{1.5, 1.5}, 0.03, 2.0});
  s.robots.push_back(robot_at(0, 1.5, 1.2, kPi / 2));  // heading +y, straight at the bump
  return s;
}

TEST(Bump, TrapsARobotDrivingOntoIt) {
  World w(bump_scenario(), 1);
  w.set_wheel_speeds(0, 0.1, 0.1);
  run(w, 4.0);  // 0.27 m to the bump edge: reached in about 3 s
  const RobotSnapshot r = w.snapshot().robots[0];
  EXPECT_TRUE(r.trapped);
  EXPECT_NEAR(r.pose.y, 1.5 - 0.03, 0.002);  // held where its centre entered
  run(w, 3.0);                               // still driving forward: still held
  EXPECT_TRUE(w.snapshot().robots[0].trapped);
  EXPECT_NEAR(w.snapshot().robots[0].pose.y, 1.47, 0.002);
}

TEST(Bump, SlowReversalDoesNotFreeButAJerkDoes) {
  World w(bump_scenario(), 1);
  w.set_wheel_speeds(0, 0.1, 0.1);
  run(w, 4.0);
  ASSERT_TRUE(w.snapshot().robots[0].trapped);
  // Stop, wait, then back off: the reversal is not a jerk.
  w.set_wheel_speeds(0, 0.0, 0.0);
  run(w, 2.0);
  w.set_wheel_speeds(0, -0.1, -0.1);
  run(w, 2.0);
  EXPECT_TRUE(w.snapshot().robots[0].trapped);
  // Jerk: from rest, turn one way at full effort, then snap the other way.
  w.set_wheel_speeds(0, 0.0, 0.0);
  run(w, 1.0);
  w.set_wheel_speeds(0, 0.2, -0.2);
  run(w, 1.0);
  EXPECT_TRUE(w.snapshot().robots[0].trapped);
  w.set_wheel_speeds(0, -0.2, 0.2);
  run(w, 1.5);  // the ramp takes 1 s to bring the wheels back through zero
  EXPECT_FALSE(w.snapshot().robots[0].trapped);
  // Free: backing off moves it away, and the bump does not catch it again at once.
  w.set_wheel_speeds(0, -0.1, -0.1);
  run(w, 1.5);
  const RobotSnapshot r = w.snapshot().robots[0];
  EXPECT_FALSE(r.trapped);
  EXPECT_GT(distance(r.pose, Pose2{1.5, 1.5, 0.0}), 0.06);
}

TEST(Bump, ForwardBackwardJerkFrees) {
  World w(bump_scenario(), 1);
  w.set_wheel_speeds(0, 0.1, 0.1);
  run(w, 4.0);
  ASSERT_TRUE(w.snapshot().robots[0].trapped);
  w.set_wheel_speeds(0, -0.15, -0.15);  // straight from pushing forward into reverse
  run(w, 1.0);
  EXPECT_FALSE(w.snapshot().robots[0].trapped);
}

TEST(Bump, AHoldStrongerThanTheDriveNeverLetsGo) {
  Scenario s = bump_scenario();
  s.floor.bumps[0].hold_force_n = 10.0;  // beyond the 3.2 N drive
  World w(s, 1);
  w.set_wheel_speeds(0, 0.1, 0.1);
  run(w, 4.0);
  for (int i = 0; i < 6; ++i) {
    w.set_wheel_speeds(0, i % 2 ? 0.3 : -0.3, i % 2 ? -0.3 : 0.3);
    run(w, 0.5);
  }
  EXPECT_TRUE(w.snapshot().robots[0].trapped);
}

TEST(Bump, RobotsElsewhereAreFree) {
  Scenario s = bump_scenario();
  s.robots[0].pose = Pose2{1.0, 1.2, kPi / 2};
  World w(s, 1);
  w.set_wheel_speeds(0, 0.1, 0.1);
  run(w, 5.0);
  EXPECT_FALSE(w.snapshot().robots[0].trapped);
  EXPECT_GT(w.snapshot().robots[0].pose.y, 1.6);
}

// Drive onto the bump, stop, back off against the hold (the BACKOFFs before a JERK), then one
// JERK as behaviors/src/controller_states.cpp drives it: alternate turns in place.
bool freed_by_one_jerk(double hold_force_n, const BehaviorParams& p) {
  Scenario s = bump_scenario();
  s.floor.bumps[0].hold_force_n = hold_force_n;
  World w(s, 1);
  w.set_wheel_speeds(0, 0.1, 0.1);
  run(w, 4.0);
  EXPECT_TRUE(w.snapshot().robots[0].trapped);
  w.set_wheel_speeds(0, 0.0, 0.0);
  run(w, 2.0);
  w.set_wheel_speeds(0, -p.cruise_speed_mps, -p.cruise_speed_mps);
  run(w, 1.0);
  EXPECT_TRUE(w.snapshot().robots[0].trapped);
  for (int i = 0; i < p.jerk_pulses; ++i) {
    const double v = i % 2 == 0 ? p.turn_speed_mps : -p.turn_speed_mps;
    w.set_wheel_speeds(0, -v, v);
    run(w, p.jerk_pulse_s);
  }
  return !w.snapshot().robots[0].trapped;
}

// The behaviour's JERK, with its default pulse and speed, frees a robot from every bump a lab
// file draws (1.5–3.0 N): the pulse outlasts the speed-profile ramp's swing.
TEST(Bump, TheDefaultJerkFreesARobotFromTheStrongestEscapableBump) {
  const BehaviorParams p;
  for (double hold : {1.5, 2.25, 3.0}) EXPECT_TRUE(freed_by_one_jerk(hold, p)) << hold << " N";
}

TEST(Bump, JerkPulsesShorterThanTheRampsSwingNeverReverseTheWheels) {
  BehaviorParams p;
  p.jerk_pulse_s = 0.3;  // the old default: the set-points swing only to +0.02 m/s
  EXPECT_FALSE(freed_by_one_jerk(1.5, p));
}

}  // namespace
}  // namespace coop::sim
