// ALIGN BOX and COOPERATIVE PUSH: turns, yields, the peer handshake and the push duration T.
#include <gtest/gtest.h>

#include <cmath>

#include "rig.hpp"

namespace coop {
namespace {

using test::pushing;
using test::Rig;

// With the rig's markers at (400, 300), (600, 300) and the goal at (500 + s, 100):
// Δ(0) = 0, Δ(50) ≈ 43.8, Δ(60) ≈ 52.1, Δ(100) ≈ 82.8 px.
constexpr double kShiftAligned = 0.0;
constexpr double kShiftSmall = 60.0;
constexpr double kShiftMid = 50.0;
constexpr double kShiftLarge = 100.0;

// Docked at the box with the given goal shift, ticked into ALIGN BOX.
void start_aligning(Rig& rig, double shift_px) {
  test::set_docked(rig.robot);
  rig.set_goal_shift(shift_px);
  rig.start(BehaviorState::kReadyToPush);
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kAlignBox, 0.5));
}

// Shows the Observer the box `px` pixels nearer the goal (above it), still aligned.
void box_came_nearer(Rig& rig, double px) {
  ObserverPoints p = rig.robot.observer();
  p.marker_a.y_px -= px;
  p.marker_b.y_px -= px;
  rig.robot.set_observer(p);
}

// Runs an ALIGN push to its end, then shows the Observer the box with a new goal shift.
void finish_push(Rig& rig, double new_shift_px) {
  rig.run_until([&] { return !pushing(rig); }, rig.params.align_push_s + 1.0);
  rig.set_goal_shift(new_shift_px);
}

TEST(AlignBox, PushesAloneWhenNoPeerIsActive) {
  Rig rig;
  rig.robot.set_peer(2, Status::kInactive, 0.0);
  start_aligning(rig, kShiftLarge);
  rig.tick();
  EXPECT_EQ(rig.controller->status(), Status::kActive);
  EXPECT_EQ(rig.robot.last_status(), Status::kActive);
  EXPECT_TRUE(pushing(rig));
  EXPECT_NEAR(rig.robot.wheels().left_mps, rig.params.push_speed_mps, 1e-12);
}

TEST(AlignBox, YieldsAfterAPushThatMadeDeltaGrow) {
  Rig rig;
  start_aligning(rig, kShiftMid);
  rig.tick();
  ASSERT_TRUE(pushing(rig));
  finish_push(rig, kShiftLarge);
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kBackoff, 2.0));
  EXPECT_EQ(rig.last_transition().from, BehaviorState::kAlignBox);
  EXPECT_EQ(rig.last_transition().stimulus, "delta did not shrink: yield");
  EXPECT_EQ(rig.controller->status(), Status::kInactive);
  rig.tick();
  EXPECT_EQ(rig.robot.last_status(), Status::kInactive);
}

TEST(AlignBox, ContinuesWhenDeltaShrank) {
  Rig rig;
  start_aligning(rig, kShiftLarge);
  rig.tick();
  finish_push(rig, kShiftSmall);
  // After the settle time and a fresh frame it pushes again, still ACTIVE.
  ASSERT_TRUE(rig.run_until([&] { return pushing(rig); }, 2.0));
  EXPECT_EQ(rig.state(), BehaviorState::kAlignBox);
  EXPECT_EQ(rig.controller->status(), Status::kActive);
  EXPECT_NEAR(rig.controller->last_measure().delta_px, 52.1, 0.1);
}

