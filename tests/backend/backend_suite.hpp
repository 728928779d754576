// The one backend test suite: every backend behind platform/include/coop/platform/robot.hpp
// passes it (SimRobot, MockRobot, KheperaRobot on the libkhepera test double). C++14.
//
// A harness H wraps one backend and says how to observe it from outside:
//   H::name(); H::kHasMotion (its wheels move a robot we can watch); H::kHasSafeStop and
//   H::kHasWatchdog (the 200 ms watchdog); H::kScriptedIr (its IR values are put in by the
//   harness per index rather than measured from geometry).
//   Robot robot();  double now_s();  void advance(double dt_s);
//   WheelUnits wheel_units();          // the last command as kh4_set_speed got / would get it
//   double forward_m();                // travel along the start heading since the start
//   void put_obstacle_at(int index);   // something near, straight out from IR sensor `index`
//   void new_frame();                  // time passes until the camera has a newer frame
//   Rgb8 led_seen();                   // the top LED colour as the device shows it, 8 bits
//   void safe_stop();  void control_tick(double);  bool service_watchdog(double);
// A test a backend cannot pass is skipped with the documented difference as its message.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "coop/platform/robot.hpp"
#include "coop/platform/units.hpp"

namespace coop {
namespace backend_suite {

struct WheelUnits {
  int left = 0, right = 0;
};

/// K-Team's manual (docs/physics.md, "IR ring"): IR sensor i looks out at this angle, CCW from
/// forward (0 back-left +135° … 7 back).
inline double ir_sensor_angle_rad(int index) {
  static const double deg[IrReadings::kCount] = {135, 90, 45, 0, -45, -90, -135, 180};
  return deg[index] * 3.14159265358979323846 / 180.0;
}

template <typename H>
class BackendSuite : public ::testing::Test {
 protected:
  H h;
};
TYPED_TEST_SUITE_P(BackendSuite);

TYPED_TEST_P(BackendSuite, WheelSpeedsAreMetresPerSecondSentAsLibkheperaUnits) {
  Robot r = this->h.robot();
  r.wheels->set_speeds(0.1, -0.05);
  EXPECT_EQ(this->h.wheel_units().left, 147);  // 0.1 / 0.678181e-3 = 147.45
  EXPECT_EQ(this->h.wheel_units().right, -74);
  r.wheels->set_speeds(2.0, -2.0);  // beyond the closed-loop limit
  EXPECT_EQ(this->h.wheel_units().left, kKh4MaxSpeedUnits);
  EXPECT_EQ(this->h.wheel_units().right, -kKh4MaxSpeedUnits);
}

TYPED_TEST_P(BackendSuite, PositiveSpeedsDriveForward) {
  if (!TypeParam::kHasMotion) {
    GTEST_SKIP() << TypeParam::name() << ": no motion to watch; positive kh4 units are forward "
                 << "by K-Team's convention (checked by the units test)";
  }
  Robot r = this->h.robot();
  for (int i = 0; i < 100; ++i) {  // 1 s at 0.1 m/s, fed each 10 ms like a control loop
    r.wheels->set_speeds(0.1, 0.1);
    this->h.advance(0.01);
  }
  // 0.1 m at once, or about 0.075 m after the 0.2 m/s² speed-profile ramp.
  EXPECT_GT(this->h.forward_m(), 0.05);
  EXPECT_LT(this->h.forward_m(), 0.11);
}

TYPED_TEST_P(BackendSuite, IrIndexMatchesTheSensorAngle) {
  for (int i = 0; i < IrReadings::kCount; ++i) {
    this->h.put_obstacle_at(i);
    const IrReadings ir = this->h.robot().ir->read();
    int best = 0;
    for (int k = 1; k < IrReadings::kCount; ++k) {
      if (ir.value[k] > ir.value[best]) best = k;
    }
    EXPECT_EQ(best, i) << TypeParam::name() << ": obstacle at "
                       << ir_sensor_angle_rad(i) * 180.0 / 3.14159265358979323846 << " deg";
    const int opposite = (i + 4) % IrReadings::kCount;
    EXPECT_GT(ir.value[i], ir.value[opposite] + 100) << i;
    for (int k = 0; k < IrReadings::kCount; ++k) {
      EXPECT_GT(ir.value[k], 0) << "the floor always reflects: sensor " << k;
      EXPECT_LE(ir.value[k], 1023) << k;
    }
  }
}

TYPED_TEST_P(BackendSuite, CameraFramesCountUpWithStampsOnTheRobotClock) {
  Camera& cam = *this->h.robot().camera;
  this->h.new_frame();
  std::uint32_t seq = cam.latest().seq;
  double stamp = cam.latest().stamp_s;
  EXPECT_GE(seq, 1u);
  for (int n = 0; n < 3; ++n) {
    this->h.new_frame();
    const ImageRgb& f = cam.latest();
    EXPECT_GT(f.seq, seq);
    EXPECT_GE(f.stamp_s, stamp);
    EXPECT_LE(f.stamp_s, this->h.now_s());
    EXPECT_EQ(f.width_px, 192);
    EXPECT_EQ(f.height_px, 144);
    EXPECT_EQ(f.rgb.size(), 192u * 144u * 3u);
    seq = f.seq;
    stamp = f.stamp_s;
  }
  EXPECT_GT(stamp, 0.0);
}

TYPED_TEST_P(BackendSuite, TopLedShowsTheColour) {
  const Rgb8 colours[] = {{255, 0, 200}, {40, 40, 255}, {0, 0, 0}};
  for (const Rgb8& c : colours) {
    this->h.robot().led->set(c);
    const Rgb8 seen = this->h.led_seen();
    // Within the Khepera's 6-bit LED step (255 / 63 ≈ 4); exact elsewhere.
    EXPECT_LE(std::abs(seen.r - c.r), 4) << TypeParam::name();
    EXPECT_LE(std::abs(seen.g - c.g), 4) << TypeParam::name();
    EXPECT_LE(std::abs(seen.b - c.b), 4) << TypeParam::name();
  }
}

TYPED_TEST_P(BackendSuite, SafeStopZeroesTheWheelsAndLatches) {
  if (!TypeParam::kHasSafeStop) {
    GTEST_SKIP() << TypeParam::name() << ": no safe stop; a simulated or mock robot stops when "
                 << "its owner stops ticking it";
  }
  Robot r = this->h.robot();
  r.wheels->set_speeds(0.2, 0.2);
  this->h.safe_stop();
  EXPECT_EQ(this->h.wheel_units().left, 0);
  EXPECT_EQ(this->h.wheel_units().right, 0);
  r.wheels->set_speeds(0.2, 0.2);  // ignored once stopped
  EXPECT_EQ(this->h.wheel_units().left, 0);
  EXPECT_EQ(this->h.led_seen().b, 0);
}

TYPED_TEST_P(BackendSuite, WatchdogStopsAfter200msWithoutATick) {
  if (!TypeParam::kHasWatchdog) {
    GTEST_SKIP() << TypeParam::name() << ": no watchdog; its time only moves when it is ticked";
  }
  Robot r = this->h.robot();
  const double t = this->h.now_s();
  this->h.control_tick(t);
  r.wheels->set_speeds(0.2, 0.2);
  EXPECT_FALSE(this->h.service_watchdog(t + 0.19));
  EXPECT_EQ(this->h.wheel_units().left, 295);
  EXPECT_TRUE(this->h.service_watchdog(t + 0.21));
  EXPECT_EQ(this->h.wheel_units().left, 0);
}

REGISTER_TYPED_TEST_SUITE_P(BackendSuite, WheelSpeedsAreMetresPerSecondSentAsLibkheperaUnits,
                            PositiveSpeedsDriveForward, IrIndexMatchesTheSensorAngle,
                            CameraFramesCountUpWithStampsOnTheRobotClock, TopLedShowsTheColour,
                            SafeStopZeroesTheWheelsAndLatches, WatchdogStopsAfter200msWithoutATick);

/// Harness defaults for what a backend does not have.
struct NoStop {
  static constexpr bool kHasSafeStop = false;
  static constexpr bool kHasWatchdog = false;
  void safe_stop() {}
  void control_tick(double) {}
  bool service_watchdog(double) { return false; }
};

}  // namespace backend_suite
}  // namespace coop
