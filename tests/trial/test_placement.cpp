// The per-trial randomiser: seeded, reproducible, collision-free, and loud when it cannot place.
#include <gtest/gtest.h>

#include <cmath>

#include "coop/sim/scenario_loader.hpp"
#include "coop/trial/placement.hpp"

namespace coop::trial {
namespace {

// Exp D style: box pose and goal random over most of Arena 1, robots docked behind the box.
sim::Scenario random_d() {
  return sim::load_scenario_text(R"(
extends: scenarios/arena1.yaml
experiment:
  name: placement_test
  randomise:
    box_x_m: [0.3, 3.3]
    box_y_m: [0.3, 3.0]
    box_theta_deg: [-180, 180]
    goal_x_m: [0.3, 3.3]
    goal_y_m: [0.3, 3.0]
    dock_robots_behind_box: true
    min_clearance_m: 0.10
)",
                                 "placement_test");
}

TEST(Placement, SameSeedSamePlacementOtherSeedDiffers) {
  const sim::Scenario sc = random_d();
  const Placement a = draw_placement(sc, 42), b = draw_placement(sc, 42),
                  c = draw_placement(sc, 43);
  EXPECT_EQ(a.box.x, b.box.x);
  EXPECT_EQ(a.box.theta, b.box.theta);
  EXPECT_EQ(a.goal.y, b.goal.y);
  ASSERT_EQ(a.robots.size(), 2u);
  EXPECT_EQ(a.robots[1].x, b.robots[1].x);
  EXPECT_NE(a.box.x, c.box.x);
}

TEST(Placement, HundredDrawsAreCollisionFreeAndInsideTheRanges) {
  const sim::Scenario sc = random_d();
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    const Placement p = draw_placement(sc, seed);
    EXPECT_EQ(placement_conflict(sc, p), "") << "seed " << seed;
    EXPECT_GE(p.box.x, 0.3);
    EXPECT_LE(p.box.x, 3.3);
    EXPECT_GE(p.goal.y, 0.3);
    EXPECT_LE(p.goal.y, 3.0);
    // Robots docked: on the side away from the goal, facing the box, one towards each end.
    const sim::Vec2 n = away_from_goal_normal(p.box, p.goal);
    for (const sim::Pose2& r : p.robots) {
      const double side = (r.x - p.box.x) * n.x + (r.y - p.box.y) * n.y;
      EXPECT_NEAR(side, sc.box.width_m / 2 + sc.robot_model.body_radius_m + kDockGapM, 1e-9);
      EXPECT_NEAR(std::cos(r.theta), -n.x, 1e-9);
      EXPECT_NEAR(std::sin(r.theta), -n.y, 1e-9);
    }
    const double along0 = (p.robots[0].x - p.box.x) * std::cos(p.box.theta) +
                          (p.robots[0].y - p.box.y) * std::sin(p.box.theta);
    const double along1 = (p.robots[1].x - p.box.x) * std::cos(p.box.theta) +
                          (p.robots[1].y - p.box.y) * std::sin(p.box.theta);
    EXPECT_LT(along0 * along1, 0.0) << "one robot towards each end";
  }
}

// N robots dock evenly along the face away from the goal: the outer two where two robots
// stand (kDockEndFraction of the length from the centre), equal gaps between neighbours.
TEST(Placement, NRobotsDockEvenlyAlongTheFace) {
  for (const char* file : {"scenarios/future/vote_a_n4.yaml", "scenarios/future/vote_b_n3.yaml"}) {
    SCOPED_TRACE(file);
    const sim::Scenario sc = sim::load_scenario(file);
    const int n = static_cast<int>(sc.robots.size());
    const Placement p = draw_placement(sc, sc.experiment.seed);
    ASSERT_EQ(p.robots.size(), static_cast<std::size_t>(n));
    EXPECT_EQ(placement_conflict(sc, p), "");
    const double gap = 2.0 * kDockEndFraction * sc.box.length_m / (n - 1);
    EXPECT_GT(gap, 2.0 * sc.robot_model.body_radius_m);  // neighbours do not touch
    const sim::Vec2 n_away = away_from_goal_normal(p.box, p.goal);
    for (int k = 0; k < n; ++k) {
      const sim::Pose2& r = p.robots[static_cast<std::size_t>(k)];
      const double along =
          (r.x - p.box.x) * std::cos(p.box.theta) + (r.y - p.box.y) * std::sin(p.box.theta);
      EXPECT_NEAR(along, -kDockEndFraction * sc.box.length_m + k * gap, 1e-9) << "robot " << k;
      const double side = (r.x - p.box.x) * n_away.x + (r.y - p.box.y) * n_away.y;
      EXPECT_NEAR(side, sc.box.width_m / 2 + sc.robot_model.body_radius_m + kDockGapM, 1e-9);
    }
  }
}

