// Clearances between the shapes of a scenario on the floor: the box and the goal as rectangles,
// robots as circles, the arena's walls. Used by the loader (hand-placed poses) and by the
// trial's placement (drawn poses), so both judge a pose alike.
#pragma once

#include <array>

#include "coop/sim/scenario.hpp"

namespace coop::sim {

/// A rectangle's corners, in a consistent winding.
using Quad = std::array<Vec2, 4>;

Quad rect_corners(const Pose2& pose, double size_x, double size_y);
/// 0 when overlapping, else the gap between the two shapes, metres.
double quad_quad_distance(const Quad& a, const Quad& b);
double circle_quad_distance(Vec2 centre, double radius, const Quad& q);
double circle_circle_distance(Vec2 a, double ra, Vec2 b, double rb);
/// Distance from a shape's extreme extent to the arena walls (negative = outside).
double quad_wall_clearance(const Quad& q, const ArenaConfig& arena);
double circle_wall_clearance(Vec2 centre, double radius, const ArenaConfig& arena);

}  // namespace coop::sim
