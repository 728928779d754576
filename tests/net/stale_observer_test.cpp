// A silent Observer stops the robot: the Controller reads the UDP feed (real loopback sockets,
// injected clock), goes to STOPPED with its wheels at 0 within 0.5 s of the last frame, and
// resumes when fresh frames arrive.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "coop/behaviors/controller.hpp"
#include "coop/net/link.hpp"

namespace coop {
namespace net {
namespace {

struct RecordingWheels : Wheels {
  void set_speeds(double l, double r) override {
    left = l;
    right = r;
  }
  double left = 0.0, right = 0.0;
};

struct FixedIr : IrRing {
  IrReadings read() override {
    IrReadings r;
    r.value.fill(60);  // open floor
    return r;
  }
};

struct BlackCamera : Camera {
  BlackCamera() {
    image.width_px = 192;
    image.height_px = 144;
    image.rgb.assign(192 * 144 * 3, 0);
  }
  const ImageRgb& latest() override {
    ++image.seq;
    return image;
  }
  ImageRgb image;
};

struct NoLed : TopLed {
  void set(Rgb8) override {}
};

ObserverPoints frame(std::uint32_t seq, double stamp_s) {
  ObserverPoints p;
  p.seq = seq;
  p.stamp_s = stamp_s;
  p.marker_a = {300.0, 400.0, true};
  p.marker_b = {380.0, 400.0, true};
  p.goal = {340.0, 100.0, true};
  p.robots = {{0, {340.0, 470.0, true}}};
  return p;
}

// Waits (real time, bounded) until the feed has seen `seq`; loopback is near-instant.
void await_seq(NetObserverFeed& feed, std::uint32_t seq) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (feed.latest().seq < seq && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  ASSERT_EQ(feed.latest().seq, seq);
}

TEST(StaleObserver, StopsWithinHalfASecondAndResumesOnFreshData) {
  double now_s = 0.0;
  const Clock clock = [&now_s] { return now_s; };
  LoopbackNetwork net({0, 1}, clock);
  RecordingWheels wheels;
  FixedIr ir;
  BlackCamera camera;
  NoLed led;
  Robot robot;
  robot.id = 0;
  robot.wheels = &wheels;
  robot.ir = &ir;
  robot.camera = &camera;
  robot.led = &led;
  robot.observer = &net.observer_feed(0);
  robot.peers = &net.peer_link(0);

  BehaviorParams params;
  params.observer_max_age_s = 0.25;
  Controller controller(params, 0, 42);
  const double tick_s = 0.02;
  std::uint32_t seq = 0;
  double last_frame_s = 0.0;
  bool moved = false;
  // 3 s of a live Observer at 30 Hz, control at 50 Hz.
  for (int i = 0; i < 150; ++i, now_s += tick_s) {
    if (now_s - last_frame_s >= 1.0 / 30 || seq == 0) {
      net.publisher().publish(frame(++seq, now_s));
      await_seq(net.observer_feed(0), seq);
      last_frame_s = now_s;
    }
    controller.tick(now_s, robot);
    EXPECT_NE(controller.state(), BehaviorState::kStopped) << "t=" << now_s;
    moved = moved || wheels.left != 0.0 || wheels.right != 0.0;
  }
  EXPECT_TRUE(moved);  // it was doing something before the Observer fell silent

  // The Observer falls silent.
  double stopped_at = -1.0;
  for (int i = 0; i < 100 && stopped_at < 0.0; ++i, now_s += tick_s) {
    controller.tick(now_s, robot);
    if (controller.state() == BehaviorState::kStopped && wheels.left == 0.0 &&
        wheels.right == 0.0) {
      stopped_at = now_s;
    }
  }
  ASSERT_GE(stopped_at, 0.0) << "never stopped";
  EXPECT_LE(stopped_at - last_frame_s, 0.5);
  EXPECT_GT(stopped_at - last_frame_s, params.observer_max_age_s - tick_s);
  // Stays stopped while silent.
  for (int i = 0; i < 50; ++i, now_s += tick_s) {
    controller.tick(now_s, robot);
    EXPECT_EQ(controller.state(), BehaviorState::kStopped);
    EXPECT_EQ(wheels.left, 0.0);
  }
  // Fresh data: it resumes.
  net.publisher().publish(frame(++seq, now_s));
  await_seq(net.observer_feed(0), seq);
  controller.tick(now_s, robot);
  EXPECT_NE(controller.state(), BehaviorState::kStopped);
}

}  // namespace
}  // namespace net
}  // namespace coop
