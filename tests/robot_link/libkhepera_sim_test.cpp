// The simulator-libkhepera against its server: libkhepera's calls on one side, the world on the
// other, in one process (the server answers on its own thread; this one steps the world).
#include <gtest/gtest.h>
#include <khepera/khepera.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <mutex>
#include <thread>

#include "../scenario/temp_files.hpp"
#include "coop/robot_link/server.hpp"
#include "coop/sim/scenario_loader.hpp"
#include "coop/sim/world.hpp"

namespace {

using coop::robot_link::LibraryFaults;
using coop::robot_link::RobotLinkServer;

// A world with two robots (Exp A), the server on a socket in a temporary folder, and the
// environment the library reads.
class SimLibrary : public ::testing::Test {
 protected:
  void start(LibraryFaults faults = {}) {
    scenario_ = coop::sim::load_scenario("scenarios/exp_a.yaml");
    world_ = std::make_unique<coop::sim::World>(scenario_, 7);
    server_ = std::make_unique<RobotLinkServer>(
        files_.path("sim.sock"), *world_,
        [this](int, coop::ImageRgb& img) {
          img.width_px = scenario_.eye.width_px;
          img.height_px = scenario_.eye.height_px;
          img.rgb.assign(std::size_t(img.width_px) * img.height_px * 3, 77);
        },
        faults);
    ::setenv("COOP_SIM_SOCKET", server_->socket_path().c_str(), 1);
    ::setenv("COOP_SIM_ROBOT", "1", 1);
  }
  void TearDown() override {
    ::unsetenv("COOP_SIM_SOCKET");
    ::unsetenv("COOP_SIM_ROBOT");
  }

  void step_world(int steps) {
    for (int i = 0; i < steps; ++i) {
      {
        std::lock_guard<std::mutex> lock(server_->world_mutex());
        world_->step();
      }
      server_->release_due_frames();
    }
  }

  coop::sim::Pose2 robot_pose(int i) {
    std::lock_guard<std::mutex> lock(server_->world_mutex());
    return world_->snapshot().robots[static_cast<std::size_t>(i)].pose;
  }

  knet_dev_t* open_dspic() {
    EXPECT_EQ(kh4_init(0, nullptr), 0);
    knet_dev_t* dev = knet_open("Khepera4:dsPic", KNET_BUS_I2C, 0, nullptr);
    EXPECT_NE(dev, nullptr);
    return dev;
  }

