// The IR ring against the manual's response table.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "world_test_util.hpp"

namespace coop::sim {
namespace {

using namespace testing;

struct TablePoint {
  double distance_m;
  double value;
};
// K-Team Khepera IV manual, white paper (docs/physics.md, "IR ring").
const std::vector<TablePoint> kManual = {{0.020, 1004}, {0.030, 980}, {0.035, 890}, {0.040, 766},
                                         {0.045, 596},  {0.050, 493}, {0.060, 381}, {0.070, 321},
                                         {0.080, 257},  {0.100, 199}, {0.120, 164}, {0.150, 135},
                                         {0.200, 112}};

TEST(Ir, ResponseCurveInterpolatesTheTable) {
  EXPECT_DOUBLE_EQ(ir_value_at_distance(0.0), 1020);
  for (const TablePoint& p : kManual)
    EXPECT_NEAR(ir_value_at_distance(p.distance_m), p.value, 1e-9);
  EXPECT_NEAR(ir_value_at_distance(0.0325), (980 + 890) / 2.0, 1e-9);
  // Beyond the table it decays monotonically to the floor baseline, never to 0.
  double last = ir_value_at_distance(0.20);
  for (double d = 0.21; d < 0.40; d += 0.01) {
    const double v = ir_value_at_distance(d);
    EXPECT_LE(v, last);
    EXPECT_GT(v, 50.0);
    last = v;
  }
  EXPECT_EQ(ir_value_at_distance(0.25), ir_value_at_distance(1.0));
}

/// A robot facing the +x wall (x = 3) with its front sensor `d` from it.
World facing_wall(double d, double noise_sd, std::uint64_t seed = 1) {
  Scenario s = quiet_arena();
  s.robot_model.ir_noise_sd = noise_sd;
  s.robots.push_back(robot_at(0, 3.0 - s.robot_model.ir_ring_radius_m - d, 1.5, 0.0));
  return World(s, seed);
}

TEST(Ir, FrontSensorReproducesTheTableAgainstAWall) {
  for (const TablePoint& p : kManual) {
    World w = facing_wall(p.distance_m, 0.0);
    const IrReadings ir = w.read_ir(0);
    EXPECT_NEAR(ir.value[IrReadings::kFront], p.value, 1.0) << "at " << p.distance_m << " m";
  }
}

TEST(Ir, NoisyReadingsAverageToTheTable) {
  for (const TablePoint& p : kManual) {
    World w = facing_wall(p.distance_m, 6.0, 11);
    double sum = 0, sum2 = 0;
    const int n = 400;
    for (int i = 0; i < n; ++i) {
      const double v = w.read_ir(0).value[IrReadings::kFront];
      sum += v;
      sum2 += v * v;
    }
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    EXPECT_NEAR(mean, p.value, 1.5) << "at " << p.distance_m << " m";
    if (p.value < 1000) {
      EXPECT_NEAR(sd, 6.0, 1.0) << "at " << p.distance_m << " m";
    }
  }
}

TEST(Ir, SensorsPointWhereTheSpecSays) {
  // A wall 3 cm from each sensor in turn: that sensor reads high, the far side reads baseline.
  const double angles[8] = {135, 90, 45, 0, -45, -90, -135, 180};
  for (int k = 0; k < 8; ++k) {
    Scenario s = quiet_arena();
    const double ring = s.robot_model.ir_ring_radius_m;
    // Heading chosen so sensor k faces +x, towards the wall at x = 3.
    const double heading = -angles[k] * kPi / 180;
    s.robots.push_back(robot_at(0, 3.0 - ring - 0.03, 1.5, heading));
    World w(s, 1);
    const IrReadings ir = w.read_ir(0);
    EXPECT_NEAR(ir.value[k], 980, 1.0) << "sensor " << k;
    EXPECT_LT(ir.value[(k + 4) % 8], 90) << "opposite of sensor " << k;
  }
}

TEST(Ir, SeesTheBoxAndOtherRobotsButNotItself) {
  Scenario s = quiet_arena();
  s.box.pose = Pose2{1.5, 1.5, 0.0};
  const double ring = s.robot_model.ir_ring_radius_m, r = s.robot_model.body_radius_m;
  // Robot 0 below the box, facing it, front sensor 5 cm from the box's −y face.
  s.robots.push_back(robot_at(0, 1.5, 1.5 - s.box.width_m / 2 - ring - 0.05, kPi / 2));
  // Robot 1 to the right of robot 0, 4 cm between its surface and robot 0's right sensor.
  const Pose2 p0 = s.robots[0].pose;
  s.robots.push_back(robot_at(1, p0.x + ring + 0.04 + r, p0.y, 0.0));
  World w(s, 1);
  const IrReadings ir = w.read_ir(0);
  EXPECT_NEAR(ir.value[IrReadings::kFront], 493, 1.0);
  EXPECT_NEAR(ir.value[IrReadings::kRight], 766, 3.0);  // a curved target: the nearest ray
  EXPECT_LT(ir.value[IrReadings::kBack], 90);
  EXPECT_LT(ir.value[IrReadings::kLeft], 90);
  // In open space every sensor reads the floor baseline: never 0.
  Scenario open = quiet_arena();
  open.robots.push_back(robot_at(0, 1.5, 1.5, 0.3));
  World o(open, 1);
  for (std::uint16_t v : o.read_ir(0).value) EXPECT_EQ(v, 83);
}

TEST(Ir, ReadsTheMaximumWhilePushingTheBox) {
  // Pressed into the box (within Box2D's slop) the front sensor reads as at distance 0.
  Scenario s = quiet_arena();
  s.box.pose = Pose2{1.5, 1.5, 0.0};
  s.box.mass_kg = 3.0;  // too heavy to move: the robot presses against it
  s.robots.push_back(robot_at(0, 1.5, 1.5 - s.box.width_m / 2 - 0.2, kPi / 2));
  World w(s, 1);
  w.set_wheel_speeds(0, 0.1, 0.1);
  run(w, 3.0);
  ASSERT_TRUE(w.snapshot().robots[0].touching_box);
  EXPECT_GE(w.read_ir(0).value[IrReadings::kFront], 1010);
}

TEST(Ir, SeesTheBoxCornerWhereItIs) {
  // The front-left sensor's central ray passes 2 mm inside the box's sharp corner.
  Scenario s = quiet_arena();
  s.box.pose = Pose2{1.5, 1.5, 0.0};
  s.robot_model.ir_cone_half_angle_rad = 0.0;  // one direction: the central ray only
  const double ring = s.robot_model.ir_ring_radius_m;
  const double corner_x = 1.5 - s.box.length_m / 2, corner_y = 1.5 - s.box.width_m / 2;
  // Robot heading +x; its front-left sensor (+45°) at distance 0.05 from the corner's diagonal.
  const double d = 0.05, c45 = std::cos(kPi / 4);
  const double sx = corner_x + 0.002 - d * c45, sy = corner_y - d * c45;  // sensor position
  s.robots.push_back(robot_at(0, sx - ring * c45, sy - ring * c45, 0.0));
  World w(s, 1);
  // The ray meets the bottom face (y = corner_y) at x = corner_x + 0.002: distance d exactly.
  EXPECT_NEAR(w.read_ir(0).value[IrReadings::kFrontLeft], ir_value_at_distance(d), 1.0);
}

TEST(Ir, SeesASolidGoalOnly) {
  Scenario s = quiet_arena();
  s.goal.pose = Pose2{1.5, 1.5, 0.0};
  s.robots.push_back(robot_at(0, 1.5 - 0.09 - s.robot_model.ir_ring_radius_m - 0.06, 1.5, 0.0));
  World solid(s, 1);
  EXPECT_NEAR(solid.read_ir(0).value[IrReadings::kFront], 381, 1.0);
  s.goal.solid = false;
  World flat(s, 1);
  EXPECT_EQ(flat.read_ir(0).value[IrReadings::kFront], 83);
}

TEST(Ir, ReadingDoesNotChangeThePhysics) {
  Scenario s = quiet_arena();
  s.robot_model.wheel_speed_noise_frac = 0.02;
  s.robot_model.ir_noise_sd = 6.0;
  s.robots.push_back(robot_at(0, 1.5, 1.0, 1.0));
  World a(s, 5), b(s, 5);
  a.set_wheel_speeds(0, 0.1, 0.12);
  b.set_wheel_speeds(0, 0.1, 0.12);
  for (int i = 0; i < 300; ++i) {
    a.step();
    b.step();
    b.read_ir(0);
  }
  EXPECT_EQ(a.snapshot().robots[0].pose.x, b.snapshot().robots[0].pose.x);
  EXPECT_EQ(a.snapshot().robots[0].pose.theta, b.snapshot().robots[0].pose.theta);
}

}  // namespace
}  // namespace coop::sim
