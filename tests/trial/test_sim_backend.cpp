// The simulated backend: wheel commands quantised to libkhepera units, camera frames at the eye
// rate, the in-process status board.
#include <gtest/gtest.h>

#include "coop/platform/units.hpp"
#include "coop/platform_sim/backend.hpp"
#include "coop/sim/scenario_loader.hpp"

namespace coop::platform_sim {
namespace {

sim::Scenario quiet_scenario() {
  // No wheel noise, so two runs differ only by what the wheels were told.
  return sim::load_scenario("scenarios/exp_a.yaml", {{"robot_model.wheel_speed_noise_frac", "0"}});
}

TEST(SimWheels, QuantiseToLibkheperaUnits) {
  const sim::Scenario sc = quiet_scenario();
  sim::World world(sc, 1);
  SimWheels wheels(world, 0);
  wheels.set_speeds(0.1, -0.05);
  EXPECT_EQ(wheels.left_units(), 147);   // 0.1 / 0.678181e-3 = 147.45 → 147
  EXPECT_EQ(wheels.right_units(), -74);  // −73.73 → −74
  wheels.set_speeds(2.0, -2.0);          // beyond the closed-loop limit
  EXPECT_EQ(wheels.left_units(), kKh4MaxSpeedUnits);
  EXPECT_EQ(wheels.right_units(), -kKh4MaxSpeedUnits);
}

TEST(SimWheels, WorldSeesTheQuantisedSpeedNotTheRequest) {
  const sim::Scenario sc = quiet_scenario();
  // Commanding 0.1 m/s through the backend must equal commanding 147 units exactly.
  sim::World a(sc, 3), b(sc, 3), c(sc, 3);
  SimWheels wa(a, 0);
  for (int i = 0; i < 200; ++i) {
    wa.set_speeds(0.1, 0.1003);
    b.set_wheel_speeds(0, mps_from_kh4_units(147), mps_from_kh4_units(148));
    c.set_wheel_speeds(0, 0.1, 0.1003);  // the unquantised request
    a.step();
    b.step();
    c.step();
  }
  EXPECT_EQ(a.state_hash(), b.state_hash());
  EXPECT_NE(a.state_hash(), c.state_hash());
}

TEST(SimCamera, RendersAtTheEyeRateAndCachesBetween) {
  sim::Scenario sc = quiet_scenario();
  sim::World world(sc, 1);
  int renders = 0;
  SimCamera cam(world, 0, 10.0, [&](const sim::WorldSnapshot&, int, ImageRgb& out) {
    ++renders;
    out.width_px = 2;
    out.height_px = 1;
    out.rgb.assign(6, static_cast<std::uint8_t>(renders));
  });
  // 100 Hz physics, read every step for 1 s: 10 frames, not 100.
  for (int i = 0; i < 100; ++i) {
    const ImageRgb& f = cam.latest();
    EXPECT_EQ(f.rgb[0], renders);
    world.step();
  }
  EXPECT_EQ(renders, 10);
  EXPECT_EQ(cam.frames_taken(), 10u);
  EXPECT_EQ(cam.frames_drawn(), 10u);
}

// Every byte of a frame from the world's state: robot poses and the box's, and the time.
void draw_state(const sim::WorldSnapshot& snap, int robot, ImageRgb& out) {
  const double v[] = {snap.time_s,
                      snap.robots.at(static_cast<std::size_t>(robot)).pose.x,
                      snap.robots.at(static_cast<std::size_t>(robot)).pose.y,
                      snap.robots.at(static_cast<std::size_t>(robot)).pose.theta,
                      snap.box.pose.x,
                      snap.box.pose.theta};
  out.width_px = static_cast<int>(sizeof v);
  out.height_px = 1;
  out.rgb.assign(reinterpret_cast<const std::uint8_t*>(v),
                 reinterpret_cast<const std::uint8_t*>(v) + sizeof v);
}

// A camera whose due frames are taken each tick but read now and then delivers, at each read,
// the frame an eager camera (read every tick) holds: the same bytes, stamp and seq.
TEST(SimCamera, AFrameReadLateIsTheOneDrawnWhenItFellDue) {
  sim::Scenario sc = quiet_scenario();
  sim::World world(sc, 1);
  SimWheels wheels(world, 0);
  SimCamera eager(world, 0, 16.0, draw_state);
  SimCamera lazy(world, 0, 16.0, draw_state);
  int reads = 0;
  for (int k = 0; k < 600; ++k) {  // 6 s at 100 Hz, ticking every step
    wheels.set_speeds(0.05 + 0.002 * (k % 37), 0.08 - 0.003 * (k % 23));
    const ImageRgb& e = eager.latest();
    lazy.take_due_frame();
    if (k % 13 == 0 || k % 17 == 5) {  // irregular reads, up to two frames apart
      const ImageRgb& l = lazy.latest();
      ++reads;
      ASSERT_EQ(l.rgb, e.rgb) << "tick " << k;
      ASSERT_EQ(l.stamp_s, e.stamp_s) << "tick " << k;
      ASSERT_EQ(l.seq, e.seq) << "tick " << k;
    }
    world.step();
  }
  EXPECT_GT(reads, 40);
  EXPECT_EQ(lazy.frames_taken(), eager.frames_taken());
  EXPECT_EQ(eager.frames_drawn(), eager.frames_taken());
  EXPECT_LT(lazy.frames_drawn(), eager.frames_drawn());
}

TEST(StatusBoard, EveryRobotSeesEveryOtherRobot) {
  const sim::Scenario sc = quiet_scenario();
  sim::World world(sc, 1);
  StatusBoard board;
  SimPeerLink l0(board, world, 0), l1(board, world, 1), l2(board, world, 2);
  l0.publish(Status::kWaiting, 0);
  world.step();
  l2.publish(Status::kActive, 0);
  const auto seen = l1.peers();
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].robot_id, 0);
  EXPECT_EQ(seen[0].status, Status::kWaiting);
  EXPECT_EQ(seen[0].stamp_s, 0.0);
  EXPECT_EQ(seen[1].robot_id, 2);
  EXPECT_EQ(seen[1].status, Status::kActive);
  EXPECT_DOUBLE_EQ(seen[1].stamp_s, world.step_s());
  EXPECT_EQ(l0.peers().size(), 1u);  // robot 1 has not published yet
}

TEST(SimRobot, BundlesTheDevices) {
  const sim::Scenario sc = quiet_scenario();
  sim::World world(sc, 1);
  StatusBoard board;
  SimPeerLink link(board, world, sc.robots[1].id);
  SimRobot robot(world, 1, nullptr, nullptr, &link);
  EXPECT_EQ(robot.robot().id, sc.robots[1].id);
  ASSERT_NE(robot.robot().ir, nullptr);
  const IrReadings ir = robot.robot().ir->read();
  for (auto v : ir.value) EXPECT_GT(v, 0);  // the floor always reflects something
  robot.robot().led->set(Rgb8{1, 2, 3});
  EXPECT_EQ(world.snapshot().robots[1].top_led.b, 3);
}

}  // namespace
}  // namespace coop::platform_sim
