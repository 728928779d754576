// APPROACH, REPOSITION, READY TO PUSH, BACKOFF, JERK and STOPPED through the mock robot.
#include <gtest/gtest.h>

#include <string>

#include "rig.hpp"

namespace coop {
namespace {

using test::Rig;

TEST(Approach, RedOnTheLeftRaisesTheRightWheel) {
  Rig rig;
  rig.robot.set_frame(test::red_patch_frame(0, 40));
  rig.start(BehaviorState::kApproach);
  rig.run_for(0.2);
  ASSERT_EQ(rig.state(), BehaviorState::kApproach);
  const mock::WheelCommand w = rig.robot.wheels();
  EXPECT_GT(w.right_mps, w.left_mps);
  EXPECT_GT(w.right_mps, rig.params.cruise_speed_mps);
}

TEST(Approach, RedOnTheRightRaisesTheLeftWheel) {
  Rig rig;
  rig.robot.set_frame(test::red_patch_frame(150, 192));
  rig.start(BehaviorState::kApproach);
  rig.run_for(0.2);
  const mock::WheelCommand w = rig.robot.wheels();
  EXPECT_GT(w.left_mps, w.right_mps);
  EXPECT_GT(w.left_mps, rig.params.cruise_speed_mps);
}

TEST(Approach, RedAheadDrivesStraight) {
  Rig rig;
  rig.robot.set_frame(test::red_patch_frame(86, 106));
  rig.start(BehaviorState::kApproach);
  rig.run_for(0.2);
  const mock::WheelCommand w = rig.robot.wheels();
  EXPECT_NEAR(w.left_mps, w.right_mps, 1e-9);
  EXPECT_NEAR(w.left_mps, rig.params.cruise_speed_mps, 1e-9);
}

TEST(Approach, FrontIrHandsOverToReposition) {
  Rig rig;
  rig.robot.set_frame(test::red_patch_frame(86, 106));
  rig.start(BehaviorState::kApproach);
  rig.run_for(0.5);
  rig.robot.set_front_ir(150, static_cast<int>(rig.params.min_ir_threshold) + 1, 150);
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kReposition);
  EXPECT_EQ(rig.last_transition().from, BehaviorState::kApproach);
}

TEST(Approach, LostRedGoesBackToSearchAfterTheGrace) {
  Rig rig;
  rig.robot.set_frame(test::red_patch_frame(86, 106));
  rig.start(BehaviorState::kApproach);
  rig.run_for(0.5);
  rig.robot.set_frame(mock::solid_frame(test::kEyeW, test::kEyeH, test::grey()));
  rig.run_for(rig.params.red_lost_s * 0.5);
  EXPECT_EQ(rig.state(), BehaviorState::kApproach);  // one missing frame is not a loss
  EXPECT_TRUE(rig.run_until_state(BehaviorState::kSearch, rig.params.red_lost_s));
  EXPECT_EQ(rig.last_transition().stimulus, "red lost");
}

TEST(Approach, TimeoutBacksOff) {
  Rig rig;
  rig.params.approach_timeout_s = 2.0;
  rig.robot.set_frame(test::red_patch_frame(86, 106));
  rig.start(BehaviorState::kApproach);
  EXPECT_TRUE(rig.run_until_state(BehaviorState::kBackoff, 2.2));
  EXPECT_EQ(rig.last_transition().stimulus, "approach timeout");
  EXPECT_GE(rig.last_transition().time_s, 2.0);
}

TEST(Reposition, DockedSquareIsReadyToPush) {
  Rig rig;
  rig.robot.set_front_ir(300, 600, 310);
  rig.start(BehaviorState::kReposition);
  rig.run_for(0.3);
  EXPECT_EQ(rig.state(), BehaviorState::kReposition);
  // Creeping forward while the front reading is below the contact threshold.
  EXPECT_NEAR(rig.robot.wheels().left_mps, rig.params.creep_speed_mps, 1e-3);
  EXPECT_NEAR(rig.robot.wheels().right_mps, rig.params.creep_speed_mps, 1e-3);
  // FR a little higher: steering gently right while creeping.
  EXPECT_GT(rig.robot.wheels().left_mps, rig.robot.wheels().right_mps);
  test::set_docked(rig.robot);
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kReadyToPush);
}