TEST(AlignBox, SquaresUpToTheTurnedFaceBeforePushingAgain) {
  Rig rig;
  rig.robot.set_peer(2, Status::kInactive, 0.0);
  start_aligning(rig, kShiftLarge);
  rig.tick();
  // The box turned under the robot: its left diagonal is now much nearer the face.
  rig.run_until([&] { return !pushing(rig); }, rig.params.align_push_s + 1.0);
  rig.robot.set_front_ir(1000, 950, 650);
  rig.set_goal_shift(kShiftSmall);
  // It turns left in place, keeping the turn (ACTIVE), instead of pushing on askew.
  ASSERT_TRUE(rig.run_until([&] { return rig.robot.wheels().left_mps < 0.0; }, 2.0));
  EXPECT_GT(rig.robot.wheels().right_mps, 0.0);
  EXPECT_EQ(rig.state(), BehaviorState::kAlignBox);
  EXPECT_EQ(rig.controller->status(), Status::kActive);
  // Square again: the next push follows.
  test::set_docked(rig.robot);
  ASSERT_TRUE(rig.run_until([&] { return pushing(rig); }, 1.0));
  EXPECT_EQ(rig.controller->status(), Status::kActive);
}

TEST(AlignBox, RememberedWrongEndLeavesOneTurnToThePeer) {
  Rig rig;
  rig.params.remember_wrong_end = 1;
  start_aligning(rig, kShiftMid);
  rig.tick();
  ASSERT_TRUE(pushing(rig));
  finish_push(rig, kShiftLarge);  // Δ grew: the wrong end
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kBackoff, 2.0));
  // Back at the box, tilted the same way: it does not push, it waits for the peer.
  rig.robot.set_frame(test::red_patch_frame(86, 106));
  test::set_docked(rig.robot);
  rig.set_goal_shift(kShiftMid);
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kAlignBox, 3.0));
  // Without the memory it would push once the yield hold-off ends, within align_yield_s.
  EXPECT_FALSE(rig.run_until([&] { return pushing(rig); }, rig.params.align_yield_s + 1.0));
  EXPECT_EQ(rig.state(), BehaviorState::kAlignBox);
  // The peer did nothing: the next turn is tried again by trial.
  ASSERT_TRUE(rig.run_until([&] { return pushing(rig); }, 2 * rig.params.align_yield_s + 2.0));
}

// After a wrong-end push (Δ grew) and the BACKOFF, the robot is docked in ALIGN BOX again;
// returns the time it got there.
double yield_and_redock(Rig& rig) {
  start_aligning(rig, kShiftMid);
  rig.tick();
  EXPECT_TRUE(pushing(rig));
  finish_push(rig, kShiftLarge);
  EXPECT_TRUE(rig.run_until_state(BehaviorState::kBackoff, 2.0));
  rig.robot.set_frame(test::red_patch_frame(86, 106));
  test::set_docked(rig.robot);
  EXPECT_TRUE(rig.run_until_state(BehaviorState::kAlignBox, 3.0));
  return rig.now_s;
}

TEST(AlignBox, DockedYieldLeavesThePeerItsTurnAfterTheRedock) {
  // The hold-off runs from the yield: the BACKOFF and re-dock use it up, and the robot pushes
  // the wrong end again before its peer has had align_yield_s at the box.
  Rig from_yield;
  yield_and_redock(from_yield);
  const double window_s = from_yield.params.align_yield_s - 0.1;
  EXPECT_TRUE(from_yield.run_until([&] { return pushing(from_yield); }, window_s));
  // align_yield_docked: docked again, it leaves the peer align_yield_s for its turn.
  Rig docked;
  docked.params.align_yield_docked = 1;
  const double docked_s = yield_and_redock(docked);
  EXPECT_FALSE(
      docked.run_until([&] { return pushing(docked); }, docked.params.align_yield_s - 0.1));
  EXPECT_EQ(docked.controller->status(), Status::kInactive);
  // The peer did not take it: by trial again.
  ASSERT_TRUE(docked.run_until([&] { return pushing(docked); }, 2.0));
  EXPECT_GE(docked.now_s - docked_s, docked.params.align_yield_s);
}

TEST(AlignBox, AlignedGoesToCooperativePush) {
  Rig rig;
  start_aligning(rig, kShiftMid);
  rig.tick();
  finish_push(rig, kShiftAligned);
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kReadyToPush, 2.0));
  EXPECT_EQ(rig.last_transition().stimulus, "aligned");
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kCooperativePush);
}

