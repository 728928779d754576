// The thesis's Controller ticked on the mock backend from an installed coop, with a live Observer
// (a new frame every tick) and nothing red in the eye: one wheel command per tick, the robot stays
// in SEARCH and drives its wheels. Exit 1 otherwise.
#include <cstddef>
#include <cstdio>

#include "coop/behaviors/controller.hpp"
#include "coop/mock/mock_robot.hpp"

int main() {
  coop::mock::MockRobot robot(1);
  robot.set_frame(coop::mock::solid_frame(192, 144, coop::Rgb8{110, 110, 110}));
  robot.set_observer(coop::mock::make_points(400, 300, 600, 300, 500, 100, 1, 0.0));
  coop::Controller controller(coop::BehaviorParams{}, robot.id(), 7);
  const int ticks = 40;
  const double dt_s = 0.05;  // 20 Hz, the thesis's control rate
  bool moved = false;
  for (int k = 0; k < ticks; ++k) {
    const double now_s = k * dt_s;
    ++robot.observer().seq;
    robot.observer().stamp_s = now_s;
    coop::Robot r = robot.robot();
    controller.tick(now_s, r);
    const coop::mock::WheelCommand c = robot.wheels();
    moved = moved || c.left_mps != 0.0 || c.right_mps != 0.0;
  }
  const auto commands = robot.wheel_log().size();
  std::printf("mock_controller: %zu wheel commands in %d ticks, state %s\n", commands, ticks,
              coop::to_string(controller.state()));
  if (commands != static_cast<std::size_t>(ticks) || !moved ||
      controller.state() != coop::BehaviorState::kSearch) {
    std::fprintf(stderr, "mock_controller: expected one command per tick, SEARCH, wheels driven\n");
    return 1;
  }
  return 0;
}
