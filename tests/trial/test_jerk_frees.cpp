// The behaviour's JERK, with its default pulse and speed, frees a robot a floor bump holds:
// the pulse must outlast the speed-profile ramp's swing, or the wheels never reverse.
#include <gtest/gtest.h>

#include <cmath>

#include "coop/behaviors/params.hpp"
#include "coop/sim/scenario.hpp"
#include "coop/sim/world.hpp"

namespace coop::sim {
namespace {

Scenario trap_scenario(double hold_force_n) {
  Scenario s;
  s.arena.width_m = 3.0;
  s.arena.length_m = 3.0;
  s.robot_model.wheel_speed_noise_frac = 0.0;
  s.box.pose = Pose2{2.4, 2.8, 0.0};
  s.goal.pose = Pose2{0.2, 2.8, 0.0};
  s.floor.bumps.push_back(Bump{Vec2{1.5, 1.5}, 0.03, hold_force_n});
  RobotConfig r;
  r.pose = Pose2{1.5, 1.2, 1.5707963267948966};  // heading +y, straight at the bump
  s.robots.push_back(r);
  return s;
}

void run(World& w, double seconds) {
  const int steps = static_cast<int>(std::lround(seconds / w.step_s()));
  for (int i = 0; i < steps; ++i) w.step();
}

// Drive onto the bump, stop, back off against the hold (the BACKOFFs before a JERK), then
// one JERK as behaviors/src/controller_states.cpp drives it: alternate turns in place.
bool freed_by_one_jerk(double hold_force_n, const BehaviorParams& p) {
  World w(trap_scenario(hold_force_n), 1);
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

TEST(JerkFrees, TheDefaultJerkFreesARobotFromTheStrongestEscapableBump) {
  const BehaviorParams p;
  for (double hold : {1.5, 2.25, 3.0}) EXPECT_TRUE(freed_by_one_jerk(hold, p)) << hold << " N";
}

TEST(JerkFrees, PulsesShorterThanTheRampsSwingNeverReverseTheWheels) {
  BehaviorParams p;
  p.jerk_pulse_s = 0.3;  // the old default: the set-points swing only to +0.02 m/s
  EXPECT_FALSE(freed_by_one_jerk(1.5, p));
}

}  // namespace
}  // namespace coop::sim