TEST(Placement, ConflictsAreNamed) {
  const sim::Scenario sc = random_d();
  Placement p = draw_placement(sc, 1);
  p.goal = p.box;  // goal on top of the box
  EXPECT_EQ(placement_conflict(sc, p), "box–goal");
  p = draw_placement(sc, 1);
  p.box.x = 0.05;  // box through the left wall
  EXPECT_EQ(placement_conflict(sc, p), "box–wall");
  // Undocked robots must keep the clearance from each other.
  p = draw_placement(sc, 1);
  p.docked = false;
  p.robots = {sim::Pose2{0.5, 2.0, 0}, sim::Pose2{0.6, 2.0, 0}};
  p.box = sim::Pose2{2.5, 0.8, 0.0};
  p.goal = sim::Pose2{2.5, 2.8, 0.0};
  EXPECT_EQ(placement_conflict(sc, p), "robot 1–robot 0");
}

TEST(Placement, ImpossibleRangesGiveAClearError) {
  // The goal is drawn on top of the box every time.
  const sim::Scenario sc = sim::load_scenario_text(R"(
extends: scenarios/arena1.yaml
experiment:
  randomise:
    box_x_m: [1.0, 1.0]
    box_y_m: [1.0, 1.0]
    goal_x_m: [1.0, 1.1]
    goal_y_m: [1.0, 1.1]
)",
                                                   "impossible");
  try {
    draw_placement(sc, 7);
    FAIL() << "expected PlacementError";
  } catch (const PlacementError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no collision-free placement"), std::string::npos) << what;
    EXPECT_NE(what.find("box–goal"), std::string::npos) << what;
  }
}

TEST(Placement, FixedScenarioKeepsItsPoses) {
  const sim::Scenario sc = sim::load_scenario("scenarios/exp_a.yaml");
  const Placement p = draw_placement(sc, 5);
  EXPECT_EQ(p.box.x, sc.box.pose.x);
  EXPECT_EQ(p.goal.y, sc.goal.pose.y);
  EXPECT_EQ(p.attempts, 1);
  const sim::Scenario placed = apply_placement(sc, p);
  EXPECT_EQ(placed.robots[0].pose.x, p.robots[0].x);
}

TEST(Placement, WornFloorIsSeededInsideTheArenaAndClearOfTheRobots) {
  const sim::Scenario sc = sim::load_scenario("scenarios/exp_a.yaml");
  const sim::FloorRandomisation& fr = sc.experiment.randomise.floor;
  ASSERT_GT(fr.patches, 0);
  ASSERT_GT(fr.bumps, 0);
  const Placement p = draw_placement(sc, 5);
  const sim::FloorConfig a = draw_floor(sc, p, 9), b = draw_floor(sc, p, 9),
                         c = draw_floor(sc, p, 10);
  const std::size_t fixed_patches = sc.floor.patches.size(), fixed_bumps = sc.floor.bumps.size();
  ASSERT_EQ(a.patches.size(), fixed_patches + fr.patches);
  ASSERT_EQ(a.bumps.size(), fixed_bumps + fr.bumps);
  EXPECT_EQ(a.patches.back().area.x_min, b.patches.back().area.x_min);
  EXPECT_EQ(a.bumps.back().centre.y, b.bumps.back().centre.y);
  EXPECT_NE(a.patches.back().area.x_min, c.patches.back().area.x_min);
  for (std::size_t i = fixed_patches; i < a.patches.size(); ++i) {
    const sim::FrictionPatch& patch = a.patches[i];
    const double cx = (patch.area.x_min + patch.area.x_max) / 2;
    const double cy = (patch.area.y_min + patch.area.y_max) / 2;
    EXPECT_GE(cx, 0.0);
    EXPECT_LE(cx, sc.arena.width_m);
    EXPECT_GE(cy, 0.0);
    EXPECT_LE(cy, sc.arena.length_m);
    EXPECT_GE(patch.area.x_max - patch.area.x_min, fr.patch_size_m.min - 1e-12);
    EXPECT_LE(patch.area.y_max - patch.area.y_min, fr.patch_size_m.max + 1e-12);
    EXPECT_GE(patch.mu, fr.patch_mu.min);
    EXPECT_LE(patch.mu, fr.patch_mu.max);
  }
  for (std::size_t i = fixed_bumps; i < a.bumps.size(); ++i) {
    const sim::Bump& bump = a.bumps[i];
    EXPECT_GE(bump.hold_force_n, fr.bump_hold_force_n.min);
    EXPECT_LE(bump.hold_force_n, fr.bump_hold_force_n.max);
    for (const sim::Pose2& r : p.robots)
      EXPECT_GE(std::hypot(r.x - bump.centre.x, r.y - bump.centre.y),
                sc.robot_model.body_radius_m + bump.radius_m);
  }
}

TEST(Placement, NoFloorRandomisationKeepsTheScenarioFloor) {
  sim::Scenario sc = sim::load_scenario("scenarios/exp_a.yaml");
  sc.experiment.randomise.floor = sim::FloorRandomisation{};
  const sim::FloorConfig f = draw_floor(sc, draw_placement(sc, 5), 9);
  EXPECT_EQ(f.patches.size(), sc.floor.patches.size());
  EXPECT_EQ(f.bumps.size(), sc.floor.bumps.size());
}

}  // namespace
}  // namespace coop::trial