TEST(AlignBox, WaitsWhileThePeerIsActive) {
  Rig rig;
  rig.robot.set_peer(2, Status::kActive, 0.0);
  start_aligning(rig, kShiftLarge);
  rig.run_for(3.0);
  EXPECT_EQ(rig.state(), BehaviorState::kAlignBox);
  EXPECT_EQ(rig.controller->status(), Status::kInactive);
  EXPECT_EQ(rig.robot.wheels().left_mps, 0.0);
  EXPECT_EQ(rig.robot.wheels().right_mps, 0.0);
  // The peer's push moves the box: our IR changes.
  rig.robot.set_front_ir(980, 1000 - static_cast<int>(rig.params.ir_change_threshold) - 50, 975);
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kReposition);
  EXPECT_EQ(rig.last_transition().stimulus, "IR changed: box moved");
}

TEST(AlignBox, TakesTheTurnWhenThePeerStops) {
  Rig rig;
  rig.robot.set_peer(2, Status::kActive, 0.0);
  start_aligning(rig, kShiftLarge);
  rig.run_for(1.0);
  rig.robot.set_peer(2, Status::kInactive, rig.now_s);
  ASSERT_TRUE(rig.run_until([&] { return pushing(rig); }, 1.0));
  EXPECT_EQ(rig.controller->status(), Status::kActive);
}

// A peer that falls silent while ACTIVE (its datagrams lost, or the robot dead) cannot hold us
// waiting: after peer_max_age_s its flag counts as INACTIVE, and we take the turn.
TEST(AlignBox, ASilentActivePeerExpiresAndWeTakeTheTurn) {
  Rig rig;
  rig.peers_live = false;
  rig.robot.set_peer(2, Status::kActive, 0.0);
  start_aligning(rig, kShiftLarge);
  rig.run_for(0.5 * rig.params.peer_max_age_s);
  EXPECT_FALSE(pushing(rig));
  EXPECT_EQ(rig.controller->peer_flags_expired(), 0);
  ASSERT_TRUE(rig.run_until([&] { return pushing(rig); }, rig.params.peer_max_age_s + 1.0));
  EXPECT_EQ(rig.controller->status(), Status::kActive);
  EXPECT_EQ(rig.controller->peer_flags_expired(), 1);
  // Heard again: fresh, and it counts as ACTIVE once more.
  rig.robot.set_peer(2, Status::kActive, rig.now_s);
  rig.peers_live = true;
  rig.tick();
  EXPECT_EQ(rig.controller->peer_flags_expired(), 1);
}

// A silent WAITING peer cannot lure us into pushing alone.
TEST(CooperativePush, ASilentWaitingPeerIsNotReady) {
  Rig rig;
  rig.peers_live = false;
  rig.robot.set_peer(2, Status::kWaiting, -10.0);  // last heard 10 s ago
  test::set_docked(rig.robot);
  rig.set_goal_shift(kShiftAligned);
  rig.start(BehaviorState::kReadyToPush);
  rig.run_for(1.0);
  EXPECT_EQ(rig.state(), BehaviorState::kCooperativePush);
  EXPECT_FALSE(pushing(rig));
  EXPECT_EQ(rig.controller->status(), Status::kWaiting);
}

TEST(AlignBox, LowerIdKeepsTheTurnWhenBothStartTogether) {
  Rig rig(2);
  start_aligning(rig, kShiftLarge);
  rig.tick();
  ASSERT_TRUE(pushing(rig));
  rig.robot.set_peer(1, Status::kActive, rig.now_s);  // robot 1 went ACTIVE in the same instant
  rig.tick();
  EXPECT_FALSE(pushing(rig));
  EXPECT_EQ(rig.controller->status(), Status::kInactive);
  EXPECT_EQ(rig.state(), BehaviorState::kAlignBox);
}

// Docked, aligned, ticked into COOPERATIVE PUSH.
void start_cooperating(Rig& rig) {
  test::set_docked(rig.robot);
  rig.set_goal_shift(kShiftAligned);
  rig.start(BehaviorState::kReadyToPush);
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kCooperativePush, 0.5));
}

