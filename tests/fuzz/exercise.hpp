// What follows a successful load, in miniature: build the Box2D world, drive every robot
// forward and step `seconds` of simulated time reading the IR ring each control tick, then run
// the thesis's metrics on the ground-truth trace. The fuzz target and the property test share
// it: anything the loader accepts must get through this without a crash, a hang or a sanitizer
// report. Returns the world's state hash (so the work cannot be optimised away).
#pragma once

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "coop/observer/metrics.hpp"
#include "coop/sim/geometry.hpp"
#include "coop/sim/scenario.hpp"
#include "coop/sim/world.hpp"

namespace coop::testing {

inline std::uint64_t exercise_scenario(const sim::Scenario& sc, double seconds) {
  sim::World world(sc, 1);
  const double dt = world.step_s();
  const auto steps = static_cast<long>(std::ceil(seconds / dt));
  const auto control_every = std::max(1L, std::lround(sc.timing.physics_hz / sc.timing.control_hz));
  std::vector<observer::TraceSample> trace;
  for (long n = 0; n < steps; ++n) {
    if (n % control_every == 0) {
      for (int r = 0; r < world.robot_count(); ++r) {
        world.set_wheel_speeds(r, 0.1, 0.08);
        (void)world.read_ir(r);
      }
      const sim::WorldSnapshot snap = world.snapshot();
      const auto m = sim::marker_centres(sc.box, snap.box.pose);
      observer::TraceSample s;
      s.t_s = snap.time_s;
      s.marker_a = cv::Point2d(m[0].x, m[0].y);
      s.marker_b = cv::Point2d(m[1].x, m[1].y);
      s.goal = cv::Point2d(snap.goal.x, snap.goal.y);
      s.a_valid = s.b_valid = s.goal_valid = true;
      s.centroid = cv::Point2d(snap.box.pose.x, snap.box.pose.y);
      trace.push_back(s);
    }
    world.step();
  }
  observer::MetricsOptions options;
  options.sample_interval_s = sc.experiment.metrics_sample_s;
  const observer::TrialMetrics metrics = observer::compute_metrics(trace, options);
  if (!trace.empty() && !metrics.ok) throw std::logic_error("metrics found no valid sample");
  for (const sim::RobotSnapshot& r : world.snapshot().robots) {
    if (!std::isfinite(r.pose.x) || !std::isfinite(r.pose.y))
      throw std::logic_error("a robot's pose is not finite after stepping");
  }
  return world.state_hash();
}

}  // namespace coop::testing
