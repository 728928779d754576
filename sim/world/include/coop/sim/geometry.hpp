// Where things are in 3-D, from a scenario and a snapshot: shared by the renderer, the
// ground-truth metrics and the tests.
#pragma once

#include <array>

#include "coop/sim/scenario.hpp"

namespace coop::sim {

/// Floor point of a body-frame offset (metres) under a pose.
inline Vec2 to_world(const Pose2& pose, double dx, double dy);

/// The 3-D centre of each red marker as the Observer sees it from above: the top patch's centre
/// (patches on top), else the side patch's centre (sides only), or the cube's top-face centre.
/// Index 0 is the end at +x of the box frame ("end A"), 1 the end at −x.
std::array<Vec3, 2> marker_centres(const BoxConfig& box, const Pose2& box_pose);

/// The box centroid on the floor plane, metres.
inline Vec2 box_centroid(const Pose2& box_pose) { return Vec2{box_pose.x, box_pose.y}; }

/// The goal's top-face centre (what the Observer's green blob is centred on).
Vec3 goal_top_centre(const GoalConfig& goal, const Pose2& goal_pose);

}  // namespace coop::sim

#include <cmath>

namespace coop::sim {
inline Vec2 to_world(const Pose2& pose, double dx, double dy) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  return Vec2{pose.x + c * dx - s * dy, pose.y + s * dx + c * dy};
}
}  // namespace coop::sim
