// SEARCH on a kinematic mock robot seen by an ideal overhead camera; the wrong-side choice;
// GO AROUND BOX; determinism of a whole scripted run.
#include <gtest/gtest.h>

#include <cmath>

#include "rig.hpp"

namespace coop {
namespace {

using test::Rig;

// Box centroid at floor (2.5, 2.0) m = pixel (750, 480) at 300 px/m; goal above it (y = 100 px).
void place_box(Rig& rig) {
  ObserverPoints p = mock::make_points(630, 480, 870, 480, 750, 100, 1, 0.0);
  p.robots = rig.robot.observer().robots;
  rig.robot.set_observer(p);
}

void start_searching(Rig& rig, double theta_rad, bool mirrored, std::uint64_t seed) {
  mock::Kinematics k;
  k.x_m = 1.0;
  k.y_m = 1.0;  // pixel (300, 780): below the box in the image, away from the goal
  k.theta_rad = theta_rad;
  k.mirrored = mirrored;
  k.origin_y_px = mirrored ? 480.0 : 1080.0;
  rig.robot.enable_kinematics(k);
  place_box(rig);
  rig.start(BehaviorState::kSearch, seed);
}

double distance_to_box_px(const Rig& rig) {
  const PixelPoint p = rig.robot.kinematics().pixel();
  return std::hypot(p.x_px - 750.0, p.y_px - 480.0);
}

TEST(Search, HeadingFromTwoObserverPositions) {
  Rig rig;
  start_searching(rig, 2.0, false, 3);
  int estimates = 0;
  double last_estimate = 1e9;
  while (rig.now_s < 20.0) {
    // The leg that ends in this tick was driven with the heading before the tick.
    const double truth = wrap_angle_rad(-rig.robot.kinematics().theta_rad);
    rig.tick();
    if (!rig.controller->search_heading_known()) continue;
    const double estimate = rig.controller->search_heading_image_rad();
    if (estimate != last_estimate) {
      // A straight leg: the estimate is the true heading in image axes (y down: −θ).
      EXPECT_NEAR(wrap_angle_rad(estimate - truth), 0.0, 1e-6);
      ++estimates;
      last_estimate = estimate;
    }
  }
  EXPECT_GE(estimates, 2);
}

TEST(Search, TurnsTowardsTheBoxAndDrivesThere) {
  for (double theta : {-2.5, 0.3, 2.0}) {
    Rig rig;
    start_searching(rig, theta, false, 5);
    const double start = distance_to_box_px(rig);
    ASSERT_TRUE(rig.run_until([&] { return distance_to_box_px(rig) < 60.0; }, 40.0))
        << "theta " << theta << " start " << start << " end " << distance_to_box_px(rig);
    EXPECT_EQ(rig.state(), BehaviorState::kSearch);  // the eye never saw red
  }
}

TEST(Search, MirroredImageIsCorrectedByTrial) {
  Rig rig;
  start_searching(rig, 0.3, true, 5);
  ASSERT_TRUE(rig.run_until([&] { return distance_to_box_px(rig) < 60.0; }, 60.0))
      << distance_to_box_px(rig);
}

TEST(Search, RedSeenOnTheRightSideApproaches) {
  Rig rig;
  start_searching(rig, 1.0, false, 5);
  rig.run_for(0.5);
  rig.robot.set_frame(test::red_patch_frame(80, 110));
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kApproach);
  EXPECT_EQ(rig.last_transition().stimulus, "red seen");
}

TEST(Search, RedSeenOnTheWrongSideGoesAround) {
  Rig rig;
  rig.robot.observer().robots.push_back(RobotPoint{1, PixelPoint{700, 300, true}});  // goal side
  place_box(rig);
  rig.start(BehaviorState::kSearch);
  rig.run_for(0.3);
  rig.robot.set_frame(test::red_patch_frame(80, 110));
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kGoAround);
  EXPECT_EQ(rig.last_transition().stimulus, "red seen, wrong side");
}

TEST(GoAround, FollowsTheOutlineUntilOnTheCorrectSide) {
  Rig rig;
  rig.robot.observer().robots.push_back(RobotPoint{1, PixelPoint{700, 300, true}});
  place_box(rig);
  rig.robot.set_frame(test::red_patch_frame(80, 110));
  rig.robot.set_front_ir(200, 200, 200);
  rig.start(BehaviorState::kGoAround);
  rig.run_for(0.5);
  // Closing in on the red.
  EXPECT_GT(rig.robot.wheels().left_mps, 0.0);
  EXPECT_GT(rig.robot.wheels().right_mps, 0.0);
  // Near the box: turn left in place to put it on the right.
  const int target = static_cast<int>(ir_value_at_distance(rig.params.go_around_distance_m));
  rig.robot.set_front_ir(target + 20, target + 40, target + 20);
  rig.tick();
  EXPECT_LT(rig.robot.wheels().left_mps, 0.0);
  EXPECT_GT(rig.robot.wheels().right_mps, 0.0);
  rig.run_for(2.5);  // the quarter turn
  // Following: the box on the right at the set distance → straight ahead.
  rig.robot.set_front_ir(100, 100, 150);
  rig.robot.set_ir(IrReadings::kRight, target);
  rig.tick();
  EXPECT_NEAR(rig.robot.wheels().left_mps, rig.robot.wheels().right_mps,
              0.1 * rig.params.cruise_speed_mps);
  EXPECT_GT(rig.robot.wheels().left_mps, 0.0);
  // Too near → veer left (right wheel faster).
  rig.robot.set_ir(IrReadings::kRight, target + 200);
  rig.tick();
  EXPECT_GT(rig.robot.wheels().right_mps, rig.robot.wheels().left_mps);
  // Lost the side → arc right around the end.
  rig.robot.set_ir(IrReadings::kRight, 100);
  rig.robot.set_ir(IrReadings::kFrontRight, 100);
  rig.tick();
  EXPECT_GT(rig.robot.wheels().left_mps, rig.robot.wheels().right_mps);
  EXPECT_EQ(rig.state(), BehaviorState::kGoAround);
  // The Observer now shows the robot behind the box: follow a while longer, turn in, approach.
  rig.robot.set_ir(IrReadings::kRight, target);
  rig.robot.observer().robots[0].point = PixelPoint{700, 600, true};
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kApproach, rig.params.go_around_extra_s + 3.0));
  EXPECT_EQ(rig.last_transition().stimulus, "far side reached, red seen");
}

