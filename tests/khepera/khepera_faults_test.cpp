// The Khepera IV backend when libkhepera fails as the real 2.1 does: positive I2C codes, −1 from
// kh4_init, −errno from kb_camera_init, a kb_frameRead that blocks for a while or forever.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "coop/khepera/khepera_robot.hpp"
#include "fake_control.hpp"
#include "fake_faults.hpp"

namespace coop {
namespace khepera {
namespace {

using fake_khepera::calls_starting;
using fake_khepera::Fn;
using fake_khepera::kForever;
using fake_khepera::kI2cReceiveError;
using fake_khepera::kI2cSendError;

// Polls `done` for up to 10 s of wall time: the mechanism under test decides, not the timing.
template <typename Pred>
bool eventually(Pred done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

class KheperaFaultTest : public ::testing::Test {
 protected:
  void SetUp() override { fake_khepera::reset(); }
  void TearDown() override {
    fake_khepera::release_blocked_reads();  // lets a thread left behind finish
    eventually([] { return fake_khepera::blocked_reads() == 0; });
    fake_khepera::reset();
  }
  Clock clock() {
    return [this] { return now_s.load(); };
  }
  LogSink sink() {
    return [this](const std::string& line) {
      std::lock_guard<std::mutex> lock(log_mutex);
      log.push_back(line);
    };
  }
  bool logged(const std::string& part) {
    std::lock_guard<std::mutex> lock(log_mutex);
    for (const std::string& l : log) {
      if (l.find(part) != std::string::npos) return true;
    }
    return false;
  }
  static KheperaConfig no_camera() {
    KheperaConfig c;
    c.use_camera = false;
    return c;
  }
  std::string start_up_error() {
    try {
      KheperaRobot robot(KheperaConfig(), clock(), sink());
    } catch (const KheperaError& e) {
      return e.what();
    }
    return "no error";
  }
  void set_ir(int first) {
    auto& ir = fake_khepera::script().ir;
    for (int i = 0; i < 12; ++i) {
      ir[2 * i] = static_cast<unsigned char>((first + i) & 0xFF);
      ir[2 * i + 1] = static_cast<unsigned char>((first + i) >> 8);
    }
  }

  std::atomic<double> now_s{10.0};
  std::mutex log_mutex;
  std::vector<std::string> log;
};

TEST(ErrorNames, NameTheRealCodes) {
  EXPECT_EQ(kh4_error_name(55), "55 (KB_ERROR_KH4RCVERR: I2C read from the dsPIC failed)");
  EXPECT_EQ(kh4_error_name(56), "56 (KB_ERROR_KH4SENERR: I2C write to the dsPIC failed)");
  EXPECT_EQ(kh4_error_name(58), "58 (KB_ERROR_KH4KBNOTINIT: no dsPIC handle)");
  EXPECT_EQ(camera_init_code_name(-1), "-1 (not a V4L2 device (VIDIOC_QUERYCAP: EINVAL))");
  EXPECT_EQ(camera_init_code_name(-4), "-4 (cannot open /dev/video6)");
  EXPECT_EQ(camera_init_code_name(-8), "-8 (media-formats.sh failed)");
  EXPECT_EQ(camera_init_code_name(3), "3 (width and height adjusted)");
  EXPECT_NE(camera_init_code_name(-16).find("-16 (Device or resource busy)"), std::string::npos);
}

TEST_F(KheperaFaultTest, InitMinusOneStopsStartUp) {
  fake_khepera::fail(Fn::kh4_init, -1);
  EXPECT_EQ(start_up_error(), "kh4_init failed with -1 (failed): is this a Khepera IV?");
}

TEST_F(KheperaFaultTest, PositiveSpeedProfileErrorStopsStartUp) {
  fake_khepera::fail(Fn::kh4_SetSpeedProfile, kI2cSendError);
  EXPECT_EQ(start_up_error(),
            "kh4_SetSpeedProfile failed with 56 (KB_ERROR_KH4SENERR: I2C write to the dsPIC "
            "failed)");
  EXPECT_TRUE(calls_starting("kh4_SetMode(2)").empty());  // never switched to speed profile
  EXPECT_EQ(fake_khepera::calls().back(), "knet_close(1)");
}

TEST_F(KheperaFaultTest, PositiveModeSwitchErrorStopsStartUp) {
  fake_khepera::fail(Fn::kh4_SetMode, kI2cSendError, 1);  // only the switch to speed profile
  EXPECT_EQ(start_up_error(),
            "kh4_SetMode(kh4RegSpeedProfile) failed with 56 (KB_ERROR_KH4SENERR: I2C write to "
            "the dsPIC failed)");
  EXPECT_EQ(calls_starting("kh4_SetMode").back(), "kh4_SetMode(0)");  // the safe stop still ran
  EXPECT_TRUE(calls_starting("kb_camera_init").empty());
}

TEST_F(KheperaFaultTest, CameraInitErrnoCodesStopStartUpAndReleaseTheDevice) {
  const int codes[] = {-1, -4, -16, -22, 4};
  for (int code : codes) {
    fake_khepera::reset();
    fake_khepera::fail(Fn::kb_camera_init, code);
    const std::string what = start_up_error();
    EXPECT_EQ(what.find("kb_camera_init failed with " + camera_init_code_name(code)), 0u) << what;
    EXPECT_EQ(calls_starting("kb_camera_release").size(), 1u) << code;
    EXPECT_TRUE(calls_starting("kb_captureStart").empty()) << code;
    EXPECT_EQ(fake_khepera::calls().back(), "knet_close(1)") << code;
  }
}

TEST_F(KheperaFaultTest, CaptureStartFailureStopsStartUp) {
  fake_khepera::fail(Fn::kb_captureStart, -2);
  EXPECT_EQ(start_up_error(), "kb_captureStart failed with code -2");
  EXPECT_EQ(calls_starting("kb_camera_release").size(), 1u);
}

TEST_F(KheperaFaultTest, FailedIrReadKeepsTheLastGoodValuesAndTheGroundBaseline) {
  set_ir(100);
  KheperaRobot robot(no_camera(), clock(), sink());
  const IrReadings good = robot.ir().read();
  const auto ground = robot.ground_ir();
  ASSERT_EQ(good.value[0], 100);
  set_ir(700);
  fake_khepera::fail(Fn::kh4_proximity_ir, kI2cReceiveError, 1);
  now_s = 11.0;
  const IrReadings kept = robot.ir().read();
  EXPECT_EQ(kept.value, good.value);
  EXPECT_EQ(kept.stamp_s, good.stamp_s);  // old values keep their old stamp
  EXPECT_EQ(robot.ground_ir(), ground);
  EXPECT_EQ(robot.ir_failures(), 1);
  EXPECT_EQ(robot.i2c_failures(), 1);
  EXPECT_TRUE(logged("kh4_proximity_ir failed with 55 (KB_ERROR_KH4RCVERR"));
  const IrReadings fresh = robot.ir().read();
  EXPECT_EQ(fresh.value[0], 700);
  EXPECT_EQ(fresh.stamp_s, 11.0);
  EXPECT_FALSE(robot.stopped());
}

TEST_F(KheperaFaultTest, FailedBatteryReadReturnsFalse) {
  fake_khepera::script().battery = {0x01, 0xE8, 0x03, 80, 0, 0, 0, 0, 0, 0, 0x9A, 0x01};
  KheperaRobot robot(no_camera(), clock(), sink());
  fake_khepera::fail(Fn::kh4_battery_status, kI2cReceiveError, 1);
  BatteryStatus b;
  b.voltage_v = -1.0;
  EXPECT_FALSE(robot.read_battery(&b));
  EXPECT_EQ(b.voltage_v, -1.0);  // untouched, not a decoded 0 V
  EXPECT_TRUE(logged("kh4_battery_status failed with 55"));
  EXPECT_TRUE(robot.read_battery(&b));
  EXPECT_GT(b.voltage_v, 3.0);
}

TEST_F(KheperaFaultTest, RepeatedI2cFailuresTripTheSafeStop) {
  KheperaConfig config = no_camera();
  KheperaRobot robot(config, clock(), sink());
  fake_khepera::fail(Fn::kh4_set_speed, kI2cSendError);
  for (int i = 1; i < config.max_consecutive_i2c_failures; ++i) {
    robot.wheels().set_speeds(0.1, 0.1);
    ASSERT_FALSE(robot.stopped()) << i;
  }
  robot.wheels().set_speeds(0.1, 0.1);
  EXPECT_TRUE(robot.i2c_tripped());
  EXPECT_TRUE(robot.stopped());
  EXPECT_EQ(calls_starting("kh4_SetMode").back(), "kh4_SetMode(0)");
  EXPECT_EQ(calls_starting("kh4_SetRGBLeds").back(), "kh4_SetRGBLeds(0,0,0,0,0,0,0,0,0)");
  EXPECT_TRUE(logged("dsPIC calls failed in a row; safe stop"));
}

TEST_F(KheperaFaultTest, TheSafeStopRetriesSpeedZeroUntilTheBusAnswers) {
  // The bus fails for the 10 calls that trip the stop and the stop's first two tries: the third
  // reaches the dsPIC, which would otherwise keep driving at the last speed.
  KheperaConfig config = no_camera();
  config.stop_retry_interval_s = 0.001;
  KheperaRobot robot(config, clock(), sink());
  fake_khepera::fail(Fn::kh4_set_speed, kI2cSendError, config.max_consecutive_i2c_failures + 2);
  for (int i = 0; i < config.max_consecutive_i2c_failures; ++i) robot.wheels().set_speeds(0.1, 0.1);
  ASSERT_TRUE(robot.i2c_tripped());
  const std::vector<std::string> speeds = calls_starting("kh4_set_speed");
  ASSERT_GE(speeds.size(), 3u);
  EXPECT_EQ(speeds.back(), "kh4_set_speed(0,0)");
  EXPECT_EQ(speeds[speeds.size() - 2], "kh4_set_speed(0,0)");
  EXPECT_FALSE(logged("never took speed 0"));
}

TEST_F(KheperaFaultTest, ADeadBusIsReportedAfterTheStopsRetries) {
  KheperaConfig config = no_camera();
  config.stop_retry_interval_s = 0.001;
  KheperaRobot robot(config, clock(), sink());
  fake_khepera::fail(Fn::kh4_set_speed, kI2cSendError);
  for (int i = 0; i < config.max_consecutive_i2c_failures; ++i) robot.wheels().set_speeds(0.1, 0.1);
  ASSERT_TRUE(robot.stopped());
  EXPECT_EQ(calls_starting("kh4_set_speed(0,0)").size(),
            static_cast<std::size_t>(config.stop_retries + 1));
  EXPECT_TRUE(logged("never took speed 0"));
}

TEST_F(KheperaFaultTest, FailuresOfDifferentCallsCountTogetherAndASuccessResets) {
  KheperaConfig config = no_camera();
  KheperaRobot robot(config, clock(), sink());
  const int n = config.max_consecutive_i2c_failures - 1;
  fake_khepera::fail(Fn::kh4_proximity_ir, kI2cReceiveError, n);
  for (int i = 0; i < n; ++i) robot.ir().read();
  robot.wheels().set_speeds(0.1, 0.1);  // a good call: the run of failures ends
  fake_khepera::fail(Fn::kh4_SetRGBLeds, kI2cSendError, n);
  for (int i = 0; i < n; ++i) robot.led().set(Rgb8{255, 0, 0});
  EXPECT_FALSE(robot.stopped());
  fake_khepera::fail(Fn::kh4_set_speed, kI2cSendError, 1);
  robot.wheels().set_speeds(0.1, 0.1);  // the tenth in a row, of another call
  EXPECT_TRUE(robot.i2c_tripped());
  EXPECT_EQ(robot.i2c_failures(), 2 * n + 1);
}

TEST_F(KheperaFaultTest, SafeStopRunsEveryStepWhenTheDsPicFails) {
  KheperaRobot robot(KheperaConfig(), clock(), sink());
  fake_khepera::fail(Fn::kh4_set_speed, kI2cSendError);
  fake_khepera::fail(Fn::kh4_SetMode, kI2cSendError);
  fake_khepera::fail(Fn::kh4_SetRGBLeds, kI2cSendError);
  fake_khepera::fail(Fn::kb_captureStop, -1);
  robot.safe_stop();
  EXPECT_TRUE(robot.stopped());
  const std::vector<std::string> all = fake_khepera::calls();
  const std::vector<std::string> want = {"kh4_set_speed(0,0)", "kh4_SetMode(0)",
                                         "kh4_SetRGBLeds(0,0,0,0,0,0,0,0,0)", "kb_captureStop()",
                                         "kb_camera_release()"};
  ASSERT_GE(all.size(), want.size());
  EXPECT_EQ(std::vector<std::string>(all.end() - 5, all.end()), want);
  EXPECT_TRUE(logged("kh4_SetMode(kh4RegIdle) failed with 56"));
  EXPECT_TRUE(logged("kb_captureStop failed with code -1"));
  EXPECT_FALSE(robot.i2c_tripped());  // the stop is already under way
}

TEST_F(KheperaFaultTest, HungCameraIsLeftBehindAndShutdownFinishes) {
  fake_khepera::block_frame_read(kForever);
  KheperaConfig config;
  config.camera_join_timeout_s = 0.05;
  {
    KheperaRobot robot(config, clock(), sink());
    ASSERT_TRUE(eventually([] { return fake_khepera::blocked_reads() == 1; }));
    robot.safe_stop();  // returns although kb_frameRead never does
    EXPECT_TRUE(robot.stopped());
    EXPECT_TRUE(robot.camera_abandoned());
  }
  // Motors first, as always; STREAMOFF; no release under the blocked reader's feet.
  const std::vector<std::string> want = {"kh4_set_speed(0,0)", "kh4_SetMode(0)",
                                         "kh4_SetRGBLeds(0,0,0,0,0,0,0,0,0)", "kb_captureStop()",
                                         "knet_close(1)"};
  const std::vector<std::string> all = fake_khepera::calls();
  ASSERT_GE(all.size(), want.size());
  EXPECT_EQ(std::vector<std::string>(all.end() - 5, all.end()), want);
  EXPECT_TRUE(calls_starting("kb_camera_release").empty());
  EXPECT_TRUE(logged("kb_frameRead did not return within"));
  // The thread left behind ends cleanly once its read returns, after the robot is gone.
  fake_khepera::release_blocked_reads();
  EXPECT_TRUE(eventually([] { return fake_khepera::blocked_reads() == 0; }));
}

TEST_F(KheperaFaultTest, SlowReadShorterThanTheJoinTimeoutIsJoined) {
  fake_khepera::block_frame_read(20);
  KheperaConfig config;
  config.camera_join_timeout_s = 5.0;  // generous: the read ends long before
  KheperaRobot robot(config, clock(), sink());
  ASSERT_TRUE(eventually([] { return fake_khepera::blocked_reads() == 1; }));
  robot.safe_stop();
  EXPECT_FALSE(robot.camera_abandoned());
  EXPECT_EQ(calls_starting("kb_camera_release").size(), 1u);
}

TEST_F(KheperaFaultTest, FrameReadErrorsAreCountedAndFramesResume) {
  fake_khepera::fail(Fn::kb_frameRead, -2, 3);
  KheperaRobot robot(KheperaConfig(), clock(), sink());
  EXPECT_TRUE(eventually([&] { return robot.camera().latest().seq >= 1; }));
  EXPECT_EQ(robot.camera_read_failures(), 3);
}

TEST_F(KheperaFaultTest, FrameAgeAllowsTheThreeFrameRead) {
  KheperaConfig config;
  EXPECT_NEAR(config.camera_frame_period_s * kFramesPerRead, 0.1875, 1e-12);
  fake_khepera::block_frame_read(kForever);
  config.camera_join_timeout_s = 0.05;
  KheperaRobot robot(config, clock(), sink());
  EXPECT_NEAR(robot.camera_stall_age_s(), 7.0 / 16.0, 1e-12);  // two reads and a period
  // No frame yet: the age counts from the start of the capture.
  EXPECT_NEAR(robot.camera_frame_age_s(10.3), 0.3, 1e-12);
  EXPECT_LT(robot.camera_frame_age_s(10.3), robot.camera_stall_age_s());
  EXPECT_GT(robot.camera_frame_age_s(10.5), robot.camera_stall_age_s());
  robot.safe_stop();
}

TEST_F(KheperaFaultTest, EnvironmentSpecSetsFaults) {
  fake_khepera::apply_fault_spec("kh4_proximity_ir=55x2,kh4_set_speed=56@1,kb_frameRead=hang:5");
  KheperaRobot robot(no_camera(), clock(), sink());
  robot.ir().read();
  robot.ir().read();
  robot.ir().read();
  EXPECT_EQ(robot.ir_failures(), 2);
  robot.wheels().set_speeds(0.1, 0.1);  // the one good call
  robot.wheels().set_speeds(0.1, 0.1);
  EXPECT_EQ(robot.i2c_failures(), 3);
  EXPECT_THROW(fake_khepera::apply_fault_spec("kh4_fly=1"), std::invalid_argument);
  EXPECT_THROW(fake_khepera::apply_fault_spec("kh4_init"), std::invalid_argument);
}

}  // namespace
}  // namespace khepera
}  // namespace coop