TEST(Reposition, CreepSteeringFollowsItsParameters) {
  // FL − FR = −10: by default u = −10/1000; with a 10-unit span u saturates at −creep_steer_max.
  Rig rig;
  rig.params.creep_steer_ir_span = 10.0;
  rig.params.creep_steer_max = 0.25;
  rig.robot.set_front_ir(300, 600, 310);
  rig.start(BehaviorState::kReposition);
  rig.tick();
  rig.tick();
  EXPECT_NEAR(rig.robot.wheels().left_mps, 1.25 * rig.params.creep_speed_mps, 1e-12);
  EXPECT_NEAR(rig.robot.wheels().right_mps, 0.75 * rig.params.creep_speed_mps, 1e-12);
}

TEST(Reposition, SquaringPulseLengthFollowsItsParameters) {
  // |FL − FR| = 100 (not square) of a 500-unit span: 0.2 of a pulse, raised to
  // square_pulse_min_fraction.
  const auto pulse_ticks = [](double min_fraction) {
    Rig rig;
    rig.dt_s = 0.01;
    rig.params.reposition_pulse_s = 1.0;
    rig.params.square_pulse_min_fraction = min_fraction;
    rig.robot.set_front_ir(550, 950, 450);
    rig.start(BehaviorState::kReposition);
    rig.tick();
    rig.tick();
    EXPECT_LT(rig.robot.wheels().left_mps, 0.0);  // turning left, toward the higher diagonal
    int ticks = 0;
    while (rig.robot.wheels().left_mps < 0.0 && ticks < 1000) {
      rig.tick();
      ++ticks;
    }
    return ticks;
  };
  const int short_pulse = pulse_ticks(0.3), long_pulse = pulse_ticks(0.6);
  EXPECT_NEAR(short_pulse, 30, 2);
  EXPECT_NEAR(long_pulse, 60, 2);
}

TEST(Reposition, JerksTowardsTheNearerSide) {
  Rig rig;
  rig.robot.set_front_ir(1000, 950, 700);  // the left side is nearer
  rig.start(BehaviorState::kReposition);
  rig.tick();
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kReposition);
  mock::WheelCommand w = rig.robot.wheels();
  EXPECT_LT(w.left_mps, 0.0);  // turn left in place
  EXPECT_GT(w.right_mps, 0.0);
  // A pulse is followed by a pause (wheels still) before the next reading is acted on.
  EXPECT_TRUE(rig.run_until([&] { return rig.robot.wheels().right_mps == 0.0; }, 0.3));
  rig.robot.set_front_ir(700, 950, 1000);  // now the right side is nearer
  EXPECT_TRUE(rig.run_until([&] { return rig.robot.wheels().left_mps > 0.0; }, 0.5));
  EXPECT_LT(rig.robot.wheels().right_mps, 0.0);
  EXPECT_EQ(rig.state(), BehaviorState::kReposition);
}

TEST(Reposition, DocksAtTheBoxEndWhereOneDiagonalSeesTheFloor) {
  Rig rig;
  rig.robot.set_front_ir(90, 950, 430);         // the box ends left of us
  rig.robot.observer().marker_b.valid = false;  // hold READY TO PUSH
  rig.start(BehaviorState::kReposition);
  rig.tick();
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kReadyToPush);
  // But turned toward the box (the other diagonal very high): keep squaring.
  Rig turned;
  turned.robot.set_front_ir(90, 950, 700);
  turned.start(BehaviorState::kReposition);
  turned.run_for(0.5);
  EXPECT_EQ(turned.state(), BehaviorState::kReposition);
}

TEST(Reposition, PressedAgainstThePeerBacksOff) {
  // The front sensor is against something round: both diagonals see only the floor. That is
  // the peer (or a post), not the box's face: pushing it would pin the peer.
  Rig rig;
  rig.robot.set_front_ir(105, 1010, 90);
  rig.start(BehaviorState::kReposition);
  rig.tick();
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kBackoff);
  EXPECT_EQ(rig.last_transition().stimulus, "narrow obstacle, not the box");
}

// The front sensor against something narrow (both diagonals on the floor) with the robot's
// top LED at `self`: the rig's box lies along x from marker A (400, 300) to marker B (600, 300).
void meet_narrow_obstacle(Rig& rig, int narrow_end_go_around, PixelPoint self) {
  rig.params.narrow_end_go_around = narrow_end_go_around;
  rig.robot.set_front_ir(105, 1010, 90);
  rig.robot.observer().robots.push_back(RobotPoint{1, self});
  rig.start(BehaviorState::kReposition);
  rig.tick();
  rig.tick();
}

