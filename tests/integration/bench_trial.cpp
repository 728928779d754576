// An Exp A trial with everything in the loop (1920×1080 Observer through the real pipeline, both
// robot eyes, physics, behaviours): real-time factor on one core and peak memory.
#include <benchmark/benchmark.h>

#include <fstream>
#include <string>
#include <vector>

#include "coop/sim/scenario_loader.hpp"
#include "coop/trial/trial.hpp"

namespace {

// Peak resident set size of this process (VmHWM), MiB.
double peak_rss_mib() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmHWM:") {
      double kib = 0;
      in >> kib;
      return kib / 1024.0;
    }
    in.ignore(1 << 12, '\n');
  }
  return 0.0;
}

// Argument: the Observer's frame rate in Hz (0 = the scenario's own); everything else as shipped.
void BM_ExpATrial(benchmark::State& state) {
  std::vector<coop::sim::Override> overrides;
  if (state.range(0) > 0) overrides.push_back({"observer.rate_hz", std::to_string(state.range(0))});
  const coop::sim::Scenario sc = coop::sim::load_scenario("scenarios/exp_a.yaml", overrides);
  double sim_s = 0, cpu_parts = 0;
  coop::trial::TrialOutput out;
  for (auto _ : state) {
    coop::trial::TrialOptions opt;
    opt.trial = 3;  // a typical trial (about 2 simulated minutes)
    out = coop::trial::run_trial(sc, opt);
    sim_s += out.record.sim_time_s;
    const auto& t = out.times;
    cpu_parts += t.overhead_render_s + t.detect_s + t.eye_render_s + t.control_s + t.physics_s;
  }
  const auto& t = out.times;
  state.counters["sim_s"] = benchmark::Counter(sim_s / static_cast<double>(state.iterations()));
  // Simulated seconds per wall second of the loop (the benchmark's real time is the same).
  state.counters["rtf"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  state.counters["peak_MiB"] = peak_rss_mib();
  state.counters["obs_frames"] = out.record.observer_frames;
  state.counters["eye_frames"] = out.eye_frames;
  state.counters["ms_render_per_frame"] =
      1000.0 * t.overhead_render_s / std::max(1, out.record.observer_frames);
  state.counters["ms_detect_per_frame"] =
      1000.0 * t.detect_s / std::max(1, out.record.observer_frames);
  state.counters["ms_eye_per_frame"] = 1000.0 * t.eye_render_s / std::max(1, out.eye_frames);
  state.counters["share_observer"] = (t.overhead_render_s + t.detect_s) / std::max(1e-9, cpu_parts);
  state.counters["success"] = out.record.outcome == coop::trial::Outcome::kSuccess ? 1 : 0;
  state.counters["obs_hz"] = sc.observer.rate_hz;
  state.counters["obs_width"] = sc.overhead.intrinsics.width_px;
}
// One trial is a few seconds to a minute: a fixed count, real time (the loop is single-threaded).
BENCHMARK(BM_ExpATrial)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Arg(10)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
