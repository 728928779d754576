// D1, D2, Δ, the push duration, the wrong-side test, the IR curve and the generator.
#include <gtest/gtest.h>

#include <cmath>

#include "coop/behaviors/box_math.hpp"
#include "coop/mock/mock_robot.hpp"
#include "coop/platform/math.hpp"

namespace coop {
namespace {

TEST(BoxMath, MeasureBox) {
  const ObserverPoints p = mock::make_points(0, 0, 30, 40, 0, 40, 1, 0.0);
  const BoxMeasure m = measure_box(p);
  ASSERT_TRUE(m.valid);
  EXPECT_DOUBLE_EQ(m.d1_px, 40.0);
  EXPECT_DOUBLE_EQ(m.d2_px, 30.0);
  EXPECT_DOUBLE_EQ(m.delta_px, 10.0);
  EXPECT_DOUBLE_EQ(m.mean_px(), 35.0);
  ObserverPoints missing = p;
  missing.goal.valid = false;
  EXPECT_FALSE(measure_box(missing).valid);
}

TEST(BoxMath, PushDurationIsClampedAtBothEnds) {
  BehaviorParams params;
  params.push_gain_s_per_px = 0.01;
  params.push_min_s = 4.0;
  params.push_max_s = 6.0;
  EXPECT_DOUBLE_EQ(push_duration_s(params, 500, 500), 5.0);   // inside: k·500
  EXPECT_DOUBLE_EQ(push_duration_s(params, 100, 100), 4.0);   // below T_min
  EXPECT_DOUBLE_EQ(push_duration_s(params, 900, 1100), 6.0);  // above T_max
}

TEST(BoxMath, WrongSideByTheBoxAxis) {
  // Box along x at y = 300, goal above (y = 100).
  const ObserverPoints p = mock::make_points(400, 300, 600, 300, 500, 100, 1, 0.0);
  EXPECT_TRUE(robot_on_wrong_side(p, PixelPoint{450, 250, true}, 10.0));
  EXPECT_FALSE(robot_on_wrong_side(p, PixelPoint{450, 350, true}, 10.0));
  // Beyond a marker's end, on the goal's side: at the box's end, not in the way.
  EXPECT_FALSE(robot_on_wrong_side(p, PixelPoint{650, 250, true}, 10.0));
  EXPECT_TRUE(robot_on_wrong_side(p, PixelPoint{605, 250, true}, 10.0));
  // Goal on the axis (the box points at it): nearer to the goal than the centroid is wrong.
  const ObserverPoints q = mock::make_points(400, 300, 600, 300, 900, 300, 1, 0.0);
  EXPECT_TRUE(robot_on_wrong_side(q, PixelPoint{700, 320, true}, 10.0));
  EXPECT_FALSE(robot_on_wrong_side(q, PixelPoint{300, 320, true}, 10.0));
}

TEST(BoxMath, DockedOnTheGoalSideWhereverAlongTheBox) {
  // Box along x at y = 300, goal above: a robot docked on the upper face is on the goal side,
  // also past a marker (slid round the end onto that face); one on an end face or below is not.
  const ObserverPoints p = mock::make_points(400, 300, 600, 300, 500, 100, 1, 0.0);
  EXPECT_TRUE(docked_on_goal_side(p, PixelPoint{450, 270, true}, 10.0));
  EXPECT_TRUE(docked_on_goal_side(p, PixelPoint{640, 270, true}, 10.0));
  EXPECT_FALSE(docked_on_goal_side(p, PixelPoint{640, 295, true}, 10.0));
  EXPECT_FALSE(docked_on_goal_side(p, PixelPoint{450, 330, true}, 10.0));
  // The box points at the goal: no goal side.
  const ObserverPoints q = mock::make_points(400, 300, 600, 300, 900, 305, 1, 0.0);
  EXPECT_FALSE(docked_on_goal_side(q, PixelPoint{500, 330, true}, 10.0));
}

TEST(BoxMath, PeerAheadOnlyBetweenUsAndTheBox) {
  // Box along x at y = 300: docked robots stand about 30 px below the axis.
  const ObserverPoints p = mock::make_points(400, 300, 600, 300, 500, 100, 1, 0.0);
  // Docked against the peer's back: the peer is 20 px nearer the axis, 20 px away.
  EXPECT_TRUE(peer_ahead(p, PixelPoint{450, 350, true}, PixelPoint{452, 330, true}));
  // Both docked on the same face, side by side or one a little askew: not ahead.
  EXPECT_FALSE(peer_ahead(p, PixelPoint{450, 330, true}, PixelPoint{478, 330, true}));
  EXPECT_FALSE(peer_ahead(p, PixelPoint{450, 334, true}, PixelPoint{478, 326, true}));
  // Nearer the axis but off to the side by more than it is ahead: beside us, not ahead.
  EXPECT_FALSE(peer_ahead(p, PixelPoint{450, 350, true}, PixelPoint{490, 330, true}));
  // The peer on the other face, or farther from the box than we are.
  EXPECT_FALSE(peer_ahead(p, PixelPoint{450, 330, true}, PixelPoint{452, 270, true}));
  EXPECT_FALSE(peer_ahead(p, PixelPoint{452, 330, true}, PixelPoint{450, 350, true}));
}

TEST(BoxMath, Angles) {
  EXPECT_NEAR(image_angle_rad(PixelPoint{0, 0, true}, PixelPoint{0, 10, true}), kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle_rad(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle_rad(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle_rad(kPi), kPi, 1e-12);
}

TEST(BoxMath, IrCurveFollowsTheManual) {
  EXPECT_DOUBLE_EQ(ir_value_at_distance(0.0), 1020.0);
  EXPECT_DOUBLE_EQ(ir_value_at_distance(0.05), 493.0);
  EXPECT_DOUBLE_EQ(ir_value_at_distance(0.10), 199.0);
  EXPECT_DOUBLE_EQ(ir_value_at_distance(0.055), 0.5 * (493.0 + 381.0));
  EXPECT_DOUBLE_EQ(ir_value_at_distance(1.0), 112.0);
}

TEST(BoxMath, SplitMix64KnownSequence) {
  // Reference values of splitmix64 seeded with 0.
  SplitMix64 rng(0);
  EXPECT_EQ(rng.next(), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(rng.next(), 0x6E789E6AA1B965F4ULL);
  SplitMix64 a(42), b(42);
  for (int i = 0; i < 100; ++i) {
    const double u = a.uniform();
    EXPECT_EQ(u, b.uniform());
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
}

}  // namespace
}  // namespace coop
