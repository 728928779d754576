// Differential drive against the unicycle model, and the speed-profile ramp.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "world_test_util.hpp"

namespace coop::sim {
namespace {

using namespace testing;

constexpr double kAxle_m = 0.1054;

/// One robot in the middle of an empty arena, heading +y.
World lone_robot_world(std::uint64_t seed = 1) {
  Scenario s = quiet_arena();
  s.robots.push_back(robot_at(0, 1.5, 1.0, kPi / 2));
  return World(s, seed);
}

/// Drives long enough for the ramp to settle, then compares `seconds` more of motion with the
/// exact unicycle solution from the settled pose. Returns the position error / path length.
struct UnicycleCheck {
  double position_error_frac;
  double heading_error_frac;
  double omega_radps;
};

UnicycleCheck check_unicycle(double v_l, double v_r, double seconds) {
  World w = lone_robot_world();
  w.set_wheel_speeds(0, v_l, v_r);
  run(w, 2.0);  // the ramp needs at most 0.1 m/s / 0.2 m/s² = 0.5 s here
  const Pose2 p0 = w.snapshot().robots[0].pose;
  run(w, seconds);
  const RobotSnapshot end = w.snapshot().robots[0];
  const double v = (v_l + v_r) / 2, omega = (v_r - v_l) / kAxle_m;
  Pose2 expect = p0;
  if (std::abs(omega) < 1e-12) {
    expect.x += v * seconds * std::cos(p0.theta);
    expect.y += v * seconds * std::sin(p0.theta);
  } else {
    const double r = v / omega, th1 = p0.theta + omega * seconds;
    expect.x += r * (std::sin(th1) - std::sin(p0.theta));
    expect.y -= r * (std::cos(th1) - std::cos(p0.theta));
    expect.theta = th1;
  }
  const double path = std::abs(v) * seconds + std::abs(omega) * seconds * kAxle_m / 2;
  const double turned = std::remainder(end.pose.theta - p0.theta, 2 * kPi);
  const double turned_expect = std::remainder(omega * seconds, 2 * kPi);
  return {distance(end.pose, expect) / path,
          std::abs(omega) > 0 ? std::abs(turned - turned_expect) / std::abs(omega * seconds) : 0.0,
          end.omega_radps};
}

TEST(Drive, StraightLineMatchesUnicycle) {
  const UnicycleCheck c = check_unicycle(0.1, 0.1, 5.0);
  EXPECT_LT(c.position_error_frac, 0.02);
  EXPECT_NEAR(c.omega_radps, 0.0, 1e-3);
}

TEST(Drive, SpinInPlaceMatchesUnicycle) {
  World w = lone_robot_world();
  w.set_wheel_speeds(0, -0.05, 0.05);
  run(w, 1.0);
  const Pose2 p0 = w.snapshot().robots[0].pose;
  double turned = 0.0, last = p0.theta;
  for (int i = 0; i < 300; ++i) {  // 3 s: unwrap the heading as it goes round
    w.step();
    const double th = w.snapshot().robots[0].pose.theta;
    turned += std::remainder(th - last, 2 * kPi);
    last = th;
  }
  const double omega = 0.1 / kAxle_m;
  EXPECT_NEAR(turned, omega * 3.0, 0.02 * omega * 3.0);
  EXPECT_NEAR(w.snapshot().robots[0].omega_radps, omega, 0.02 * omega);
  EXPECT_LT(distance(w.snapshot().robots[0].pose, p0), 1e-3);  // the centre stays put
}

TEST(Drive, ArcMatchesUnicycle) {
  const UnicycleCheck c = check_unicycle(0.05, 0.1, 4.0);
  EXPECT_LT(c.position_error_frac, 0.02);
  EXPECT_LT(c.heading_error_frac, 0.02);
  EXPECT_NEAR(c.omega_radps, 0.05 / kAxle_m, 0.02 * 0.05 / kAxle_m);
}

TEST(Drive, ReverseArcMatchesUnicycle) {
  const UnicycleCheck c = check_unicycle(-0.08, -0.02, 4.0);
  EXPECT_LT(c.position_error_frac, 0.02);
  EXPECT_LT(c.heading_error_frac, 0.02);
}

TEST(Drive, RampFollowsSpeedProfile) {
  World w = lone_robot_world();
  const double accel = w.scenario().robot_model.accel_limit_mps2;
  ASSERT_DOUBLE_EQ(accel, 0.20);
  w.set_wheel_speeds(0, 0.1, 0.1);
  for (int i = 1; i <= 80; ++i) {
    w.step();
    const double t = w.time_s();
    const double expect = std::min(accel * t, 0.1);
    const RobotSnapshot r = w.snapshot().robots[0];
    EXPECT_NEAR(r.left_mps, expect, 1e-9) << "t = " << t;
    EXPECT_NEAR(r.right_mps, expect, 1e-9) << "t = " << t;
    // The body follows the profile (forward speed along +y).
    EXPECT_NEAR(r.velocity.y, expect, 0.02 * 0.1 + 1e-4) << "t = " << t;
  }
  // Decelerating ramps the same way.
  w.set_wheel_speeds(0, 0.0, 0.0);
  run(w, 0.25);
  EXPECT_NEAR(w.snapshot().robots[0].left_mps, 0.05, 1e-9);
  EXPECT_NEAR(w.snapshot().robots[0].velocity.y, 0.05, 0.002);
}

TEST(Drive, WheelNoiseIsSeededAndBounded) {
  Scenario s = quiet_arena();
  s.robot_model.wheel_speed_noise_frac = 0.02;
  s.robots.push_back(robot_at(0, 1.5, 0.5, kPi / 2));
  World a(s, 7), b(s, 7), c(s, 8);
  for (World* w : {&a, &b, &c}) {
    w->set_wheel_speeds(0, 0.1, 0.1);
    run(*w, 10.0);
  }
  const Pose2 pa = a.snapshot().robots[0].pose, pb = b.snapshot().robots[0].pose;
  const Pose2 pc = c.snapshot().robots[0].pose;
  EXPECT_EQ(pa.x, pb.x);
  EXPECT_EQ(pa.y, pb.y);
  EXPECT_NE(pa.x, pc.x);
  // 2 % speed noise: the distance driven stays within a few per cent of 0.975 m.
  EXPECT_NEAR(pa.y - 0.5, 0.975, 0.05 * 0.975);
}

// The drift's correlation time sets how far a straight run turns off: its heading variance
// grows with tau (for runs much longer than tau), so 10× tau is about 3× the spread.
TEST(Drive, SlowerWheelDriftTurnsStraightRunsFurtherOff) {
  auto heading_sd = [](double tau_s) {
    double sum2 = 0.0;
    const int runs = 20;
    for (int seed = 1; seed <= runs; ++seed) {
      Scenario s = quiet_arena();
      s.robot_model.wheel_speed_noise_frac = 0.05;
      s.robot_model.wheel_speed_noise_tau_s = tau_s;
      s.robots.push_back(robot_at(0, 1.5, 0.5, kPi / 2));
      World w(s, static_cast<std::uint64_t>(seed));
      w.set_wheel_speeds(0, 0.05, 0.05);
      run(w, 20.0);
      const double off = w.snapshot().robots[0].pose.theta - kPi / 2;
      sum2 += off * off;
    }
    return std::sqrt(sum2 / runs);
  };
  const double fast = heading_sd(0.5), slow = heading_sd(5.0);
  EXPECT_GT(fast, 0.0);
  EXPECT_GT(slow, 2.0 * fast);
}

TEST(Drive, CommandsAreClampedToTheKheperaMaximum) {
  World w = lone_robot_world();
  w.set_wheel_speeds(0, 5.0, 5.0);
  run(w, 6.0);
  // The Khepera IV closed-loop limit: 1200 libkhepera units of 0.678181 mm/s (docs/khepera4.md).
  EXPECT_NEAR(w.snapshot().robots[0].left_mps, 1200 * 0.678181e-3, 1e-9);
  EXPECT_THROW(w.set_wheel_speeds(1, 0.0, 0.0), std::out_of_range);
}

TEST(World, RejectsANonPhysicalModel) {
  Scenario s = quiet_arena();
  s.box.mass_kg = 0.0;
  EXPECT_THROW(World(s, 1), std::invalid_argument);
  s = quiet_arena();
  s.timing.physics_hz = -100.0;
  EXPECT_THROW(World(s, 1), std::invalid_argument);
}

}  // namespace
}  // namespace coop::sim
