// The Khepera IV backend against the libkhepera test double: initialisation, IR decoding,
// unit conversion, LEDs, camera, battery, and every path to the safe stop.
#include "coop/khepera/khepera_robot.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <thread>

#include "coop/khepera/stop_signal.hpp"
#include "coop/platform/units.hpp"
#include "fake_control.hpp"
#include "fake_faults.hpp"

namespace coop {
namespace khepera {
namespace {

using fake_khepera::calls;
using fake_khepera::calls_starting;
using fake_khepera::Fn;

class KheperaRobotTest : public ::testing::Test {
 protected:
  void SetUp() override { fake_khepera::reset(); }
  Clock clock() {
    return [this] { return now_s; };
  }
  double now_s = 10.0;
};

// The shutdown calls, in order, from the first kh4_set_speed(0,0) on.
std::vector<std::string> shutdown_calls() {
  const std::vector<std::string> all = calls();
  std::vector<std::string> tail;
  bool in = false;
  for (const std::string& c : all) {
    if (c == "kh4_set_speed(0,0)") in = true;
    if (in) tail.push_back(c);
  }
  return tail;
}

const std::vector<std::string> kShutdown = {"kh4_set_speed(0,0)", "kh4_SetMode(0)",
                                            "kh4_SetRGBLeds(0,0,0,0,0,0,0,0,0)", "kb_captureStop()",
                                            "kb_camera_release()"};

TEST_F(KheperaRobotTest, InitOpensDsPicInSpeedProfileModeAndStartsCamera) {
  {
    KheperaRobot robot(KheperaConfig(), clock());
    const std::vector<std::string> c = calls();
    ASSERT_GE(c.size(), 6u);
    EXPECT_EQ(c[0], "kh4_init(0)");
    EXPECT_EQ(c[1], "knet_open(Khepera4:dsPic,0,0,NULL)");
    EXPECT_EQ(c[2], "kh4_SetSpeedProfile(3,0,20,1,1200)");
    EXPECT_EQ(c[3], "kh4_SetMode(2)");  // kh4RegSpeedProfile
    EXPECT_EQ(c[4], "kb_camera_init(192,144)");
    EXPECT_EQ(c[5], "kb_captureStart()");
  }
  EXPECT_EQ(calls().back(), "knet_close(1)");
}

TEST_F(KheperaRobotTest, InitFailuresThrow) {
  fake_khepera::fail(Fn::kh4_init, -1);
  EXPECT_THROW(KheperaRobot(KheperaConfig(), clock()), KheperaError);
  fake_khepera::reset();
  fake_khepera::fail(Fn::knet_open, 1);
  EXPECT_THROW(KheperaRobot(KheperaConfig(), clock()), KheperaError);
  fake_khepera::reset();
  fake_khepera::fail(Fn::kb_camera_init, -4);
  EXPECT_THROW(KheperaRobot(KheperaConfig(), clock()), KheperaError);
  // A camera failure still leaves the robot stopped and the dsPIC closed.
  EXPECT_EQ(calls_starting("kh4_set_speed").back(), "kh4_set_speed(0,0)");
  EXPECT_EQ(calls().back(), "knet_close(1)");
}

TEST(IrDecoding, LittleEndianThroughUnsignedChar) {
  char buf[24];
  for (int i = 0; i < 12; ++i) {
    const int v = i * 90 + 3;  // 3 … 993: low bytes above 127 on several sensors
    buf[2 * i] = static_cast<char>(v & 0xFF);
    buf[2 * i + 1] = static_cast<char>(v >> 8);
  }
  const auto v = decode_ir_buffer(buf);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(v[i], i * 90 + 3) << i;
  buf[0] = static_cast<char>(0xFF);  // 1023 = 0x03FF: a signed char would give 0xFFFF
  buf[1] = 0x03;
  EXPECT_EQ(decode_ir_buffer(buf)[0], 1023);
  buf[0] = static_cast<char>(0x80);
  buf[1] = 0x00;
  EXPECT_EQ(decode_ir_buffer(buf)[0], 128);
}

TEST_F(KheperaRobotTest, IrReadMapsRingAndGround) {
  auto& ir = fake_khepera::script().ir;
  for (int i = 0; i < 12; ++i) {
    const int v = 900 - i * 50 + 100 * (i % 2);  // mixes values with low bytes > 127
    ir[2 * i] = static_cast<unsigned char>(v & 0xFF);
    ir[2 * i + 1] = static_cast<unsigned char>(v >> 8);
  }
  KheperaConfig config;
  config.use_camera = false;
  KheperaRobot robot(config, clock());
  now_s = 12.5;
  const IrReadings r = robot.ir().read();
  for (int i = 0; i < 8; ++i) EXPECT_EQ(r.value[i], 900 - i * 50 + 100 * (i % 2)) << i;
  EXPECT_EQ(r.value[IrReadings::kFront], 850);
  EXPECT_EQ(r.stamp_s, 12.5);
  const auto ground = robot.ground_ir();
  for (int i = 0; i < 4; ++i) EXPECT_EQ(ground[i], 900 - (8 + i) * 50 + 100 * (i % 2)) << i;
}

TEST_F(KheperaRobotTest, WheelSpeedsConvertToLibkheperaUnits) {
  KheperaConfig config;
  config.use_camera = false;
  KheperaRobot robot(config, clock());
  robot.wheels().set_speeds(0.1, -0.05);
  EXPECT_EQ(calls().back(), "kh4_set_speed(147,-74)");  // 0.1 / 0.678181e-3 = 147.45
  robot.wheels().set_speeds(2.0, -2.0);                 // clamped to the closed-loop limit
  EXPECT_EQ(calls().back(), "kh4_set_speed(1200,-1200)");
  EXPECT_EQ(kh4_units_from_mps(0.0), 0);
  EXPECT_NEAR(mps_from_kh4_units(kh4_units_from_mps(0.2)), 0.2, kKh4SpeedUnitMps / 2);
}

TEST_F(KheperaRobotTest, LedsShowMarkerColourIn6Bits) {
  EXPECT_EQ(led_level_from_8bit(0), 0);
  EXPECT_EQ(led_level_from_8bit(255), 63);
  EXPECT_EQ(led_level_from_8bit(128), 32);
  KheperaConfig config;
  config.use_camera = false;
  KheperaRobot robot(config, clock());
  Rgb8 c;
  c.r = 255;
  c.g = 0;
  c.b = 200;
  robot.led().set(c);
  EXPECT_EQ(calls().back(), "kh4_SetRGBLeds(63,0,49,63,0,49,63,0,49)");
}

TEST_F(KheperaRobotTest, CameraDeliversNewFramesAt192x144) {
  KheperaRobot robot(KheperaConfig(), clock());
  EXPECT_EQ(robot.camera_init_code(), 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (robot.camera().latest().seq < 2 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const ImageRgb& img = robot.camera().latest();
  EXPECT_GE(img.seq, 2u);
  EXPECT_EQ(img.width_px, 192);
  EXPECT_EQ(img.height_px, 144);
  ASSERT_EQ(img.rgb.size(), 192u * 144u * 3u);
  EXPECT_EQ(img.rgb[1], 0x40);
}

TEST_F(KheperaRobotTest, CameraAcceptsAdjustedSizes) {
  const unsigned sizes[4][2] = {{0, 0}, {200, 144}, {192, 150}, {200, 150}};
  for (int code = 1; code <= 3; ++code) {
    fake_khepera::reset();
    fake_khepera::fail(Fn::kb_camera_init, code);
    fake_khepera::script().camera_width = sizes[code][0];
    fake_khepera::script().camera_height = sizes[code][1];
    KheperaRobot robot(KheperaConfig(), clock());
    EXPECT_EQ(robot.camera_init_code(), code);
    const ImageRgb& img = robot.camera().latest();
    EXPECT_EQ(img.width_px, static_cast<int>(sizes[code][0])) << code;
    EXPECT_EQ(img.height_px, static_cast<int>(sizes[code][1])) << code;
    EXPECT_EQ(img.rgb.size(), std::size_t(sizes[code][0]) * sizes[code][1] * 3) << code;
  }
}

TEST_F(KheperaRobotTest, BatteryDecodes) {
  auto& b = fake_khepera::script().battery;
  b = {0x01, 0xE8, 0x03, 80, 0x00, 0xF0, 0, 0, 0x00, 0x19, 0x9A, 0x01};
  KheperaConfig config;
  config.use_camera = false;
  KheperaRobot robot(config, clock());
  BatteryStatus s;
  ASSERT_TRUE(robot.read_battery(&s));
  EXPECT_NEAR(s.remaining_mah, 1000 * 1.6, 1e-9);
  EXPECT_EQ(s.remaining_percent, 80);
  EXPECT_NEAR(s.current_a, -4096 * 0.07813e-3, 1e-12);  // 0xF000 is negative
  EXPECT_NEAR(s.temperature_c, 0x1900 * 0.003906, 1e-9);
  EXPECT_NEAR(s.voltage_v, 0x019A * 9.76e-3, 1e-9);
}

TEST_F(KheperaRobotTest, NormalExitRunsShutdownInOrder) {
  { KheperaRobot robot(KheperaConfig(), clock()); }
  std::vector<std::string> tail = shutdown_calls();
  ASSERT_EQ(tail.size(), kShutdown.size() + 1);
  EXPECT_EQ(std::vector<std::string>(tail.begin(), tail.end() - 1), kShutdown);
  EXPECT_EQ(tail.back(), "knet_close(1)");
}

TEST_F(KheperaRobotTest, ExceptionUnwindingStopsTheRobot) {
  try {
    KheperaRobot robot(KheperaConfig(), clock());
    robot.wheels().set_speeds(0.1, 0.1);
    throw std::runtime_error("behaviour failed");
  } catch (const std::runtime_error&) {
  }
  std::vector<std::string> tail = shutdown_calls();
  ASSERT_GE(tail.size(), kShutdown.size());
  EXPECT_EQ(std::vector<std::string>(tail.begin(), tail.begin() + 5), kShutdown);
}

TEST_F(KheperaRobotTest, WatchdogTripsAfter200msWithoutATick) {
  KheperaRobot robot(KheperaConfig(), clock());
  robot.control_tick(10.0);
  robot.wheels().set_speeds(0.1, 0.1);
  EXPECT_FALSE(robot.service_watchdog(10.1));
  robot.control_tick(10.15);
  EXPECT_FALSE(robot.service_watchdog(10.35));  // 200 ms exactly: still fine
  EXPECT_FALSE(robot.stopped());
  EXPECT_TRUE(robot.service_watchdog(10.36));
  EXPECT_TRUE(robot.stopped());
  EXPECT_TRUE(robot.watchdog_tripped());
  EXPECT_EQ(shutdown_calls(), kShutdown);
  // Latched: later commands do not move the wheels or light the LEDs again.
  robot.control_tick(10.4);
  robot.wheels().set_speeds(0.2, 0.2);
  robot.led().set(Rgb8{255, 255, 255});
  EXPECT_EQ(shutdown_calls(), kShutdown);
}

TEST_F(KheperaRobotTest, WatchdogThreadTripsOnItsOwnClock) {
  KheperaConfig config;
  config.use_camera = false;
  std::atomic<double> t{0.0};
  KheperaRobot robot(config, [&t] { return t.load(); });
  robot.start_watchdog_thread(0.001);
  t = 0.5;  // no tick for 500 ms of the injected clock
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!robot.stopped() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_TRUE(robot.watchdog_tripped());
  EXPECT_EQ(calls_starting("kh4_SetMode").back(), "kh4_SetMode(0)");
}

TEST_F(KheperaRobotTest, SigtermSetsTheFlagTheLoopStopsOn) {
  clear_stop_request();
  install_stop_handlers();
  KheperaRobot robot(KheperaConfig(), clock());
  int ticks = 0;
  for (; ticks < 100 && !stop_requested(); ++ticks) {
    robot.control_tick(now_s);
    robot.wheels().set_speeds(0.05, 0.05);
    if (ticks == 3) ::raise(SIGTERM);
  }
  EXPECT_TRUE(stop_requested());
  EXPECT_EQ(ticks, 4);
  robot.safe_stop();
  EXPECT_EQ(shutdown_calls(), kShutdown);
  robot.safe_stop();  // idempotent
  EXPECT_EQ(shutdown_calls(), kShutdown);
  clear_stop_request();
  ::raise(SIGINT);
  EXPECT_TRUE(stop_requested());
  clear_stop_request();
}

}  // namespace
}  // namespace khepera
}  // namespace coop
