// Whole trials in the closed loop: behaviours, physics, rendered eyes, the Observer's rendered
// frames through the real pipeline. These are the slowest tests of the area (real trials).
#include <gtest/gtest.h>

#include "coop/sim/scenario_loader.hpp"
#include "coop/trial/trial.hpp"
#include "sanitizer_skip.hpp"
#include "trial_context.hpp"

namespace coop::trial {
namespace {

// Trial `trial` of a shipped scenario, as `coop run FILE --trial K` runs it.
TrialOutput shipped_trial(const char* file, int trial) {
  TrialOptions opt;
  opt.trial = trial;
  return run_trial(sim::load_scenario(file), opt, coop::test_support::trial_render_context());
}

TEST(ClosedLoop, ExpATrialReachesTheGoalWithinItsTimeLimit) {
  SKIP_UNDER_SANITIZERS();
  // The scenario as shipped: docked start, stop when the box touches the goal.
  const TrialOutput out = shipped_trial("scenarios/exp_a.yaml", 0);
  EXPECT_EQ(out.record.outcome, Outcome::kSuccess) << out.record.stop_reason;
  EXPECT_EQ(out.record.stop_reason, "box touches goal");
  EXPECT_LT(out.record.sim_time_s,
            sim::load_scenario("scenarios/exp_a.yaml").experiment.time_limit_s);
  // The box went most of the way: the Observer and the truth agree it ended near the goal.
  EXPECT_LT(out.record.truth.final_distance_mm, 600.0);
  EXPECT_GT(out.record.truth.path_efficiency, 0.5);
  EXPECT_GT(out.record.observer_valid_fraction, 0.8);
  EXPECT_GT(out.record.time_share[static_cast<std::size_t>(BehaviorState::kCooperativePush)], 0.0);
}

// A short trial (8 simulated seconds) of a randomised experiment.
TrialOutput short_trial(std::uint64_t base_seed) {
  const sim::Scenario sc =
      sim::load_scenario("scenarios/exp_d.yaml", {{"experiment.time_limit_s", "8"}});
  TrialOptions opt;
  opt.trial = 2;
  opt.base_seed = base_seed;
  return run_trial(sc, opt, coop::test_support::trial_render_context());
}

TEST(ClosedLoop, ExpCTrialReachesTheGoalAcrossArena2) {
  SKIP_UNDER_SANITIZERS();
  // Arena 2, red cubes, the box from the near corner to the far end: trial 2 (seed 3003) is one
  // the shipped files complete (docs/calibration.md, "Validation"); a few seconds of wall time.
  const TrialOutput out = shipped_trial("scenarios/exp_c.yaml", 2);
  EXPECT_EQ(out.record.outcome, Outcome::kSuccess) << out.record.stop_reason;
  EXPECT_EQ(out.record.stop_reason, "box centroid within 40 px of goal");
  EXPECT_GT(out.record.box_moved_m, 4.0);  // most of the arena's 6.7 m
  EXPECT_GT(out.record.markers_valid_fraction, 0.95);
}

TEST(ClosedLoop, ExpELoneRobotDocksWithoutShovingTheBox) {
  SKIP_UNDER_SANITIZERS();
  // Trial 0 (seed 5001): found, approached and docked behind the box, which stays where it was.
  const TrialOutput out = shipped_trial("scenarios/exp_e.yaml", 0);
  EXPECT_EQ(out.record.outcome, Outcome::kSuccess) << out.record.stop_reason;
  EXPECT_LT(out.record.box_moved_m, 0.02);
  EXPECT_LT(out.record.box_turned_deg, 2.0);
}

TEST(ClosedLoop, SameSeedSameTrajectoryOtherSeedDiffers) {
  const TrialOutput a = short_trial(77), b = short_trial(77), c = short_trial(78);
  ASSERT_GT(a.trace.samples.size(), 10u);
  EXPECT_EQ(a.trajectory_hash, b.trajectory_hash);
  EXPECT_EQ(a.record.seed, 79u);  // base + trial index
  EXPECT_EQ(a.trace.samples.back().box.x, b.trace.samples.back().box.x);
  EXPECT_EQ(a.transitions.size(), b.transitions.size());
  EXPECT_NE(a.trajectory_hash, c.trajectory_hash);
  EXPECT_NE(a.record.start_box.x, c.record.start_box.x);
}

TEST(ClosedLoop, DockedRobotsStartBehindTheBoxAndPush) {
  const sim::Scenario sc =
      sim::load_scenario("scenarios/exp_a.yaml", {{"experiment.time_limit_s", "20"}});
  const TrialOutput out = run_trial(sc, TrialOptions{}, coop::test_support::trial_render_context());
  ASSERT_FALSE(out.trace.samples.empty());
  const TraceSample& first = out.trace.samples.front();
  const TraceSample& last = out.trace.samples.back();
  // The goal is at +y: the robots start below the box, and the box moves towards the goal.
  for (const sim::Pose2& r : first.robots) EXPECT_LT(r.y, first.box.y);
  EXPECT_GT(last.box.y, first.box.y + 0.05);
  EXPECT_EQ(out.record.outcome, Outcome::kTimeout);
  EXPECT_EQ(out.record.stop_reason, "time limit");
}

}  // namespace
}  // namespace coop::trial
