// The shared backend suite on the robot-side backends: MockRobot and KheperaRobot on the
// libkhepera test double (C++14; also run under qemu-arm by tools/cross-test.sh).
#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "backend_suite.hpp"
#include "coop/khepera/khepera_robot.hpp"
#include "coop/mock/mock_robot.hpp"
#include "fake_control.hpp"
#include "fake_faults.hpp"

namespace coop {
namespace backend_suite {
namespace {

// Scripted IR for backends without geometry: the sensor at `index` reads near (900), the rest
// the floor (100). What the suite checks for them is that the index survives the backend.
int scripted_ir(int sensor, int obstacle_index) {
  return sensor == obstacle_index ? 900 : 100;
}

class MockHarness : public NoStop {
 public:
  static const char* name() { return "MockRobot"; }
  static constexpr bool kHasMotion = true;
  static constexpr bool kScriptedIr = true;

  MockHarness() {
    mock::Kinematics k;
    k.x_m = 1.0;
    k.y_m = 1.0;
    mock_.enable_kinematics(k);
  }
  Robot robot() { return mock_.robot(); }
  double now_s() { return now_s_; }
  void advance(double dt_s) {
    now_s_ += dt_s;
    mock_.advance(dt_s, now_s_);
  }
  // The mock records metres per second unquantised; the units are what kh4_set_speed would get.
  WheelUnits wheel_units() {
    WheelUnits u;
    u.left = kh4_units_from_mps(mock_.wheels().left_mps);
    u.right = kh4_units_from_mps(mock_.wheels().right_mps);
    return u;
  }
  double forward_m() { return mock_.kinematics().x_m - 1.0; }  // started facing +x
  void put_obstacle_at(int index) {
    for (int i = 0; i < IrReadings::kCount; ++i) mock_.set_ir(i, scripted_ir(i, index));
  }
  // The mock's stamps are what the test scripts: here, the harness clock.
  void new_frame() {
    advance(0.1);
    ImageRgb f = mock::solid_frame(192, 144, Rgb8{10, 20, 30});
    f.stamp_s = now_s_;
    mock_.set_frame(f);
  }
  Rgb8 led_seen() { return mock_.led(); }

 private:
  mock::MockRobot mock_{1};
  double now_s_ = 5.0;
};

// KheperaRobot on the test double, with an injected clock; the double's call log is the
// "hardware" we observe.
class KheperaHarness {
 public:
  static const char* name() { return "KheperaRobot"; }
  static constexpr bool kHasMotion = false;
  static constexpr bool kScriptedIr = true;
  static constexpr bool kHasSafeStop = true;
  static constexpr bool kHasWatchdog = true;

  KheperaHarness() : robot_(khepera::KheperaConfig(), clock()) { robot_.control_tick(now_s()); }
  ~KheperaHarness() { robot_.safe_stop(); }
  Robot robot() { return robot_.view(1, nullptr, nullptr); }
  double now_s() { return now_s_.load(); }
  void advance(double dt_s) { now_s_ = now_s_.load() + dt_s; }
  WheelUnits wheel_units() {
    WheelUnits u;
    const auto c = fake_khepera::calls_starting("kh4_set_speed(");
    if (!c.empty()) std::sscanf(c.back().c_str(), "kh4_set_speed(%d,%d)", &u.left, &u.right);
    return u;
  }
  double forward_m() { return 0.0; }
  // kh4_proximity_ir's buffer order is K-Team's sensor order: index i = sensor i of
  // docs/physics.md.
  void put_obstacle_at(int index) {
    auto& ir = fake_khepera::script().ir;
    for (int i = 0; i < 12; ++i) {
      const int v = i < IrReadings::kCount ? scripted_ir(i, index) : 500;
      ir[2 * i] = static_cast<unsigned char>(v & 0xFF);
      ir[2 * i + 1] = static_cast<unsigned char>(v >> 8);
    }
  }
  // The capture thread delivers frames on its own; time moves on, then wait for a newer one.
  void new_frame() {
    const std::uint32_t seq = robot_.camera().latest().seq;
    advance(0.2);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (robot_.camera().latest().seq == seq && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  // The LEDs take 6 bits: scale back to 8 for the comparison.
  Rgb8 led_seen() {
    int v[9] = {0};
    const auto c = fake_khepera::calls_starting("kh4_SetRGBLeds(");
    if (!c.empty()) {
      std::sscanf(c.back().c_str(), "kh4_SetRGBLeds(%d,%d,%d,%d,%d,%d,%d,%d,%d)", &v[0], &v[1],
                  &v[2], &v[3], &v[4], &v[5], &v[6], &v[7], &v[8]);
    }
    const auto to8 = [](int six) { return static_cast<std::uint8_t>((six * 255 + 31) / 63); };
    return Rgb8{to8(v[0]), to8(v[1]), to8(v[2])};
  }
  void safe_stop() { robot_.safe_stop(); }
  void control_tick(double t) { robot_.control_tick(t); }
  bool service_watchdog(double t) { return robot_.service_watchdog(t); }

 private:
  khepera::Clock clock() {
    return [this] { return now_s_.load(); };
  }
  struct FreshDouble {
    FreshDouble() { fake_khepera::reset(); }
  } fresh_;  // before the robot: its start-up calls go to a clean log
  std::atomic<double> now_s_{5.0};
  khepera::KheperaRobot robot_;
};

using RobotSideBackends = ::testing::Types<MockHarness, KheperaHarness>;
INSTANTIATE_TYPED_TEST_SUITE_P(RobotSide, BackendSuite, RobotSideBackends);

}  // namespace
}  // namespace backend_suite
}  // namespace coop
