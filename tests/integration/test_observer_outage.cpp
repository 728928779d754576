// Whole trials with the Observer failing (issue 17, item 3; experiment.observer_outage): without
// a fallback the robots stop and wait; with behavior.observer_fallback 1 they carry on with their
// own eye and IR, and return to the Observer when it comes back.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "coop/sim/scenario_loader.hpp"
#include "coop/trial/trial.hpp"
#include "sanitizer_skip.hpp"
#include "trial_context.hpp"

namespace coop::trial {
namespace {

TrialOutput trial_of(const char* file, std::vector<std::string> sets, int trial = 0) {
  std::vector<sim::Override> overrides;
  for (const std::string& s : sets) overrides.push_back(sim::parse_override(s));
  TrialOptions opt;
  opt.trial = trial;
  return run_trial(sim::load_scenario(file, overrides), opt,
                   coop::test_support::trial_render_context());
}

int transitions_with(const TrialOutput& out, const std::string& stimulus, double after_s = 0.0) {
  int n = 0;
  for (const RobotTransition& t : out.transitions)
    if (t.transition.stimulus == stimulus && t.transition.time_s >= after_s) ++n;
  return n;
}

double share(const TrialOutput& out, BehaviorState s) {
  return out.record.time_share[static_cast<std::size_t>(s)];
}

TEST(ObserverOutage, ExpALostAt30sStillReachesTheGoalOnTheRobotsOwnEyeAndIr) {
  SKIP_UNDER_SANITIZERS();
  // The shipped scenario and sensing (rendered frames, the real pipeline); trial 0, seed 1001.
  const TrialOutput out = trial_of("scenarios/exp_a.yaml", {"experiment.observer_outage.start_s=30",
                                                            "behavior.observer_fallback=1"});
  EXPECT_EQ(out.record.outcome, Outcome::kSuccess) << out.record.stop_reason;
  EXPECT_EQ(out.record.stop_reason, "box touches goal");
  EXPECT_GT(out.record.sim_time_s, 60.0);  // most of the way without the Observer
  // The robots never stopped: they re-docked and pushed blind, on the last aligned decision.
  EXPECT_EQ(out.record.observer_link.stale_stops, 0u);
  EXPECT_EQ(share(out, BehaviorState::kStopped), 0.0);
  EXPECT_GE(transitions_with(out, "blind push done: back off to see the box"), 4);
  EXPECT_GE(transitions_with(out, "observer lost: last delta aligned"), 4);
}

TEST(ObserverOutage, WithoutAFallbackTheRobotsStopAndWait) {
  SKIP_UNDER_SANITIZERS();
  const TrialOutput out =
      trial_of("scenarios/exp_a.yaml",
               {"experiment.observer_outage.start_s=20", "experiment.time_limit_s=80",
                "observer.mode=projected", "eye.mode=projected"});
  EXPECT_EQ(out.record.outcome, Outcome::kTimeout);
  EXPECT_EQ(out.record.observer_link.stale_stops, 2u);  // each robot once, for good
  // Stale within observer_max_age_s of the last frame, then still for the rest of the trial.
  EXPECT_GT(share(out, BehaviorState::kStopped), 0.7);
  EXPECT_EQ(transitions_with(out, "observer fresh", 20.0), 0);
  // The trial itself still measured: the trace has the box through the outage.
  ASSERT_FALSE(out.trace.samples.empty());
  EXPECT_TRUE(out.trace.samples.back().marker_a.valid);
  EXPECT_GT(out.trace.samples.back().time_s, 70.0);
}

TEST(ObserverOutage, TheRobotsReturnToTheObserverWhenItComesBack) {
  SKIP_UNDER_SANITIZERS();
  for (const char* fallback : {"0", "1"}) {
    const TrialOutput out = trial_of(
        "scenarios/exp_a.yaml",
        {"experiment.observer_outage={start_s: 30, duration_s: 20}", "observer.mode=projected",
         "eye.mode=projected", std::string("behavior.observer_fallback=") + fallback});
    EXPECT_EQ(out.record.outcome, Outcome::kSuccess) << fallback << out.record.stop_reason;
    if (std::string(fallback) == "0") {
      // Stopped within a second of the last frame, each robot, and resumed on the first new one.
      EXPECT_EQ(out.record.observer_link.stale_stops, 2u);
      EXPECT_EQ(transitions_with(out, "observer fresh", 50.0), 2);
    } else {
      EXPECT_EQ(out.record.observer_link.stale_stops, 0u);
      // Blind pushes only inside the window; after it the pushes are judged by the Observer.
      int blind_after = 0;
      for (const RobotTransition& t : out.transitions)
        if (t.transition.stimulus == "blind push done: back off to see the box" &&
            t.transition.time_s > 51.0)
          ++blind_after;
      EXPECT_EQ(blind_after, 0);
      EXPECT_GE(transitions_with(out, "push done: back off to see the box", 51.0), 1);
    }
  }
}

TEST(ObserverOutage, WithoutAnOutageTheFallbackChangesNothing) {
  SKIP_UNDER_SANITIZERS();
  const std::vector<std::string> projected = {"observer.mode=projected", "eye.mode=projected"};
  std::vector<std::string> on = projected;
  on.push_back("behavior.observer_fallback=1");  // never used: the Observer never fails
  const TrialOutput plain = trial_of("scenarios/exp_b.yaml", projected, 1);
  const TrialOutput with_key = trial_of("scenarios/exp_b.yaml", on, 1);
  EXPECT_EQ(plain.trajectory_hash, with_key.trajectory_hash);
  EXPECT_EQ(plain.transitions.size(), with_key.transitions.size());
}

}  // namespace
}  // namespace coop::trial