TEST(Reposition, AtTheBoxsNarrowEndGoesRoundToALongFace) {
  // Past marker B, in line with the box: the end face, narrower than the robot. Backing off
  // would only bring APPROACH back to the same end; GO AROUND BOX takes it to a long face.
  Rig rig;
  meet_narrow_obstacle(rig, 1, PixelPoint{650, 300, true});
  EXPECT_EQ(rig.state(), BehaviorState::kGoAround);
  EXPECT_EQ(rig.last_transition().stimulus, "narrow obstacle at the box's end: go round");
  // Beside a long face the narrow thing is the peer: back off, as the thesis does.
  Rig beside;
  meet_narrow_obstacle(beside, 1, PixelPoint{500, 340, true});
  EXPECT_EQ(beside.state(), BehaviorState::kBackoff);
  EXPECT_EQ(beside.last_transition().stimulus, "narrow obstacle, not the box");
  // Switched off: the thesis's BACKOFF at the end too.
  Rig off;
  meet_narrow_obstacle(off, 0, PixelPoint{650, 300, true});
  EXPECT_EQ(off.state(), BehaviorState::kBackoff);
}

TEST(Reposition, AtTheBoxEndMetAtASlantTurnsTowardTheOuterDiagonal) {
  // Box2D IR at the box's end, turned 27° toward its middle: the front-left diagonal looks past
  // the end (floor), the front-right one along the face. Not the peer: square up, by turning
  // left, which points the front-right diagonal at the face.
  Rig rig;
  rig.robot.set_front_ir(83, 1005, 165);
  rig.start(BehaviorState::kReposition);
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kReposition);
  EXPECT_LT(rig.robot.wheels().left_mps, 0.0);
  EXPECT_GT(rig.robot.wheels().right_mps, 0.0);
  // Turned 15° toward square the front-right diagonal reads the face: docked at the end.
  rig.robot.set_front_ir(83, 1010, 330);
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kReadyToPush, 1.0));
}

TEST(ReadyToPush, HysteresisKeepsItDocked) {
  Rig rig;
  test::set_docked(rig.robot);
  rig.robot.observer().marker_b.valid = false;  // wait in READY
  rig.start(BehaviorState::kReadyToPush);
  rig.tick();
  rig.robot.set_front_ir(980, static_cast<int>(rig.params.max_ir_threshold) - 10, 900);
  rig.run_for(0.5);
  EXPECT_EQ(rig.state(), BehaviorState::kReadyToPush);
}

TEST(Reposition, TimeoutBacksOff) {
  Rig rig;
  rig.params.reposition_timeout_s = 1.0;
  rig.robot.set_front_ir(1000, 950, 700);
  rig.start(BehaviorState::kReposition);
  EXPECT_TRUE(rig.run_until_state(BehaviorState::kBackoff, 1.2));
  EXPECT_EQ(rig.last_transition().stimulus, "reposition timeout");
}

TEST(ReadyToPush, InvalidObserverPointsWait) {
  Rig rig;
  test::set_docked(rig.robot);
  rig.robot.observer().marker_b.valid = false;
  rig.start(BehaviorState::kReadyToPush);
  rig.run_for(1.0);
  EXPECT_EQ(rig.state(), BehaviorState::kReadyToPush);
  EXPECT_EQ(rig.robot.wheels().left_mps, 0.0);
  rig.robot.observer().marker_b.valid = true;
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kCooperativePush);  // Δ = 0 with the rig's points
}

// Docked with marker B hidden (the box end-on to the camera), READY TO PUSH backs off for want
// of points; the eye then shows red again and the robot re-docks. Returns the stimulus that
// ends the visit after `dockings` such round trips.
std::string dock_with_a_hidden_marker(Rig& rig, int dockings) {
  test::set_docked(rig.robot);
  rig.robot.observer().marker_b.valid = false;
  rig.start(BehaviorState::kReadyToPush);
  for (int i = 0; i < dockings; ++i) {
    EXPECT_TRUE(rig.run_until_state(BehaviorState::kBackoff, rig.params.observer_wait_s + 0.5));
    EXPECT_EQ(rig.last_transition().stimulus, "no Observer points");
    rig.robot.set_frame(test::red_patch_frame(86, 106));
    EXPECT_TRUE(rig.run_until_state(BehaviorState::kReadyToPush, 5.0));
  }
  rig.run_until([&] { return rig.state() != BehaviorState::kReadyToPush; },
                rig.params.observer_wait_s + 0.5);
  return rig.last_transition().stimulus;
}