  coop::sim::testing::TempFiles files_;
  coop::sim::Scenario scenario_;
  std::unique_ptr<coop::sim::World> world_;
  std::unique_ptr<RobotLinkServer> server_;
};

TEST_F(SimLibrary, InitFailsWithoutASimulator) {
  ::unsetenv("COOP_SIM_SOCKET");
  EXPECT_EQ(kh4_init(0, nullptr), -1);  // as K-Team's kh4_init on failure
  EXPECT_EQ(knet_open("Khepera4:dsPic", KNET_BUS_I2C, 0, nullptr), nullptr);
  ::setenv("COOP_SIM_SOCKET", "/nonexistent/sim.sock", 1);
  ::setenv("COOP_SIM_ROBOT", "0", 1);
  EXPECT_EQ(kh4_init(0, nullptr), -1);
}

TEST_F(SimLibrary, WheelCommandsDriveTheWorldsRobot) {
  start();
  knet_dev_t* dev = open_dspic();
  EXPECT_TRUE(server_->connected(1, false));
  EXPECT_FALSE(server_->connected(0, false));
  const double y0 = robot_pose(1).y;
  EXPECT_EQ(kh4_SetMode(kh4RegSpeedProfile, dev), 0);
  // Backwards (away from the box it faces), 150 units ≈ 0.1 m/s for 1 s of world time.
  EXPECT_EQ(kh4_set_speed(-150, -150, dev), 0);
  step_world(100);
  const double y1 = robot_pose(1).y;
  EXPECT_LT(y1, y0 - 0.03);  // it faces +y (90°) and reversed
  // Idle mode stops the motors whatever speed was set.
  EXPECT_EQ(kh4_SetMode(kh4RegIdle, dev), 0);
  step_world(100);
  const double y2 = robot_pose(1).y;
  step_world(50);
  EXPECT_NEAR(robot_pose(1).y, y2, 1e-3);
  knet_close(dev);
}

TEST_F(SimLibrary, ProximityAndBatteryFollowKTeamsLayout) {
  start();
  knet_dev_t* dev = open_dspic();
  char ir[24] = {};
  EXPECT_EQ(kh4_proximity_ir(ir, dev), 0);
  auto le16 = [&ir](int i) {
    return static_cast<unsigned char>(ir[2 * i]) | static_cast<unsigned char>(ir[2 * i + 1]) << 8;
  };
  // Docked behind the box: the front sensor sees it, the back one only the floor.
  EXPECT_GT(le16(3), 500);
  EXPECT_LT(le16(7), le16(3));
  for (int i = 8; i < 12; ++i) EXPECT_EQ(le16(i), 700);  // ground sensors
  char battery[12] = {};
  EXPECT_EQ(kh4_battery_status(battery, dev), 0);
  EXPECT_EQ(static_cast<unsigned char>(battery[3]), 80);  // percent
  EXPECT_EQ(kh4_set_speed(1, 1, nullptr), 58);            // null handle
  knet_close(dev);
}

TEST_F(SimLibrary, InjectedI2cFailureGivesLibkheperasPositiveCodes) {
  LibraryFaults f;
  f.i2c_fail_start_s = 0.0;
  f.i2c_fail_duration_s = 0.5;
  start(f);
  knet_dev_t* dev = open_dspic();
  char ir[24];
  EXPECT_EQ(kh4_proximity_ir(ir, dev), 55);   // KB_ERROR_KH4RCVERR
  EXPECT_EQ(kh4_set_speed(10, 10, dev), 56);  // send error
  EXPECT_EQ(server_->counters(1).i2c_errors, 2u);
  step_world(60);  // past the fault
  EXPECT_EQ(kh4_proximity_ir(ir, dev), 0);
  knet_close(dev);
}

TEST_F(SimLibrary, CameraAdjustsTheSizeAndReadsThreeFramesOnTheWorldsClock) {
  start();
  unsigned w = 640, h = 480;
  EXPECT_EQ(kb_camera_init(&w, &h), 3);  // both adjusted
  EXPECT_EQ(w, 192u);
  EXPECT_EQ(h, 144u);
  std::vector<unsigned char> buf(w * h * 3, 0);
  EXPECT_LT(kb_frameRead(buf.data()), 0);  // not capturing yet
  EXPECT_EQ(kb_captureStart(), 0);
  // While the world stands still the read never completes: it waits for sensor frames.
  std::atomic<bool> done{false};
  std::thread reader([&] {
    kb_frameRead(buf.data());
    done = true;
  });
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (server_->counters(1).requests < 4 &&
         std::chrono::steady_clock::now() < until)  // init, read, start, read
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(server_->counters(1).requests, 4u);
  EXPECT_FALSE(done.load());
  // Three sensor frames at 3 × eye.rate_hz from t = 0: the read returns one eye period in.
  const double due = coop::robot_link::frame_read_due_s(world_->time_s(), scenario_.eye.rate_hz);
  EXPECT_NEAR(due, 1.0 / scenario_.eye.rate_hz, 1e-9);
  double answered_at = -1.0;
  for (int i = 0; i < 60 && answered_at < 0; ++i) {
    step_world(1);
    if (server_->counters(1).frames == 1) answered_at = world_->time_s();
  }
  reader.join();
  EXPECT_TRUE(done.load());
  // On the first physics step at or after the third frame.
  const double step_s = 1.0 / scenario_.timing.physics_hz;
  EXPECT_GE(answered_at, due - 1e-9);
  EXPECT_LT(answered_at, due + step_s + 1e-9);
  EXPECT_EQ(buf[0], 77);  // the frame the eye renderer made
  EXPECT_EQ(kb_captureStop(), 0);
  kb_camera_release();
}

TEST(FrameReadDue, ThirdFrameBoundaryAfterTheRequest) {
  // eye.rate_hz 10: a 30 fps sensor, three frames a read.
  EXPECT_NEAR(coop::robot_link::frame_read_due_s(0.0, 10.0), 0.1, 1e-12);
  EXPECT_NEAR(coop::robot_link::frame_read_due_s(0.05, 10.0), 4.0 / 30.0, 1e-12);
  EXPECT_NEAR(coop::robot_link::frame_read_due_s(0.1, 10.0), 0.2, 1e-12);
  // The real camera: 16 fps, so a new image at 16/3 Hz.
  EXPECT_NEAR(coop::robot_link::frame_read_due_s(1.0, 16.0 / 3.0), 19.0 / 16.0, 1e-12);
}

TEST(IrBuffer, LittleEndianThroughUnsignedBytes) {
  coop::IrReadings r;
  r.value[0] = 1023;
  r.value[3] = 0x1234;
  const auto b = coop::robot_link::encode_ir_buffer(r, 700);
  ASSERT_EQ(b.size(), 24u);
  EXPECT_EQ(b[0], 0xFF);
  EXPECT_EQ(b[1], 0x03);
  EXPECT_EQ(b[6], 0x34);
  EXPECT_EQ(b[7], 0x12);
  EXPECT_EQ(b[16] | b[17] << 8, 700);
}

}  // namespace
