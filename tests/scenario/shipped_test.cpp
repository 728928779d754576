// Every shipped scenario file loads, and each experiment has the thesis's setup
// (scenarios/README.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "coop/platform/math.hpp"
#include "coop/sim/camera_model.hpp"
#include "coop/sim/scenario_loader.hpp"

namespace coop::sim {
namespace {

double distance(const Pose2& a, const Pose2& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

TEST(ShippedScenarios, EveryFileLoads) {
  int count = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator("scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(load_scenario(entry.path().string()));
    ++count;
  }
  EXPECT_GE(count, 18);  // with scenarios/future/
}

// The vote scenarios (docs/future-work.md): one longer box for every robot count, docked along
// the face away from the goal, and every robot seen by its own LED colour.
TEST(ShippedScenarios, VoteScenariosShareTheBoxAndNameEveryRobotsColour) {
  for (const char* exp : {"a", "b"}) {
    for (int n = 2; n <= 4; ++n) {
      const std::string file =
          std::string("scenarios/future/vote_") + exp + "_n" + std::to_string(n) + ".yaml";
      SCOPED_TRACE(file);
      const Scenario s = load_scenario(file);
      EXPECT_EQ(s.robots.size(), static_cast<std::size_t>(n));
      EXPECT_DOUBLE_EQ(s.box.length_m, 1.257);
      EXPECT_TRUE(s.experiment.randomise.dock_robots_behind_box);
      for (const RobotConfig& r : s.robots) {
        const auto& colours = s.observer.robot_colours;
        EXPECT_TRUE(std::any_of(colours.begin(), colours.end(),
                                [&](const auto& c) { return c.first == r.id; }))
            << "robot " << r.id;
      }
    }
  }
}

// The whole floor of each arena is in the Observer's image (a 9 × 9 grid, with a margin).
TEST(ShippedScenarios, WholeFloorInView) {
  for (const char* file : {"scenarios/arena1.yaml", "scenarios/arena2.yaml"}) {
    SCOPED_TRACE(file);
    const Scenario s = load_scenario(file);
    for (int i = 0; i <= 8; ++i) {
      for (int j = 0; j <= 8; ++j) {
        const Vec3 p{s.arena.width_m * i / 8.0, s.arena.length_m * j / 8.0, 0.0};
        const auto px = project_to_image(s.overhead, p);
        ASSERT_TRUE(px.has_value());
        EXPECT_GT((*px)[0], 20.0);
        EXPECT_LT((*px)[0], s.overhead.intrinsics.width_px - 20.0);
        EXPECT_GT((*px)[1], 20.0);
        EXPECT_LT((*px)[1], s.overhead.intrinsics.height_px - 20.0);
      }
    }
  }
}

// Image |D1| − |D2| (marker-to-goal pixel distances) with the box at `theta` (rad), markers on
// its top face near each end.
double image_d1_minus_d2(const Scenario& s, double theta) {
  const double half = s.box.length_m / 2 - s.box.markers.inset_m;
  const auto px = [&](double x, double y, double z) {
    return *project_to_image(s.overhead, Vec3{x, y, z});
  };
  const auto g = px(s.goal.pose.x, s.goal.pose.y, s.goal.height_m);
  const auto a = px(s.box.pose.x + half * std::cos(theta), s.box.pose.y + half * std::sin(theta),
                    s.box.height_m);
  const auto b = px(s.box.pose.x - half * std::cos(theta), s.box.pose.y - half * std::sin(theta),
                    s.box.height_m);
  return std::hypot(a[0] - g[0], a[1] - g[1]) - std::hypot(b[0] - g[0], b[1] - g[1]);
}

// The robots' only notion of "aligned" is D1 = D2 in the Observer's pixels. With Arena 1's
// camera that must be (nearly) world alignment at A's and B's starts, or the robots push the
// box diagonally (docs/calibration.md: a corner camera put A 22° off, the top edge B 31°).
TEST(ShippedScenarios, ImageAlignmentIsWorldAlignmentAtTheStarts) {
  for (const char* file : {"scenarios/exp_a.yaml", "scenarios/exp_b.yaml"}) {
    const Scenario s = load_scenario(file);
    const double facing = std::atan2(s.goal.pose.y - s.box.pose.y, s.goal.pose.x - s.box.pose.x) -
                          kPi / 2;                // the box axis whose normal points at the goal
    double lo = facing - 1.0, hi = facing + 1.0;  // D1 − D2 changes sign once in between
    const bool lo_positive = image_d1_minus_d2(s, lo) > 0;
    ASSERT_NE(lo_positive, image_d1_minus_d2(s, hi) > 0) << file;
    for (int i = 0; i < 50; ++i) {
      const double mid = 0.5 * (lo + hi);
      (image_d1_minus_d2(s, mid) > 0) == lo_positive ? lo = mid : hi = mid;
    }
    const double bias_deg = (0.5 * (lo + hi) - facing) * 180.0 / kPi;
    std::cout << file << ": D1 = D2 " << bias_deg << " deg from world alignment\n";
    EXPECT_LT(std::abs(bias_deg), 5.0) << file;
  }
}

// Arena 2's far end is strongly foreshortened: a metre there spans far fewer pixels than near.
TEST(ShippedScenarios, Arena2FarEndForeshortened) {
  const Scenario s = load_scenario("scenarios/arena2.yaml");
  const double y = s.arena.length_m / 2;
  const auto near0 = *project_to_image(s.overhead, {0.0, y, 0.0});
  const auto near1 = *project_to_image(s.overhead, {1.0, y, 0.0});
  const auto far0 = *project_to_image(s.overhead, {s.arena.width_m - 1.0, y, 0.0});
  const auto far1 = *project_to_image(s.overhead, {s.arena.width_m, y, 0.0});
  EXPECT_GT(std::abs(near1[1] - near0[1]), 4.0 * std::abs(far1[1] - far0[1]));
}

TEST(ShippedScenarios, ArenaDimensions) {
  const Scenario a1 = load_scenario("scenarios/arena1.yaml");
  EXPECT_DOUBLE_EQ(a1.arena.width_m, 3.658);
  EXPECT_DOUBLE_EQ(a1.arena.length_m, 3.353);
  EXPECT_DOUBLE_EQ(a1.overhead.position.z, 2.90);
  EXPECT_EQ(a1.overhead.intrinsics.width_px, 1920);
  EXPECT_NEAR(a1.overhead.intrinsics.hfov_rad, 70.0 * kPi / 180.0, 1e-12);
  const Scenario a2 = load_scenario("scenarios/arena2.yaml");
  EXPECT_DOUBLE_EQ(a2.arena.width_m, 6.706);
  EXPECT_DOUBLE_EQ(a2.arena.length_m, 2.438);
  EXPECT_DOUBLE_EQ(a2.box.length_m, 0.838);  // from lab.yaml
}

TEST(ShippedScenarios, ExperimentSetups) {
  const Scenario a = load_scenario("scenarios/exp_a.yaml");
  EXPECT_EQ(a.experiment.trials, 20);
  EXPECT_EQ(a.experiment.stop.kind, StopKind::kBoxTouchesGoal);
  EXPECT_NEAR(distance(a.box.pose, a.goal.pose), 3.05, 0.1);
  EXPECT_EQ(a.robots.size(), 2u);
  EXPECT_TRUE(a.experiment.randomise.dock_robots_behind_box);

  const Scenario b = load_scenario("scenarios/exp_b.yaml");
  EXPECT_EQ(b.experiment.trials, 20);
  EXPECT_EQ(b.experiment.stop.kind, StopKind::kCentroidWithinPx);
  EXPECT_DOUBLE_EQ(b.experiment.stop.within_px, 160.0);
  EXPECT_TRUE(b.experiment.stop.or_touches);
  EXPECT_NEAR(distance(b.box.pose, b.goal.pose), 3.66, 0.05);

  const Scenario c = load_scenario("scenarios/exp_c.yaml");
  EXPECT_EQ(c.arena.name, "arena2");
  EXPECT_EQ(c.box.markers.kind, MarkerKind::kCube);
  EXPECT_EQ(c.experiment.trials, 10);
  EXPECT_DOUBLE_EQ(c.experiment.stop.within_px, 40.0);

  const Scenario d = load_scenario("scenarios/exp_d.yaml");
  EXPECT_EQ(d.experiment.trials, 15);
  ASSERT_TRUE(d.experiment.randomise.box_theta.has_value());
  EXPECT_NEAR(d.experiment.randomise.box_theta->max, kPi / 4, 1e-12);
  EXPECT_TRUE(d.experiment.randomise.goal_x.has_value());

  const Scenario e = load_scenario("scenarios/exp_e.yaml");
  EXPECT_EQ(e.experiment.trials, 15);
  EXPECT_EQ(e.robots.size(), 1u);
  EXPECT_EQ(e.experiment.stop.kind, StopKind::kRobotDocked);
  EXPECT_TRUE(e.experiment.randomise.robot_theta.has_value());
  // Every experiment's robots are tracked by their top LEDs (SEARCH needs the positions).
  for (const char* file : {"scenarios/exp_a.yaml", "scenarios/exp_b.yaml", "scenarios/exp_c.yaml",
                           "scenarios/exp_d.yaml", "scenarios/exp_e.yaml"}) {
    const Scenario x = load_scenario(file);
    for (const RobotConfig& r : x.robots) {
      const bool tracked =
          std::any_of(x.observer.robot_colours.begin(), x.observer.robot_colours.end(),
                      [&](const auto& c) { return c.first == r.id; });
      EXPECT_TRUE(tracked) << file << " robot " << r.id;
    }
  }
}

// The study files differ from their base only in the parameter studied.
TEST(ShippedScenarios, StudiesChangeOneParameter) {
  const Scenario a = load_scenario("scenarios/exp_a.yaml");
  const Scenario d20 = load_scenario("scenarios/study_dtau20.yaml");
  const Scenario d40 = load_scenario("scenarios/study_dtau40.yaml");
  EXPECT_DOUBLE_EQ(d20.behavior.d1d2_threshold_px, 20.0);
  EXPECT_DOUBLE_EQ(d40.behavior.d1d2_threshold_px, 40.0);
  EXPECT_DOUBLE_EQ(d20.behavior.push_max_s, a.behavior.push_max_s);
  EXPECT_EQ(d20.experiment.trials, a.experiment.trials);

  const Scenario t46 = load_scenario("scenarios/study_t46.yaml");
  const Scenario t58 = load_scenario("scenarios/study_t58.yaml");
  EXPECT_DOUBLE_EQ(t46.behavior.push_min_s, 4.0);
  EXPECT_DOUBLE_EQ(t46.behavior.push_max_s, 6.0);
  EXPECT_DOUBLE_EQ(t58.behavior.push_min_s, 5.0);
  EXPECT_DOUBLE_EQ(t58.behavior.push_max_s, 8.0);
  EXPECT_EQ(t58.box.markers.kind, MarkerKind::kCube);
}

}  // namespace
}  // namespace coop::sim