TEST(ReadyToPush, AMarkerHiddenOnDockingsInARowTurnsTheBoxByTrial) {
  // Switched off, the robot backs off again and again: it never decides.
  Rig off;
  const int streak = off.params.backoff_stuck_count;
  EXPECT_EQ(dock_with_a_hidden_marker(off, streak), "no Observer points");
  // unseen_box_trial_push: after backoff_stuck_count such visits it pushes once, ACTIVE.
  Rig on;
  on.params.unseen_box_trial_push = 1;
  EXPECT_EQ(dock_with_a_hidden_marker(on, streak - 1), "no Observer points");
  Rig rig;
  rig.params.unseen_box_trial_push = 1;
  EXPECT_EQ(dock_with_a_hidden_marker(rig, streak), "no Observer points again: align by trial");
  EXPECT_EQ(rig.state(), BehaviorState::kAlignBox);
  rig.tick();
  EXPECT_TRUE(test::pushing(rig));
  EXPECT_EQ(rig.controller->status(), Status::kActive);
  // The push turned the box into view: READY TO PUSH decides on the new points.
  rig.robot.observer().marker_b.valid = true;
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kReadyToPush,
                                  rig.params.align_push_s + rig.params.settle_s + 1.0));
  EXPECT_EQ(rig.last_transition().stimulus, "points after a trial push");
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kCooperativePush);  // Δ = 0 with the rig's points
}

TEST(ReadyToPush, AHiddenMarkerTrialPushWaitsForAnActivePeer) {
  Rig rig;
  rig.params.unseen_box_trial_push = 1;
  rig.robot.set_peer(2, Status::kActive, 0.0);
  EXPECT_EQ(dock_with_a_hidden_marker(rig, rig.params.backoff_stuck_count),
            "no Observer points again: align by trial");
  rig.run_for(2.0);
  EXPECT_FALSE(test::pushing(rig));
  EXPECT_EQ(rig.controller->status(), Status::kInactive);
}

TEST(ReadyToPush, DockedOnTheGoalSideGoesAround) {
  // The rig's box lies along x at y = 300 with the goal above; the robot's top LED is on the
  // upper (goal) face, past marker B: it slid round the box's end and would push it backwards.
  Rig rig;
  test::set_docked(rig.robot);
  rig.robot.observer().robots.push_back(RobotPoint{1, PixelPoint{640, 270, true}});
  rig.start(BehaviorState::kReadyToPush);
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kGoAround);
  EXPECT_EQ(rig.last_transition().stimulus, "docked on the goal side");
}

TEST(ReadyToPush, DockedBehindTheBoxPushes) {
  Rig rig;
  test::set_docked(rig.robot);
  rig.robot.observer().robots.push_back(RobotPoint{1, PixelPoint{450, 330, true}});
  rig.start(BehaviorState::kReadyToPush);
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kCooperativePush);
}

TEST(ReadyToPush, DockedAgainstThePeersBackBacksOff) {
  // The IR reads a face square ahead, but the Observer has the peer (id 2) between us and the
  // box: we are pressed against its back.
  auto docked_behind = [](int peer_ahead_backoff) {
    Rig rig;
    rig.params.peer_ahead_backoff = peer_ahead_backoff;
    test::set_docked(rig.robot);
    rig.robot.observer().robots.push_back(RobotPoint{1, PixelPoint{450, 350, true}});
    rig.robot.observer().robots.push_back(RobotPoint{2, PixelPoint{452, 330, true}});
    rig.start(BehaviorState::kReadyToPush);
    rig.tick();
    return rig.last_transition().stimulus;
  };
  EXPECT_EQ(docked_behind(0), "delta <= threshold");  // the IR's word: push
  EXPECT_EQ(docked_behind(1), "the peer ahead, not the box");
  // The peer docked beside us on the same face: push.
  Rig rig;
  rig.params.peer_ahead_backoff = 1;
  test::set_docked(rig.robot);
  rig.robot.observer().robots.push_back(RobotPoint{1, PixelPoint{450, 330, true}});
  rig.robot.observer().robots.push_back(RobotPoint{2, PixelPoint{478, 330, true}});
  rig.start(BehaviorState::kReadyToPush);
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kCooperativePush);
}