// Seconds the wheels push forward from now until they stop.
double measure_push_s(Rig& rig) {
  rig.run_until([&] { return pushing(rig); }, 1.0);
  double pushed = 0.0;
  while (pushing(rig) && pushed < 100.0) {
    pushed += rig.dt_s;
    rig.tick();
  }
  return pushed;
}

TEST(CooperativePush, WaitsForThePeerAndBacksOffOnTimeout) {
  Rig rig;
  rig.params.peer_wait_timeout_s = 3.0;
  rig.robot.set_peer(2, Status::kInactive, 0.0);
  start_cooperating(rig);
  rig.tick();
  EXPECT_EQ(rig.controller->status(), Status::kWaiting);
  EXPECT_EQ(rig.robot.last_status(), Status::kWaiting);
  rig.run_for(2.5);
  EXPECT_EQ(rig.state(), BehaviorState::kCooperativePush);
  EXPECT_FALSE(pushing(rig));
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kBackoff, 1.0));
  EXPECT_EQ(rig.last_transition().stimulus, "peer wait timeout");
  EXPECT_EQ(rig.controller->status(), Status::kInactive);
}

TEST(CooperativePush, BoxMovedWhileWaitingBacksOff) {
  Rig rig;
  rig.robot.set_peer(2, Status::kActive, 0.0);  // the peer is aligning: it moves the box
  start_cooperating(rig);
  rig.run_for(1.0);
  rig.robot.set_front_ir(700, 800, 750);
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kBackoff);
  EXPECT_EQ(rig.last_transition().stimulus, "box moved while waiting");
}

TEST(CooperativePush, BothWaitingPushForT) {
  Rig rig;
  rig.params.push_gain_s_per_px = 0.02;  // mean D = 223.6 px → T = 4.47 s, inside [4, 6]
  rig.robot.set_peer(2, Status::kWaiting, 0.0);
  start_cooperating(rig);
  const double pushed = measure_push_s(rig);
  const double t = 0.02 * std::hypot(100.0, 200.0);
  EXPECT_NEAR(rig.controller->last_push_duration_s(), t, 1e-9);
  EXPECT_NEAR(pushed, t, rig.dt_s + 1e-9);
  EXPECT_EQ(rig.robot.last_status(), Status::kInactive);  // pushing done, settling
}

TEST(CooperativePush, TIsClampedAtBothEnds) {
  for (double gain : {0.001, 0.1}) {
    Rig rig;
    rig.params.push_gain_s_per_px = gain;
    rig.robot.set_peer(2, Status::kWaiting, 0.0);
    start_cooperating(rig);
    const double pushed = measure_push_s(rig);
    const double expected = gain < 0.01 ? rig.params.push_min_s : rig.params.push_max_s;
    EXPECT_DOUBLE_EQ(rig.controller->last_push_duration_s(), expected) << gain;
    EXPECT_NEAR(pushed, expected, rig.dt_s + 1e-9) << gain;
  }
}

TEST(CooperativePush, KeepsPublishingWaitingWhilePushing) {
  Rig rig;
  rig.robot.set_peer(2, Status::kWaiting, 0.0);
  start_cooperating(rig);
  rig.run_until([&] { return pushing(rig); }, 1.0);
  for (int i = 0; i < 20; ++i) {
    rig.tick();
    ASSERT_TRUE(pushing(rig));
    EXPECT_EQ(rig.robot.last_status(), Status::kWaiting);
  }
}

TEST(CooperativePush, ProgressPushesAgainElseReadyToPush) {
  Rig rig;
  rig.robot.set_peer(2, Status::kWaiting, 0.0);
  start_cooperating(rig);
  measure_push_s(rig);
  box_came_nearer(rig, 50);
  ASSERT_TRUE(rig.run_until([&] { return pushing(rig); }, 2.0));
  EXPECT_EQ(rig.state(), BehaviorState::kCooperativePush);
  measure_push_s(rig);
  // Now no progress: back to READY TO PUSH.
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kReadyToPush, 2.0));
  EXPECT_EQ(rig.last_transition().stimulus, "no progress after push");
}

