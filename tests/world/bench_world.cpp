// One 100 Hz world step with N robots pushing/wandering and all IR read every step.
#include <benchmark/benchmark.h>

#include <cmath>

#include "coop/sim/world.hpp"

namespace {

using coop::sim::Pose2;
using coop::sim::Scenario;
using coop::sim::World;

/// Two robots docked behind the box (the thesis's setup); extra robots on a grid elsewhere.
Scenario bench_scenario(int robots) {
  Scenario s;
  s.arena.width_m = 6.706;
  s.arena.length_m = 6.706;
  s.box.pose = Pose2{3.3, 1.0, 0.0};
  s.goal.pose = Pose2{3.3, 6.0, 0.0};
  const double back = s.box.width_m / 2 + s.robot_model.body_radius_m + 0.002;
  for (int i = 0; i < robots; ++i) {
    coop::sim::RobotConfig r;
    r.id = i;
    if (i < 2) {
      r.pose = Pose2{3.3 + (i == 0 ? 0.2 : -0.2), 1.0 - back, 1.5707963};
    } else {
      const int k = i - 2;  // 0.3 m grid from y = 1.6
      r.pose = Pose2{0.3 + 0.3 * (k % 20), 1.6 + 0.3 * (k / 20), 0.1 * k};
    }
    s.robots.push_back(r);
  }
  return s;
}

void BM_WorldStep(benchmark::State& state) {
  const int robots = static_cast<int>(state.range(0));
  World w(bench_scenario(robots), 1);
  std::uint64_t sum = 0;
  for (int i = 0; i < robots; ++i) w.set_wheel_speeds(i, 0.1, i < 2 ? 0.1 : 0.12);
  for (int i = 0; i < 100; ++i) w.step();  // contacts established
  for (auto _ : state) {
    w.step();
    for (int i = 0; i < robots; ++i) sum += w.read_ir(i).value[3];
  }
  benchmark::DoNotOptimize(sum);
  state.counters["robots"] = robots;
}
BENCHMARK(BM_WorldStep)->Arg(2)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);

// The same without IR reads, to show what the rays cost.
void BM_WorldStepNoIr(benchmark::State& state) {
  const int robots = static_cast<int>(state.range(0));
  World w(bench_scenario(robots), 1);
  for (int i = 0; i < robots; ++i) w.set_wheel_speeds(i, 0.1, i < 2 ? 0.1 : 0.12);
  for (int i = 0; i < 100; ++i) w.step();
  for (auto _ : state) w.step();
  state.counters["robots"] = robots;
}
BENCHMARK(BM_WorldStepNoIr)->Arg(2)->Arg(10)->Arg(100)->Unit(benchmark::kMicrosecond);

}  // namespace

namespace {

// What a consumer pays to look at the world once (box-goal distance test included).
void BM_Snapshot(benchmark::State& state) {
  World w(bench_scenario(static_cast<int>(state.range(0))), 1);
  for (int i = 0; i < 100; ++i) w.step();
  for (auto _ : state) benchmark::DoNotOptimize(w.snapshot());
}
BENCHMARK(BM_Snapshot)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace
