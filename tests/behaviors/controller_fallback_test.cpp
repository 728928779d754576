// The Observer lost (observer_fallback): the robots carry on with their own eye and IR on the last
// good Δ decision, stop where only the Observer can judge, and return to it when it comes back.
#include <gtest/gtest.h>

#include "rig.hpp"

namespace coop {
namespace {

using test::pushing;
using test::Rig;

// Docked, aligned (Δ = 0: the goal straight above the box's middle), the peer WAITING, the
// fallback on, waiting to push.
void cooperating_with_fallback(Rig& rig) {
  rig.params.observer_fallback = 1;
  rig.robot.set_peer(2, Status::kWaiting, 0.0);
  test::set_docked(rig.robot);
  rig.start(BehaviorState::kReadyToPush);
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kCooperativePush, 0.5));
}

// Ticks through one push from its start to its end; its length, s.
double one_push_s(Rig& rig) {
  if (!rig.run_until([&] { return pushing(rig); }, 5.0)) return 0.0;
  double pushed = 0.0;
  while (pushing(rig) && pushed < 100.0) {
    pushed += rig.dt_s;
    rig.tick();
  }
  return pushed;
}

bool stopped_at_some_point(const Rig& rig) {
  for (const Transition& t : rig.controller->transitions())
    if (t.to == BehaviorState::kStopped) return true;
  return false;
}

TEST(ObserverFallback, OffTheRobotStopsAsTheThesisSays) {
  Rig rig;
  rig.robot.set_peer(2, Status::kWaiting, 0.0);
  test::set_docked(rig.robot);
  rig.start(BehaviorState::kReadyToPush);
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kCooperativePush, 0.5));
  rig.observer_live = false;
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kStopped, rig.params.observer_max_age_s + 0.2));
  EXPECT_EQ(rig.last_transition().stimulus, "observer stale");
}

TEST(ObserverFallback, BlindPushesAgainOnTheLastGoodT) {
  Rig rig;
  cooperating_with_fallback(rig);
  const double t = one_push_s(rig);
  ASSERT_GT(t, 0.0);
  rig.observer_live = false;  // the Observer dies while the robot settles
  // Blind: the settle needs no frame, the push counts as progress, and the next one starts on
  // the last good D1, D2 (the same T), with the peer, again and again.
  for (int push = 0; push < 3; ++push) {
    EXPECT_NEAR(one_push_s(rig), t, rig.dt_s + 1e-9) << push;
    EXPECT_EQ(rig.state(), BehaviorState::kCooperativePush) << push;
  }
  EXPECT_FALSE(stopped_at_some_point(rig));
}

TEST(ObserverFallback, BlindWaitsForThePeerLikeEver) {
  Rig rig;
  cooperating_with_fallback(rig);
  rig.params.peer_wait_timeout_s = 15.0;
  rig.observer_live = false;
  rig.robot.set_peer(2, Status::kInactive, 0.0);  // the peer is not ready: no push alone
  rig.run_for(3.0);
  EXPECT_EQ(rig.state(), BehaviorState::kCooperativePush);
  EXPECT_FALSE(pushing(rig));
  EXPECT_EQ(rig.robot.last_status(), Status::kWaiting);
  rig.robot.set_peer(2, Status::kWaiting, rig.now_s);
  EXPECT_GT(one_push_s(rig), 0.0);
}

TEST(ObserverFallback, BacksOffToReDockAfterABlindPush) {
  Rig rig;
  rig.params.backoff_after_push = 1;
  cooperating_with_fallback(rig);
  rig.observer_live = false;
  rig.run_for(rig.params.observer_max_age_s + 0.1);
  ASSERT_GT(one_push_s(rig), 0.0);
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kBackoff, 2.0));
  EXPECT_EQ(rig.last_transition().stimulus, "blind push done: back off to see the box");
  EXPECT_FALSE(stopped_at_some_point(rig));
}

TEST(ObserverFallback, ReDocksOnItsEyeAndIrAndKeepsTheLastAlignedDecision) {
  Rig rig;
  cooperating_with_fallback(rig);
  rig.robot.set_peer(2, Status::kInactive, rig.now_s);  // not ready yet: we wait
  rig.observer_live = false;
  rig.run_for(rig.params.observer_max_age_s + 0.2);
  rig.robot.set_front_ir(100, 100, 100);  // the box moved away while we waited
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kBackoff, 0.5));
  rig.robot.set_frame(test::red_patch_frame(86, 106));  // backed off: the eye sees a marker
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kApproach, 3.0));
  rig.robot.set_front_ir(300, 400, 300);  // near the face: REPOSITION creeps on the IR
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kReposition, 0.5));
  rig.tick();
  EXPECT_GT(rig.robot.wheels().left_mps, 0.0);
  test::set_docked(rig.robot);
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kCooperativePush, 2.0));
  EXPECT_EQ(rig.last_transition().from, BehaviorState::kReadyToPush);
  EXPECT_EQ(rig.last_transition().stimulus, "observer lost: last delta aligned");
  EXPECT_FALSE(stopped_at_some_point(rig));
}

TEST(ObserverFallback, AligningNeedsTheObserverStopsAndResumes) {
  Rig rig;
  rig.params.observer_fallback = 1;
  test::set_docked(rig.robot);
  rig.set_goal_shift(100.0);  // Δ ≈ 83 px: ALIGN BOX
  rig.start(BehaviorState::kReadyToPush);
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kAlignBox, 0.5));
  rig.observer_live = false;
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kStopped, rig.params.observer_max_age_s + 0.2));
  rig.run_for(5.0);
  EXPECT_EQ(rig.state(), BehaviorState::kStopped);
  rig.observer_live = true;
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kAlignBox);
  EXPECT_EQ(rig.last_transition().stimulus, "observer fresh");
}

TEST(ObserverFallback, TheBoundEndsInStoppedAndTheObserverResumes) {
  Rig rig;
  cooperating_with_fallback(rig);
  rig.params.observer_fallback_max_s = 3.0;
  rig.start(BehaviorState::kReadyToPush);
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kCooperativePush, 0.5));
  rig.observer_live = false;
  const double lost = rig.now_s;
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kStopped, 10.0));
  // Stale after observer_max_age_s, blind for observer_fallback_max_s more, then it stops.
  EXPECT_NEAR(rig.now_s - lost, rig.params.observer_max_age_s + 3.0, 2 * rig.dt_s);
  rig.tick();
  EXPECT_EQ(rig.robot.wheels().left_mps, 0.0);
  rig.observer_live = true;
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kCooperativePush);
  EXPECT_EQ(rig.last_transition().stimulus, "observer fresh");
}

TEST(ObserverFallback, NoGoodFrameEverStopsEvenWithTheFallback) {
  Rig rig;
  rig.params.observer_fallback = 1;
  rig.observer_live = false;
  rig.robot.observer().seq = 0;
  rig.start(BehaviorState::kApproach);
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kStopped);
}

TEST(ObserverFallback, BlindStalePointsAreNotUsedForTheSideTest) {
  Rig rig;
  cooperating_with_fallback(rig);
  // Our marker on the goal side of the box in the last frame: with fresh points a red sighting
  // would send us round the box; blind, that frame says nothing about now: approach.
  ObserverPoints p = rig.robot.observer();
  p.robots = {RobotPoint{rig.robot.id(), PixelPoint{500.0, 200.0, true}}};
  rig.robot.set_observer(p);
  rig.robot.set_peer(2, Status::kInactive, rig.now_s);
  rig.tick();
  rig.observer_live = false;
  rig.run_for(rig.params.observer_max_age_s + 0.2);
  rig.robot.set_front_ir(100, 100, 100);
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kBackoff, 0.5));
  rig.robot.set_frame(test::red_patch_frame(86, 106));
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kApproach, 3.0));
  EXPECT_EQ(rig.last_transition().stimulus, "red seen");
}

}  // namespace
}  // namespace coop
