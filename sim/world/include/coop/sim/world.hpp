// The Box2D world: arena, box, goal and Khepera IV robots, top-down, zero gravity, fixed step.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "coop/platform/types.hpp"
#include "coop/sim/scenario.hpp"

namespace coop::sim {

struct RobotSnapshot {
  int id = 0;
  Pose2 pose;
  Vec2 velocity;                   ///< metres per second
  double omega_radps = 0.0;
  double left_mps = 0.0, right_mps = 0.0;  ///< actual wheel rim speeds after the ramp
  Rgb8 top_led;
  bool touching_box = false;
  bool trapped = false;            ///< held by a bump
};

struct BoxSnapshot {
  Pose2 pose;
  Vec2 velocity;                   ///< metres per second
  double omega_radps = 0.0;
};

/// Everything a renderer or a metric needs of one instant.
struct WorldSnapshot {
  double time_s = 0.0;
  std::uint64_t step = 0;
  BoxSnapshot box;
  Pose2 goal;
  std::vector<RobotSnapshot> robots;
  bool box_touches_goal = false;
};

class World {
 public:
  /// The scenario is copied: the model is constant, the world state is what changes.
  World(const Scenario& scenario, std::uint64_t seed);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Advances one fixed step of 1 / timing.physics_hz seconds.
  void step();
  double time_s() const;
  double step_s() const;
  const Scenario& scenario() const;

  int robot_count() const;
  /// Robot index (0-based, scenario order) → commanded wheel rim speeds, m/s. The drive ramps
  /// towards them at the speed-profile acceleration and tracks them with a bounded force.
  void set_wheel_speeds(int robot, double left_mps, double right_mps);
  /// The top LED colour the Observer sees.
  void set_top_led(int robot, Rgb8 colour);
  /// Reads the IR ring now (noise drawn from the world's seeded generator).
  IrReadings read_ir(int robot);

  WorldSnapshot snapshot() const;
  /// A hash of the full dynamic state (positions, velocities, drive state, RNG), bit exact.
  std::uint64_t state_hash() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The manual's IR response: distance from the sensor, metres → value 0–1023 (interpolated,
/// no noise, floor baseline beyond range).
double ir_value_at_distance(double distance_m);

}  // namespace coop::sim