TEST(ReadyToPush, NotDockedRepositions) {
  Rig rig;
  rig.robot.set_front_ir(500, 700, 300);
  rig.start(BehaviorState::kReadyToPush);
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kReposition);
}

TEST(Backoff, ReversesTheBackoffDistance) {
  Rig rig;
  rig.start(BehaviorState::kBackoff);
  double reversed_m = 0.0;
  while (rig.state() == BehaviorState::kBackoff && rig.now_s < 5.0) {
    rig.tick();
    const mock::WheelCommand w = rig.robot.wheels();
    reversed_m -= 0.5 * (w.left_mps + w.right_mps) * rig.dt_s;
  }
  EXPECT_NEAR(reversed_m, rig.params.backoff_distance_m, rig.params.cruise_speed_mps * rig.dt_s);
  EXPECT_EQ(rig.state(), BehaviorState::kSearch);  // nothing red in view
}

/// Ticks BACKOFF until it hands over; returns how far the robot reversed. `red_after_m`: the
/// eye shows red once the robot has reversed this far (negative: never).
double reverse_until_handover(Rig& rig, double red_after_m) {
  double reversed_m = 0.0;
  while (rig.state() == BehaviorState::kBackoff && rig.now_s < 10.0) {
    if (red_after_m >= 0.0 && reversed_m >= red_after_m) {
      rig.robot.set_frame(test::red_patch_frame(86, 106));
    }
    rig.tick();
    const mock::WheelCommand w = rig.robot.wheels();
    reversed_m -= 0.5 * (w.left_mps + w.right_mps) * rig.dt_s;
  }
  return reversed_m;
}

TEST(Backoff, NoRedAtTheBackoffDistanceReversesOnUntilRedShows) {
  Rig rig;
  rig.params.backoff_distance_m = 0.10;
  rig.params.backoff_look_m = 0.15;
  rig.start(BehaviorState::kBackoff);
  const double step_m = rig.params.cruise_speed_mps * rig.dt_s;
  const double reversed_m = reverse_until_handover(rig, 0.16);
  EXPECT_EQ(rig.state(), BehaviorState::kApproach);
  EXPECT_EQ(rig.last_transition().stimulus, "red seen");
  // It stopped looking as soon as the red showed (a frame read takes a tick), not at the limit.
  EXPECT_GT(reversed_m, 0.16 - step_m);
  EXPECT_LT(reversed_m, 0.16 + 3.0 * step_m);
  EXPECT_EQ(rig.robot.wheels().left_mps, 0.0);
}

TEST(Backoff, LooksAtMostBackoffLookFartherThenSearches) {
  Rig rig;
  rig.params.backoff_distance_m = 0.10;
  rig.params.backoff_look_m = 0.15;
  rig.start(BehaviorState::kBackoff);
  const double reversed_m = reverse_until_handover(rig, -1.0);
  EXPECT_EQ(rig.state(), BehaviorState::kSearch);
  EXPECT_NEAR(reversed_m, 0.25, 2.0 * rig.params.cruise_speed_mps * rig.dt_s);
}

TEST(Backoff, SomethingBehindEndsTheLookAtTheBackoffDistance) {
  Rig rig;
  rig.params.backoff_distance_m = 0.10;
  rig.params.backoff_look_m = 0.15;
  rig.robot.set_ir(IrReadings::kBack, 600);  // the peer or a wall a few cm behind
  rig.start(BehaviorState::kBackoff);
  const double reversed_m = reverse_until_handover(rig, -1.0);
  EXPECT_EQ(rig.state(), BehaviorState::kSearch);
  EXPECT_NEAR(reversed_m, 0.10, 2.0 * rig.params.cruise_speed_mps * rig.dt_s);
}

TEST(Backoff, RedInViewAtTheBackoffDistanceStopsThere) {
  Rig rig;
  rig.params.backoff_distance_m = 0.10;
  rig.params.backoff_look_m = 0.15;
  rig.start(BehaviorState::kBackoff);
  const double reversed_m = reverse_until_handover(rig, 0.0);
  EXPECT_EQ(rig.state(), BehaviorState::kApproach);
  EXPECT_NEAR(reversed_m, 0.10, 2.0 * rig.params.cruise_speed_mps * rig.dt_s);
}

