// The real robot program in the loop: coop-robot (its main loop, watchdog, camera thread, UDP
// link and robot file), built from its own sources against the simulator-libkhepera, drives a
// short paced trial. Asserts what must hold on any machine, not timing.
#include <gtest/gtest.h>

#include "../scenario/temp_files.hpp"
#include "coop/sim/scenario_loader.hpp"
#include "coop/trial/realtime_trial.hpp"
#include "trial_context.hpp"

namespace {

coop::sim::Scenario short_push(double seconds) {
  return coop::sim::load_scenario(
      "scenarios/ci_robot_in_loop.yaml",
      {coop::sim::parse_override("experiment.time_limit_s=" + std::to_string(seconds))});
}

// Two coop-robot processes on the simulator-libkhepera, their files in `files`.
coop::trial::RealtimeOptions robots_on_sim(const coop::sim::testing::TempFiles& files) {
  coop::trial::RealtimeOptions o;
  o.robot_command = {COOP_ROBOT_ON_SIM};
  o.work_dir = files.path("robots");
  // The plumbing is under test, not the machine: ctest runs without coop's SCHED_RR, alongside
  // other tests, so a 0.2 s watchdog could fire on a busy machine.
  o.robot_watchdog_s = 2.0;
  return o;
}

TEST(RobotInLoop, TwoCoopRobotProcessesRunAndStopCleanly) {
  coop::sim::testing::TempFiles files;
  const coop::trial::RealtimeOptions o = robots_on_sim(files);
  const auto out = coop::trial::run_realtime_trial(short_push(6.0), o,
                                                   coop::test_support::trial_render_context());
  const auto& rt = out.realtime;
  EXPECT_NEAR(rt.sim_s, 6.0, 0.02);
  EXPECT_EQ(out.trial.record.outcome, coop::trial::Outcome::kTimeout);  // 6 s is too short
  EXPECT_TRUE(rt.clean_shutdown());
  ASSERT_EQ(rt.robots.size(), 2u);
  for (const auto& r : rt.robots) {
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_NE(r.stop_line.find("safe stop (signal)"), std::string::npos) << r.stop_line;
    EXPECT_TRUE(r.observer.parsed);
    EXPECT_GT(r.observer.accepted, 0u);
    EXPECT_EQ(r.observer.unauthenticated + r.observer.malformed, 0u);
    EXPECT_EQ(r.observer.lost + r.peers.lost, 0u);  // no link.* faults in the scenario
    EXPECT_GT(r.peers.accepted, 0u);
    EXPECT_GT(r.library.requests, 50u);  // wheel commands and IR reads every tick
    EXPECT_GT(r.library.frames, 0u);
  }
  // The robots' logged transitions become the trial's (docked start: REPOSITION first).
  ASSERT_FALSE(out.trial.transitions.empty());
  EXPECT_EQ(out.trial.transitions.front().transition.from, coop::BehaviorState::kReposition);
  EXPECT_GE(out.trial.trace.samples.size(), 10u);  // the Observer at 2 Hz for 6 s, and the end
}

TEST(RobotInLoop, TheScenariosLinkFaultsReachTheRobots) {
  coop::sim::testing::TempFiles files;
  const coop::trial::RealtimeOptions o = robots_on_sim(files);
  coop::sim::Scenario sc = short_push(4.0);
  sc.link.loss = 0.5;
  const auto out =
      coop::trial::run_realtime_trial(sc, o, coop::test_support::trial_render_context());
  ASSERT_EQ(out.realtime.robots.size(), 2u);
  for (const auto& r : out.realtime.robots) {
    ASSERT_TRUE(r.peers.parsed);
    // Status flags go out on change and every 0.1 s: some 20 by the last status line, half of
    // them lost (all kept, or all lost, has odds of about one in a million).
    EXPECT_GT(r.peers.lost, 0u) << r.log_file;
    EXPECT_GT(r.peers.accepted, 0u) << r.log_file;
  }
}

TEST(RobotInLoop, ARobotThatDiesAtStartIsReported) {
  coop::sim::testing::TempFiles files;
  coop::trial::RealtimeOptions o;
  o.robot_command = {"sh", "-c", "exit 5"};  // the robot file becomes $0: ignored
  o.work_dir = files.path("robots");
  try {
    coop::trial::run_realtime_trial(short_push(2.0), o, coop::test_support::trial_render_context());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("exited with code 5 before connecting"), std::string::npos)
        << e.what();
  }
}

TEST(RobotInLoop, ARobotThatNeverConnectsTimesOut) {
  coop::sim::testing::TempFiles files;
  coop::trial::RealtimeOptions o;
  o.robot_command = {"sleep", "30"};
  o.work_dir = files.path("robots");
  o.startup_timeout_s = 0.3;
  EXPECT_THROW(coop::trial::run_realtime_trial(short_push(2.0), o,
                                               coop::test_support::trial_render_context()),
               std::runtime_error);
}

}  // namespace