TEST(GoAround, SpeedAndArcFollowTheirParameters) {
  Rig rig;
  rig.params.go_around_speed_fraction = 0.25;
  rig.params.go_around_arc_fraction = 0.5;
  rig.robot.observer().robots.push_back(RobotPoint{1, PixelPoint{700, 300, true}});
  place_box(rig);
  rig.robot.set_front_ir(200, 200, 200);  // no red: close in straight
  rig.start(BehaviorState::kGoAround);
  rig.run_for(0.2);
  const double v = 0.25 * rig.params.cruise_speed_mps;
  EXPECT_NEAR(rig.robot.wheels().left_mps, v, 1e-12);
  EXPECT_NEAR(rig.robot.wheels().right_mps, v, 1e-12);
  const int target = static_cast<int>(ir_value_at_distance(rig.params.go_around_distance_m));
  rig.robot.set_front_ir(target + 20, target + 40, target + 20);
  rig.tick();
  rig.run_for(2.5);  // the quarter turn
  // The side lost (nothing above the value at go_around_lost_ratio times the distance).
  rig.robot.set_front_ir(100, 100, 100);
  rig.robot.set_ir(IrReadings::kRight, 100);
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kGoAround);
  EXPECT_NEAR(rig.robot.wheels().left_mps, v, 1e-12);
  EXPECT_NEAR(rig.robot.wheels().right_mps, 0.5 * v, 1e-12);
}

TEST(GoAround, FollowingAWallAwayFromTheBoxGivesUp) {
  Rig rig;
  rig.robot.observer().robots.push_back(RobotPoint{1, PixelPoint{700, 300, true}});
  place_box(rig);
  const int target = static_cast<int>(ir_value_at_distance(rig.params.go_around_distance_m));
  rig.robot.set_front_ir(target + 20, target + 40, target + 20);
  rig.start(BehaviorState::kGoAround);
  rig.run_for(2.5);  // at the box, the quarter turn
  rig.robot.set_front_ir(100, 100, 150);
  rig.robot.set_ir(IrReadings::kRight, target);  // something on the right to follow
  rig.run_for(0.5);
  EXPECT_EQ(rig.state(), BehaviorState::kGoAround);
  // The Observer sees the robot 1.5 marker separations from the box: that is a wall.
  rig.robot.observer().robots[0].point = PixelPoint{750, 480 - 360, true};
  ASSERT_TRUE(rig.run_until_state(BehaviorState::kSearch, 1.0));
  EXPECT_EQ(rig.last_transition().stimulus, "go-around: left the box");
}

std::vector<mock::WheelCommand> scripted_run(std::uint64_t seed, std::vector<Transition>* log) {
  Rig rig;
  start_searching(rig, 0.7, false, seed);
  rig.run_for(15.0);
  rig.robot.set_frame(test::red_patch_frame(20, 60));  // red appears on the left
  rig.run_for(3.0);
  rig.robot.set_front_ir(300, 600, 310);
  rig.run_for(2.0);
  test::set_docked(rig.robot);
  rig.run_for(5.0);
  *log = rig.controller->transitions();
  return rig.robot.wheel_log();
}

TEST(Determinism, SameSeedSameRun) {
  std::vector<Transition> log_a, log_b, log_c;
  const std::vector<mock::WheelCommand> a = scripted_run(11, &log_a);
  const std::vector<mock::WheelCommand> b = scripted_run(11, &log_b);
  const std::vector<mock::WheelCommand> c = scripted_run(12, &log_c);
  ASSERT_EQ(log_a.size(), log_b.size());
  ASSERT_GE(log_a.size(), 3u);
  for (std::size_t i = 0; i < log_a.size(); ++i) {
    EXPECT_EQ(log_a[i].time_s, log_b[i].time_s);
    EXPECT_EQ(log_a[i].to, log_b[i].to);
    EXPECT_EQ(log_a[i].stimulus, log_b[i].stimulus);
  }
  ASSERT_EQ(a.size(), b.size());
  bool same_as_other_seed = a.size() == c.size();
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].left_mps, b[i].left_mps);
    EXPECT_EQ(a[i].right_mps, b[i].right_mps);
    if (same_as_other_seed &&
        (a[i].left_mps != c[i].left_mps || a[i].right_mps != c[i].right_mps)) {
      same_as_other_seed = false;
    }
  }
  EXPECT_FALSE(same_as_other_seed);
}

}  // namespace
}  // namespace coop

namespace coop {
namespace {

TEST(Search, BlindInContactBacksOff) {
  test::Rig rig;
  rig.robot.set_frame(mock::solid_frame(test::kEyeW, test::kEyeH, Rgb8{5, 4, 4}));
  test::set_docked(rig.robot);
  rig.start(BehaviorState::kSearch);
  rig.tick();
  EXPECT_EQ(rig.state(), BehaviorState::kBackoff);
  EXPECT_EQ(rig.last_transition().stimulus, "eye blind in contact");
}

}  // namespace
}  // namespace coop