TEST(Backoff, ThreeInARowLeadToJerk) {
  Rig rig;
  rig.params.approach_timeout_s = 1.0;
  rig.robot.set_frame(test::red_patch_frame(86, 106));  // red seen, but the box never reached
  rig.start(BehaviorState::kApproach);
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kJerk, 20.0));
  std::vector<BehaviorState> seen;
  for (const Transition& t : rig.controller->transitions()) seen.push_back(t.to);
  const std::vector<BehaviorState> expected = {BehaviorState::kBackoff, BehaviorState::kApproach,
                                               BehaviorState::kBackoff, BehaviorState::kApproach,
                                               BehaviorState::kBackoff, BehaviorState::kJerk};
  EXPECT_EQ(seen, expected);
  // JERK: alternating pulses, then a BACKOFF.
  std::vector<double> right;
  while (rig.state() == BehaviorState::kJerk) {
    rig.tick();
    right.push_back(rig.robot.wheels().right_mps);
  }
  EXPECT_EQ(rig.state(), BehaviorState::kBackoff);
  int sign_changes = 0;
  for (std::size_t i = 1; i < right.size(); ++i) {
    if (right[i] * right[i - 1] < 0.0) ++sign_changes;
  }
  EXPECT_GE(sign_changes, rig.params.jerk_pulses - 2);
  EXPECT_EQ(rig.controller->backoff_streak(), 1);  // the post-jerk backoff starts a new count
}

TEST(Backoff, DockingResetsTheStreak) {
  Rig rig;
  rig.robot.set_frame(test::red_patch_frame(86, 106));
  rig.start(BehaviorState::kBackoff);
  rig.tick();
  EXPECT_EQ(rig.controller->backoff_streak(), 1);
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kApproach, 2.0));
  test::set_docked(rig.robot);
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kReadyToPush, 2.0));
  EXPECT_EQ(rig.controller->backoff_streak(), 0);
}

TEST(Stopped, StaleObserverStopsAndFreshResumes) {
  Rig rig;
  rig.robot.set_frame(test::red_patch_frame(86, 106));
  rig.start(BehaviorState::kApproach);
  rig.run_for(0.5);
  ASSERT_GT(rig.robot.wheels().left_mps, 0.0);
  rig.observer_live = false;  // the Observer stops publishing
  rig.run_for(rig.params.observer_max_age_s - 0.2);
  EXPECT_EQ(rig.state(), BehaviorState::kApproach);
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kStopped, 0.5));
  rig.tick();
  EXPECT_EQ(rig.robot.wheels().left_mps, 0.0);
  EXPECT_EQ(rig.robot.wheels().right_mps, 0.0);
  EXPECT_EQ(rig.controller->status(), Status::kInactive);
  rig.run_for(2.0);
  EXPECT_EQ(rig.state(), BehaviorState::kStopped);
  rig.observer_live = true;
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kApproach);
  EXPECT_EQ(rig.last_transition().stimulus, "observer fresh");
  rig.tick();
  EXPECT_GT(rig.robot.wheels().left_mps, 0.0);
}

TEST(Stopped, NoObserverYetStops) {
  Rig rig;
  rig.observer_live = false;
  rig.robot.observer().seq = 0;
  rig.start(BehaviorState::kSearch);
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kStopped);
  EXPECT_EQ(rig.robot.wheels().left_mps, 0.0);
}

TEST(Controller, TimeInStateAddsUpToTheElapsedTime) {
  Rig rig;
  rig.params.approach_timeout_s = 1.0;
  rig.robot.set_frame(test::red_patch_frame(86, 106));
  rig.start(BehaviorState::kApproach);
  rig.run_for(5.0);
  double total = 0.0;
  for (double t : rig.controller->time_in_state_s()) total += t;
  EXPECT_NEAR(total, 5.0 - rig.dt_s, 1e-9);
  EXPECT_GT(rig.controller->time_in_state_s()[static_cast<int>(BehaviorState::kApproach)], 1.0);
  EXPECT_GT(rig.controller->time_in_state_s()[static_cast<int>(BehaviorState::kBackoff)], 0.3);
}

}  // namespace
}  // namespace coop