TEST(CooperativePush, BackoffAfterPushRedocksAfterProgress) {
  Rig rig;
  rig.params.backoff_after_push = 1;
  rig.robot.set_peer(2, Status::kWaiting, 0.0);
  start_cooperating(rig);
  measure_push_s(rig);
  box_came_nearer(rig, 50);
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kBackoff, 2.0));
  EXPECT_EQ(rig.last_transition().stimulus, "push done: back off to see the box");
}

// Our robot's top marker in the Observer's points, below the box (the side away from the goal).
void place_self(Rig& rig, double x_px) {
  ObserverPoints p = rig.robot.observer();
  p.robots = {RobotPoint{rig.robot.id(), PixelPoint{x_px, 330.0, true}}};
  rig.robot.set_observer(p);
}

TEST(CooperativePush, BackoffWhenNeededStaysDockedAtItsEnd) {
  Rig rig;
  rig.params.backoff_after_push = 2;
  rig.robot.set_peer(2, Status::kWaiting, 0.0);
  place_self(rig, 420.0);  // a tenth of the way from marker A: at its end
  start_cooperating(rig);
  measure_push_s(rig);
  box_came_nearer(rig, 50);
  ASSERT_TRUE(rig.run_until([&] { return pushing(rig); }, 2.0));
  EXPECT_EQ(rig.state(), BehaviorState::kCooperativePush);
}

TEST(CooperativePush, BackoffWhenNeededBacksOffFromTheMiddleOrWhenNotDocked) {
  for (const bool middle : {true, false}) {
    Rig rig;
    rig.params.backoff_after_push = 2;
    rig.robot.set_peer(2, Status::kWaiting, 0.0);
    place_self(rig, middle ? 500.0 : 420.0);
    start_cooperating(rig);
    measure_push_s(rig);
    box_came_nearer(rig, 50);
    if (!middle) rig.robot.set_front_ir(300, 400, 300);  // the face slid away from the sensors
    ASSERT_TRUE(rig.run_until_state(BehaviorState::kBackoff, 2.0)) << (middle ? "middle" : "IR");
    EXPECT_EQ(rig.last_transition().stimulus, "push done: back off to see the box");
  }
}

TEST(CooperativePush, PushesThatGetNowhereEndInBackoff) {
  Rig rig;
  rig.params.stalled_push_limit = 2;
  rig.robot.set_peer(2, Status::kWaiting, 0.0);
  start_cooperating(rig);
  measure_push_s(rig);  // the box does not move: the first stalled push docks again
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kReadyToPush, 2.0));
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kCooperativePush, 1.0));
  measure_push_s(rig);  // the second in a row: back off and look again
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kBackoff, 2.0));
  EXPECT_EQ(rig.last_transition().stimulus, "pushes made no progress");
}

TEST(CooperativePush, TwoRobotsStartTogether) {
  Rig a(1), b(2);
  for (Rig* r : {&a, &b}) {
    test::set_docked(r->robot);
    r->set_goal_shift(kShiftAligned);
  }
  a.start(BehaviorState::kReadyToPush);
  // b arrives 2 s later.
  b.start(BehaviorState::kReposition);
  b.robot.set_front_ir(500, 600, 500);
  double a_start = -1.0, b_start = -1.0;
  for (int i = 0; i < 200; ++i) {
    if (i == 40) test::set_docked(b.robot);
    mock::link_peers(a.robot, b.robot, a.now_s);
    a.tick();
    b.tick();
    if (a_start < 0.0 && pushing(a)) a_start = a.now_s;
    if (b_start < 0.0 && pushing(b)) b_start = b.now_s;
  }
  ASSERT_GT(a_start, 2.0);  // a waited for b
  ASSERT_GT(b_start, 0.0);
  EXPECT_LE(std::fabs(a_start - b_start), 2 * a.dt_s + 1e-9);
  EXPECT_NEAR(a.controller->last_push_duration_s(), b.controller->last_push_duration_s(), 1e-12);
}

}  // namespace
}  // namespace coop
