// One short trial through coop::trial from an installed coop: usage one_trial SCENARIO.yaml.
// The trial is cut to 2 simulated seconds and stepped by hand (Trial: step, finish); it must
// time out there after exactly 2 s × timing.physics_hz physics steps, having rendered and read
// Observer frames.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>

#include "coop/sim/scenario_loader.hpp"
#include "coop/trial/shared_render_context.hpp"
#include "coop/trial/trial.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: one_trial SCENARIO.yaml\n");
    return 2;
  }
  try {
    const double limit_s = 2.0;
    const coop::sim::Scenario sc =
        coop::sim::load_scenario(argv[1], {{"experiment.time_limit_s", "2.0"}});
    coop::trial::SharedRenderContext gl;
    coop::trial::Trial trial(sc, coop::trial::TrialOptions{}, gl);
    while (trial.step()) {
    }
    const coop::trial::TrialOutput out = trial.finish();
    const auto expected_steps =
        static_cast<std::uint64_t>(std::llround(limit_s * sc.timing.physics_hz));
    std::printf("one_trial: %s after %.2f s, %llu physics steps, %d Observer frames\n",
                coop::trial::to_string(out.record.outcome), out.record.sim_time_s,
                static_cast<unsigned long long>(out.physics_steps), out.record.observer_frames);
    if (out.record.outcome != coop::trial::Outcome::kTimeout ||
        out.physics_steps != expected_steps || out.record.observer_frames <= 0) {
      std::fprintf(stderr, "one_trial: expected a timeout after %llu steps with Observer frames\n",
                   static_cast<unsigned long long>(expected_steps));
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "one_trial: %s\n", e.what());
    return 1;
  }
}
