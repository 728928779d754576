// Scenarios built in code for the world tests (defaults from scenario.hpp, no loader).
#pragma once

#include <cmath>

#include "coop/platform/math.hpp"
#include "coop/sim/scenario.hpp"
#include "coop/sim/world.hpp"

namespace coop::sim::testing {

/// A 3 × 3 m walled arena, noise off, the box and goal parked in far corners out of the way.
inline Scenario quiet_arena() {
  Scenario s;
  s.arena.width_m = 3.0;
  s.arena.length_m = 3.0;
  s.arena.walls = true;
  s.robot_model.wheel_speed_noise_frac = 0.0;
  s.robot_model.ir_noise_sd = 0.0;
  s.box.pose = Pose2{2.4, 2.8, 0.0};
  s.goal.pose = Pose2{0.2, 2.8, 0.0};
  return s;
}

inline RobotConfig robot_at(int id, double x, double y, double theta) {
  RobotConfig r;
  r.id = id;
  r.pose = Pose2{x, y, theta};
  return r;
}

/// A robot pose docked against the box's −y long face (box frame), `along_m` from its centre,
/// facing +y, with `gap_m` between the surfaces.
inline Pose2 docked_pose(const Scenario& s, double along_m, double gap_m = 0.002) {
  const Pose2& b = s.box.pose;
  const double back = s.box.width_m / 2 + s.robot_model.body_radius_m + gap_m;
  const double c = std::cos(b.theta), sn = std::sin(b.theta);
  return Pose2{b.x + c * along_m + sn * back, b.y + sn * along_m - c * back, b.theta + kPi / 2};
}

inline void run(World& w, double seconds) {
  const long n = std::lround(seconds / w.step_s());
  for (long i = 0; i < n; ++i) w.step();
}

inline double distance(const Pose2& a, const Pose2& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

}  // namespace coop::sim::testing
