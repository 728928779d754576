// A controller on a mock robot with a live Observer, ticked at a fixed control rate.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "coop/behaviors/controller.hpp"
#include "coop/mock/mock_robot.hpp"

namespace coop {
namespace test {

constexpr int kEyeW = 192;
constexpr int kEyeH = 144;

inline Rgb8 grey() {
  return Rgb8{110, 110, 110};
}
inline Rgb8 red() {
  return Rgb8{200, 30, 25};
}

/// A grey eye frame with a red patch over columns [x0, x1).
inline ImageRgb red_patch_frame(int x0, int x1) {
  ImageRgb f = mock::solid_frame(kEyeW, kEyeH, grey());
  mock::fill_rect(f, x0, 50, x1, 90, red());
  return f;
}

struct Rig {
  BehaviorParams params;
  mock::MockRobot robot;
  std::unique_ptr<Controller> controller;
  double now_s = 0.0;
  double dt_s = 0.05;
  long ticks = 0;             ///< now_s = ticks · dt_s, without accumulated rounding
  bool observer_live = true;  ///< each tick gets a new Observer frame stamped now
  bool peers_live = true;     ///< each tick re-stamps the peers' flags now (they repeat them)

  explicit Rig(int id = 1) : robot(id) {
    robot.set_frame(mock::solid_frame(kEyeW, kEyeH, grey()));
    robot.set_observer(mock::make_points(400, 300, 600, 300, 500, 100, 1, 0.0));
  }

  void start(BehaviorState initial, std::uint64_t seed = 7) {
    controller.reset(new Controller(params, robot.id(), seed, initial));
  }

  /// Δ = |D1 − D2| for markers at (500 ∓ 100, 300) and a goal at (500 + shift, 100).
  void set_goal_shift(double shift_px) {
    ObserverPoints p = robot.observer();
    p.goal.x_px = 500 + shift_px;
    robot.set_observer(p);
  }

  void tick() {
    if (observer_live) {
      ++robot.observer().seq;
      robot.observer().stamp_s = now_s;
    }
    if (peers_live) robot.refresh_peers(now_s);
    Robot r = robot.robot();
    controller->tick(now_s, r);
    ++ticks;
    robot.advance(dt_s, ticks * dt_s);
    now_s = ticks * dt_s;
  }

  void run_for(double seconds) {
    const double end = now_s + seconds - 1e-9;
    while (now_s < end) tick();
  }

  /// Ticks until `done` or `max_s` elapse; true if done.
  bool run_until(const std::function<bool()>& done, double max_s) {
    const double end = now_s + max_s;
    while (now_s < end) {
      tick();
      if (done()) return true;
    }
    return false;
  }

  bool run_until_state(BehaviorState s, double max_s) {
    return run_until([&] { return controller->state() == s; }, max_s);
  }

  BehaviorState state() const { return controller->state(); }
  const Transition& last_transition() const { return controller->transitions().back(); }
};

/// Docked square against the box: front high, front-left ≈ front-right.
inline void set_docked(mock::MockRobot& robot) {
  robot.set_front_ir(980, 1000, 975);
}

/// Both wheels at the push speed: an ALIGN or COOPERATIVE push is on.
inline bool pushing(const Rig& rig) {
  const mock::WheelCommand w = rig.robot.wheels();
  const double v = rig.params.push_speed_mps;
  return w.left_mps == v && w.right_mps == v;
}

}  // namespace test
}  // namespace coop
