// Whole trials over a lossy link (issue 16): a fixed seed of Experiment A with 30 % of all
// datagrams lost (the Observer's points and the status flags) still succeeds, and faults that
// are off leave the trial exactly as it was.
#include <gtest/gtest.h>

#include "coop/sim/scenario_loader.hpp"
#include "coop/trial/trial.hpp"
#include "sanitizer_skip.hpp"
#include "trial_context.hpp"

namespace coop::trial {
namespace {

TrialOutput exp_a(const std::vector<sim::Override>& overrides, int trial = 0) {
  TrialOptions opt;
  opt.trial = trial;
  return run_trial(sim::load_scenario("scenarios/exp_a.yaml", overrides), opt,
                   coop::test_support::trial_render_context());
}

TEST(LossyLoop, ExpATrialSucceedsWith30PercentLossOnEveryDatagram) {
  SKIP_UNDER_SANITIZERS();
  const TrialOutput out = exp_a({sim::parse_override("link.loss=0.3")});
  EXPECT_EQ(out.record.outcome, Outcome::kSuccess) << out.record.stop_reason;
  const LinkCounts& obs = out.record.observer_link;
  const LinkCounts& peer = out.record.peer_link;
  ASSERT_TRUE(out.record.links_counted);
  // Two robots. Each frame is sent again every control tick (20 Hz against the Observer's 2 Hz):
  // nearly every frame reaches both robots, and none goes stale.
  const auto frames = static_cast<std::uint64_t>(out.record.observer_frames - 1);
  EXPECT_GT(obs.sent, 2 * 9 * frames);
  EXPECT_GE(obs.received, 2 * frames * 98 / 100);
  EXPECT_LE(obs.received + obs.dropped, obs.sent);
  EXPECT_EQ(obs.stale_stops, 0u);
  // Flags: one a tick to the other robot; 30 % of them lost.
  EXPECT_NEAR(static_cast<double>(peer.dropped) / peer.sent, 0.3, 0.02);
  EXPECT_EQ(peer.stale_stops, 0u);
}

TEST(LossyLoop, FaultsOffLeaveTheTrialUnchanged) {
  // 15 simulated seconds (the docked start, squaring up, the first push): it also runs under
  // the sanitizers, where every rendered frame is slow.
  const sim::Override limit = sim::parse_override("experiment.time_limit_s=15");
  const TrialOutput plain = exp_a({limit});
  const TrialOutput zero = exp_a({limit, sim::parse_override("link={loss: 0, duplicate: 0}")});
  EXPECT_EQ(plain.trajectory_hash, zero.trajectory_hash);
  EXPECT_EQ(plain.transitions.size(), zero.transitions.size());
  // The perfect link delivers everything and counts it.
  EXPECT_EQ(plain.record.observer_link.dropped, 0u);
  EXPECT_EQ(plain.record.observer_link.received, plain.record.observer_link.sent);
  EXPECT_GT(plain.record.peer_link.sent, 0u);
  // Faults on are seeded: the same trial repeats exactly (here even the same as without
  // faults: in these 15 s no decision came late enough to change, though 30 % were lost).
  const sim::Override loss = sim::parse_override("link.loss=0.3");
  const TrialOutput lossy = exp_a({limit, loss}), again = exp_a({limit, loss});
  EXPECT_EQ(lossy.trajectory_hash, again.trajectory_hash);
  EXPECT_GT(lossy.record.peer_link.dropped, lossy.record.peer_link.sent / 5);
  EXPECT_EQ(lossy.record.peer_link.dropped, again.record.peer_link.dropped);
}

TEST(LossyLoop, DuplicatedReorderedAndDelayedDatagramsOverUdp) {
  SKIP_UNDER_SANITIZERS();
  // The UDP link (real loopback sockets) with every fault at once, for 30 simulated seconds.
  const TrialOutput out =
      exp_a({sim::parse_override("experiment.time_limit_s=30"),
             sim::parse_override("observer.use_network=true"),
             sim::parse_override("link={loss: 0.3, duplicate: 0.2, reorder: 0.2, delay_s: 0.05}")});
  EXPECT_NE(out.record.outcome, Outcome::kError) << out.record.stop_reason;
  const LinkCounts& obs = out.record.observer_link;
  EXPECT_GT(obs.received, 0u);
  EXPECT_GT(obs.dropped, obs.sent / 5);  // lost, and copies and overtaken ones rejected
  EXPECT_GT(out.record.peer_link.received, 0u);
  EXPECT_GT(out.record.box_moved_m, 0.05);  // they pushed
}

TEST(LossyLoop, AScenarioWithoutRobotsFailsBeforeItStarts) {
  try {
    run_trial(sim::load_scenario_text("arena: {name: empty}\n", "norobots.yaml"), TrialOptions{},
              coop::test_support::trial_render_context());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("norobots.yaml: robots: none given"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace coop::trial
