// Marker and goal positions in 3-D (see geometry.hpp).
#include "coop/sim/geometry.hpp"

namespace coop::sim {

std::array<Vec3, 2> marker_centres(const BoxConfig& box, const Pose2& box_pose) {
  const MarkerConfig& mk = box.markers;
  double along = 0.0, across = 0.0, z = 0.0;
  if (mk.kind == MarkerKind::kCube) {
    along = box.length_m / 2 + mk.size_m / 2;  // cube standing against the end face
    z = mk.size_m;
  } else if (mk.on_top) {
    along = box.length_m / 2 - mk.inset_m;
    z = box.height_m;
  } else {
    along = box.length_m / 2 - mk.inset_m;
    across = box.width_m / 2;  // the patch on the +y side face (box frame)
    z = box.height_m - mk.size_m / 2;
  }
  std::array<Vec3, 2> out;
  for (int i = 0; i < 2; ++i) {
    const double sign = i == 0 ? 1.0 : -1.0;
    const Vec2 p = to_world(box_pose, sign * along, across);
    out[i] = Vec3{p.x, p.y, z};
  }
  return out;
}

Vec3 goal_top_centre(const GoalConfig& goal, const Pose2& goal_pose) {
  return Vec3{goal_pose.x, goal_pose.y, goal.height_m};
}

}  // namespace coop::sim
