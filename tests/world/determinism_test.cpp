// Same scenario and seed → the same state, bit for bit; another seed → another state.
#include <gtest/gtest.h>

#include <cmath>

#include "world_test_util.hpp"

namespace coop::sim {
namespace {

using namespace testing;

/// Two noisy robots weaving behind the box over a patchy floor with a bump, reading IR.
Scenario busy_scenario() {
  Scenario s = quiet_arena();
  s.robot_model.wheel_speed_noise_frac = 0.02;
  s.robot_model.ir_noise_sd = 6.0;
  s.box.pose = Pose2{1.5, 1.0, 0.2};
  s.floor.patches.push_back({Rect{1.0, 1.2, 2.0, 1.8}, 0.2});
  s.floor.bumps.push_back(Bump{Vec2{0.6, 2.2}, 0.03, 2.0});
  s.robots.push_back({0, docked_pose(s, 0.2), {}});
  s.robots.push_back({1, docked_pose(s, -0.2), {}});
  return s;
}

std::uint64_t run_hash(std::uint64_t seed, double seconds) {
  World w(busy_scenario(), seed);
  const long n = std::lround(seconds / w.step_s());
  for (long i = 0; i < n; ++i) {
    const double t = w.time_s();
    // Push, then wander: speeds that vary with time and with what the IR sees.
    for (int r = 0; r < w.robot_count(); ++r) {
      const IrReadings ir = w.read_ir(r);
      const double turn = ir.value[IrReadings::kFront] > 600 ? 0.05 : 0.0;
      const double base = t < 30 ? 0.1 : 0.08 * std::sin(0.3 * t + r);
      w.set_wheel_speeds(r, base - turn, base + turn + 0.01 * r);
    }
    w.step();
  }
  return w.state_hash();
}

TEST(Determinism, SameSeedSameHashAfterSixtySeconds) {
  const std::uint64_t a = run_hash(42, 60.0), b = run_hash(42, 60.0);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, run_hash(43, 60.0));
}

// Golden value for the reference platform (Debian 12 x86-64, libbox2d 2.4.1, -ffp-contract=off):
// another compiler, libm or Box2D build may round differently, so ctest registers it (label
// reference-platform) only where COOP_REFERENCE_TESTS is ON, by default on that platform only
// (README, "Tests"). A deliberate change to the physics changes it: run this test, check the
// physics tests still pass, and paste the new value with the reason in the commit message.
TEST(Determinism, ReferencePlatformGoldenHash) {
  EXPECT_EQ(run_hash(42, 60.0), 0xa01a43be7e8fd249ull);
}

TEST(Determinism, HashCoversTheState) {
  World a(busy_scenario(), 1), b(busy_scenario(), 1);
  EXPECT_EQ(a.state_hash(), b.state_hash());
  a.set_wheel_speeds(0, 0.1, 0.1);
  EXPECT_NE(a.state_hash(), b.state_hash());  // a command is state
  b.set_wheel_speeds(0, 0.1, 0.1);
  a.step();
  b.step();
  EXPECT_EQ(a.state_hash(), b.state_hash());
  a.read_ir(0);
  EXPECT_NE(a.state_hash(), b.state_hash());  // so is the sensor noise generator
}

}  // namespace
}  // namespace coop::sim
