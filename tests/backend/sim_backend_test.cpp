// The shared backend suite on SimRobot: one robot of a Box2D world (C++17, host only).
#include <memory>

#include "backend_suite.hpp"
#include "coop/platform/math.hpp"
#include "coop/platform_sim/backend.hpp"
#include "coop/sim/scenario_loader.hpp"

namespace coop {
namespace backend_suite {
namespace {

class SimHarness : public NoStop {
 public:
  static const char* name() { return "SimRobot"; }
  static constexpr bool kHasMotion = true;
  static constexpr bool kScriptedIr = false;

  // In the open, facing +x, far from the box and the other robot.
  SimHarness() { build(1.0, 1.6, 0.0); }
  Robot robot() { return robot_->robot(); }
  double now_s() { return world_->time_s(); }
  void advance(double dt_s) {
    const double end = world_->time_s() + dt_s - 1e-9;
    while (world_->time_s() < end) world_->step();
  }
  WheelUnits wheel_units() {
    WheelUnits u;
    u.left = robot_->wheels().left_units();
    u.right = robot_->wheels().right_units();
    return u;
  }
  double forward_m() {
    const sim::Pose2 p = world_->snapshot().robots[0].pose;
    return (p.x - start_x_) * std::cos(start_theta_) + (p.y - start_y_) * std::sin(start_theta_);
  }
  // Turns the robot, 5 mm behind exp_a's box (long face along x at y = 0.194 m), so that sensor
  // `index` looks straight at the face: the ray casts, not the harness, give the readings.
  void put_obstacle_at(int index) { build(1.549, 0.1186, kPi / 2 - ir_sensor_angle_rad(index)); }
  void new_frame() { advance(1.0 / world_->scenario().eye.rate_hz); }
  Rgb8 led_seen() { return world_->snapshot().robots[0].top_led; }

 private:
  void build(double x_m, double y_m, double theta_rad) {
    robot_.reset();
    world_.reset();
    scenario_ = sim::load_scenario(
        "scenarios/exp_a.yaml",
        {{"robot_model.wheel_speed_noise_frac", "0"},
         {"robots.0.pose", "{x_m: " + std::to_string(x_m) + ", y_m: " + std::to_string(y_m) +
                               ", theta_deg: " + std::to_string(theta_rad * 180.0 / kPi) + "}"}});
    world_ = std::make_unique<sim::World>(scenario_, 1);
    const auto eye = [](const sim::WorldSnapshot&, int, ImageRgb& out) {
      out.width_px = 192;
      out.height_px = 144;
      out.rgb.assign(192u * 144u * 3u, 0x40);  // a stand-in for OSMesa (tests/render covers it)
    };
    robot_ = std::make_unique<platform_sim::SimRobot>(*world_, 0, eye, nullptr, nullptr);
    start_x_ = x_m;
    start_y_ = y_m;
    start_theta_ = theta_rad;
  }

  sim::Scenario scenario_;
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<platform_sim::SimRobot> robot_;
  double start_x_ = 0, start_y_ = 0, start_theta_ = 0;
};

using SimBackends = ::testing::Types<SimHarness>;
INSTANTIATE_TYPED_TEST_SUITE_P(Sim, BackendSuite, SimBackends);

}  // namespace
}  // namespace backend_suite
}  // namespace coop
