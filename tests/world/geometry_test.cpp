// Marker and goal positions in 3-D.
#include <gtest/gtest.h>

#include "coop/sim/geometry.hpp"
#include "world_test_util.hpp"

namespace coop::sim {
namespace {

using namespace testing;

TEST(Geometry, TopPatchesSitInsetFromEachEnd) {
  BoxConfig box;  // 0.838 × 0.112 × 0.183, patches 0.07 from the ends, on top
  const auto m = marker_centres(box, Pose2{1.0, 2.0, kPi / 2});
  const double along = 0.838 / 2 - 0.07;
  EXPECT_NEAR(m[0].x, 1.0, 1e-12);
  EXPECT_NEAR(m[0].y, 2.0 + along, 1e-12);  // end A is +x of the box frame, here +y
  EXPECT_NEAR(m[1].y, 2.0 - along, 1e-12);
  EXPECT_DOUBLE_EQ(m[0].z, 0.183);
}

TEST(Geometry, SidePatchesSitOnTheSideFace) {
  BoxConfig box;
  box.markers.on_top = false;
  const auto m = marker_centres(box, Pose2{0.0, 0.0, 0.0});
  EXPECT_NEAR(m[0].x, 0.838 / 2 - 0.07, 1e-12);
  EXPECT_NEAR(m[0].y, 0.112 / 2, 1e-12);
  EXPECT_NEAR(m[0].z, 0.183 - 0.114 / 2, 1e-12);
}

TEST(Geometry, CubesStandAgainstTheEnds) {
  BoxConfig box;
  box.markers.kind = MarkerKind::kCube;
  const auto m = marker_centres(box, Pose2{0.5, 0.5, kPi});
  EXPECT_NEAR(m[0].x, 0.5 - (0.838 / 2 + 0.114 / 2), 1e-12);
  EXPECT_NEAR(m[1].x, 0.5 + (0.838 / 2 + 0.114 / 2), 1e-12);
  EXPECT_NEAR(m[0].y, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(m[0].z, 0.114);
}

TEST(Geometry, GoalTopCentre) {
  GoalConfig goal;
  const Vec3 c = goal_top_centre(goal, Pose2{2.0, 3.0, 0.4});
  EXPECT_DOUBLE_EQ(c.x, 2.0);
  EXPECT_DOUBLE_EQ(c.y, 3.0);
  EXPECT_DOUBLE_EQ(c.z, goal.height_m);
}

}  // namespace
}  // namespace coop::sim
