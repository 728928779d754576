// The k-of-N push vote in whole trials (issue 17, docs/future-work.md): with two robots a vote
// of two is the thesis's rule (every peer WAITING), so fixed seeds of A and B give the same
// transitions and trace as the default; three robots vote over the in-process board and over
// UDP loopback sockets. Projected sensing: the vote is about the status link, not the pixels.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "coop/sim/scenario_loader.hpp"
#include "coop/trial/trial.hpp"
#include "sanitizer_skip.hpp"
#include "trial_context.hpp"

namespace coop::trial {
namespace {

TrialOutput run(const char* file, int trial, std::vector<std::string> sets) {
  std::vector<sim::Override> overrides = {sim::parse_override("observer.mode=projected"),
                                          sim::parse_override("eye.mode=projected")};
  for (const std::string& s : sets) overrides.push_back(sim::parse_override(s));
  TrialOptions opt;
  opt.trial = trial;
  return run_trial(sim::load_scenario(file, overrides), opt,
                   coop::test_support::trial_render_context());
}

std::string transition_log(const TrialOutput& out) {
  std::string log;
  for (const RobotTransition& t : out.transitions) {
    log += std::to_string(t.robot_id) + " " + std::to_string(t.transition.time_s) + " " +
           to_string(t.transition.from) + " > " + to_string(t.transition.to) + " (" +
           t.transition.stimulus + ")\n";
  }
  return log;
}

// Two robots always hear each other on the perfect board from the first tick, so "k = 2 of 2
// WAITING" and "every peer WAITING" agree on every tick. (They differ only for a robot that has
// never heard its peer: the default pushes alone then, a vote of two does not.)
TEST(PushVote, TwoRobotsVotingTwoReproduceTheDefaultTransitionsAndTraces) {
  SKIP_UNDER_SANITIZERS();
  for (const char* file : {"scenarios/exp_a.yaml", "scenarios/exp_b.yaml"}) {
    for (int trial : {0, 1, 2}) {
      SCOPED_TRACE(std::string(file) + " trial " + std::to_string(trial));
      const TrialOutput plain = run(file, trial, {});
      const TrialOutput vote = run(file, trial, {"behavior.push_vote_k=2"});
      ASSERT_GT(plain.transitions.size(), 10u);
      EXPECT_EQ(transition_log(plain), transition_log(vote));
      EXPECT_EQ(plain.trajectory_hash, vote.trajectory_hash);
      // Pushes are counted (and written) only with the vote on: the default record is unchanged.
      EXPECT_FALSE(plain.record.pushes_counted);
      ASSERT_TRUE(vote.record.pushes_counted);
      EXPECT_GT(vote.record.pushes, 2);
    }
  }
}

TEST(PushVote, ThreeRobotsVotingTwoPushTheLongBoxHomeOverTheBoardAndOverUdp) {
  SKIP_UNDER_SANITIZERS();
  for (bool udp : {false, true}) {
    SCOPED_TRACE(udp ? "UDP loopback" : "in-process board");
    std::vector<std::string> sets = {"behavior.push_vote_k=2"};
    if (udp) sets.push_back("observer.use_network=true");
    // Trial 3: a clear run in both modes (pixels 187 s, projected 128 s). Trial 0 is at the
    // edge in pixels (540 s of 600) and times out projected since the wide eye counts its
    // corner smear (docs/experiments.md): a test of the vote, not of one hard start.
    const TrialOutput out = run("scenarios/future/vote_a_n3.yaml", 3, sets);
    EXPECT_EQ(out.record.outcome, Outcome::kSuccess) << out.record.stop_reason;
    EXPECT_GT(out.record.pushes, 3);
    if (udp) {
      // Every status datagram was the current version and authentic.
      EXPECT_GT(out.record.peer_link.received, 0u);
      EXPECT_EQ(out.record.peer_link.dropped, 0u);
    }
  }
}

}  // namespace
}  // namespace coop::trial
