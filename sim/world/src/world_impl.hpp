// The World's internals, shared by its source files (not a public header).
#pragma once

#include <box2d/b2_distance.h>
#include <box2d/box2d.h>

#include <cstdint>
#include <vector>

#include "coop/platform/units.hpp"  // kKh4MaxSpeedMps, the command clamp
#include "coop/sim/world.hpp"
#include "rng.hpp"

namespace coop::sim {

namespace detail {

constexpr double kGravity_mps2 = 9.81;
/// Box2D rounds every polygon by this skin; shapes are built smaller by it so that their
/// collision surfaces sit where the scenario says (ray casts see the outlines instead).
constexpr double kSkin_m = b2_polygonRadius;
/// Per step, the share of the proportional wheel force added to the integral (load take-up in
/// about 1 / gain steps).
constexpr double kDriveIntegralGain = 0.2;
/// A trapped robot escapes only if its drive reverses within this time (a jerk).
constexpr double kJerkWindow_s = 0.5;
/// After escaping, a robot ignores that bump for this long (time to drive off it).
constexpr double kBumpImmunity_s = 2.0;
/// The hold of a trapped robot: far above anything the drive can apply.
constexpr double kTrapHoldForce_n = 50.0;
constexpr double kTrapHoldTorque_nm = 5.0;
/// Friction anchors over the box footprint (along × across the long axis).
constexpr int kAnchorsAlong = 6;
constexpr int kAnchorsAcross = 1;
/// IR: rays per sensor over its cone, and the longest distance a sensor reports.
constexpr int kIrRaysPerSensor = 3;
constexpr double kIrMaxRange_m = 0.25;

/// One point of the box's floor contact: a friction joint to the ground with its share of the
/// normal force; its limit follows the friction map under it.
struct Anchor {
  b2Vec2 local;         ///< box frame, metres
  double normal_n = 0;  ///< share of m·g
  b2FrictionJoint* joint = nullptr;
};

struct RobotState {
  int id = 0;
  b2Body* body = nullptr;
  double cmd_l = 0, cmd_r = 0;            ///< commanded rim speeds, m/s
  double ramp_l = 0, ramp_r = 0;          ///< after the speed-profile ramp, m/s
  double noise_l = 0, noise_r = 0;        ///< relative wheel-speed error (correlated noise)
  double wheel_l = 0, wheel_r = 0;        ///< actual rim speeds the drive tracks, m/s
  double integral_l = 0, integral_r = 0;  ///< integral part of the wheel force, newtons
  Rgb8 led;
  // Bumps.
  bool trapped = false;
  b2Joint* hold = nullptr;
  int trap_bump = -1;
  std::vector<double> immune_until_s;        ///< per bump
  int strong_sign_l = 0, strong_sign_r = 0;  ///< drive force signs of the last strong effort
  double strong_time_s = -1e9;
};

}  // namespace detail

struct World::Impl {
  explicit Impl(const Scenario& s, std::uint64_t seed);

  // build.cpp
  /// Stores the true (sharp-cornered) outline of a polygon fixture; returns its user-data tag.
  std::uintptr_t add_outline(double hx, double hy, double cx, double cy);
  void build_walls();
  void build_box();
  void build_goal();
  void build_robots();

  // drive.cpp
  void drive_robot(detail::RobotState& r);
  void check_jerk(detail::RobotState& r, double f_l, double f_r);
  void update_bumps(detail::RobotState& r);
  void update_box_friction();
  double floor_mu_at(const b2Vec2& p) const;

  // ir.cpp
  void init_ir_rays();
  double ray_distance(b2Fixture* f, const b2Vec2& origin,
                      const b2Vec2 (&ends)[detail::kIrRaysPerSensor]) const;
  IrReadings read_ir(const detail::RobotState& r);

  bool box_touches_goal() const;

  Scenario sc;
  double dt = 0.01;
  std::uint64_t steps = 0;
  b2World world{b2Vec2(0.0f, 0.0f)};
  b2Body* ground = nullptr;
  b2Body* box = nullptr;
  b2Body* goal = nullptr;  ///< null if the goal is not solid
  b2PolygonShape goal_shape;
  b2Transform goal_xf;
  std::vector<detail::Anchor> anchors;
  /// True outlines of the polygon fixtures (body frame), which the IR sees: the fixtures
  /// themselves are one skin smaller with rounded corners.
  std::vector<b2PolygonShape> outlines;
  std::vector<detail::RobotState> robots;
  /// IR sensor origins and ray directions in the robot frame; scratch list of nearby fixtures.
  b2Vec2 ir_origins[IrReadings::kCount];
  b2Vec2 ir_dirs[IrReadings::kCount][detail::kIrRaysPerSensor];
  std::vector<b2Fixture*> ir_candidates;
  detail::Rng drive_rng;  ///< wheel noise
  detail::Rng ir_rng;     ///< sensor noise: reading the IR never changes the physics
};

}  // namespace coop::sim
