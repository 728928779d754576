// Cost per robot-tick with many robots: 2, 10 and 100 Khepera IVs searching a 20 × 20 m arena
// with the box, projected eyes and no Observer frames (one at the start and one at the end),
// 100 Hz physics, 20 Hz control, IR and eyes at their own rates. The figure to compare with
// ARGoS's 13–15 µs per robot-tick (argos3-kheperaiv, proximity sensors, no cameras).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <ctime>

#include <opencv2/core.hpp>

#include "coop/sim/scenario_loader.hpp"
#include "coop/trial/trial.hpp"

namespace {

double cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

coop::sim::Scenario crowd(int robots) {
  coop::sim::Scenario sc = coop::sim::load_scenario("scenarios/exp_a.yaml");
  sc.arena.width_m = sc.arena.length_m = 20.0;
  sc.floor.patches.clear();
  sc.floor.bumps.clear();
  sc.experiment.randomise = coop::sim::Randomisation{};
  sc.experiment.time_limit_s = 30.0;
  sc.experiment.observer.mode = sc.eye.mode = coop::sim::SensingMode::kProjected;
  sc.experiment.observer.rate_hz = 1.0 / 60.0;  // no frame but the first and the last
  sc.box.pose = {18.8, 19.0, 0.0};              // beyond the robots' grid
  const int side = static_cast<int>(std::ceil(std::sqrt(robots)));
  sc.robots.clear();
  for (int i = 0; i < robots; ++i) {
    const double x = 1.0 + 1.8 * (i % side), y = 1.0 + 1.8 * (i / side);
    sc.robots.push_back({i, {x, y, 0.7 * i}, {40, 40, 255}});
  }
  return sc;
}

void BM_RobotScaling(benchmark::State& state) {
  cv::setNumThreads(1);
  const int n = static_cast<int>(state.range(0));
  const coop::sim::Scenario sc = crowd(n);
  coop::trial::SharedRenderContext gl;
  coop::trial::TrialOutput out;
  double wall = 0, cpu = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_s();
    out = coop::trial::run_trial(sc, {}, gl);
    cpu = cpu_s() - c0;
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(wall);
  }
  const double robot_ticks = static_cast<double>(n) * static_cast<double>(out.physics_steps);
  state.counters["robots"] = n;
  // CPU time: on a shared machine the wall clock also counts other people's work.
  state.counters["us_per_robot_tick"] = 1e6 * cpu / robot_ticks;
  state.counters["us_per_robot_tick_wall"] = 1e6 * wall / robot_ticks;
  state.counters["rtf_cpu"] = out.record.sim_time_s / cpu;
  const auto& t = out.times;
  const double parts = t.physics_s + t.control_s + t.eye_render_s + t.detect_s;
  state.counters["share_physics"] = t.physics_s / parts;
  state.counters["share_control"] = t.control_s / parts;
  state.counters["share_eyes"] = t.eye_render_s / parts;
}
BENCHMARK(BM_RobotScaling)
    ->Arg(2)
    ->Arg(10)
    ->Arg(100)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();

}  // namespace
