// Internal: the scene's triangle lists, built on the CPU from the scenario (object frames,
// metres, z up).
#pragma once

#include <vector>

#include "coop/sim/render/scene_renderer.hpp"
#include "mesh_builder.hpp"

namespace coop::sim::render {

/// The room around the arena: a wide enough floor and walls that any sensible overhead camera
/// sees a plausible lab rather than the void.
struct RoomBounds {
  double x_min, y_min, x_max, y_max, height;
};
RoomBounds room_bounds(const Scenario& scenario);

/// Floor (vinyl tiles with a low-frequency mottle, as vertex colours: no texture fetch),
/// arena walls and the room's walls. World frame.
MeshBuilder build_static_solids(const Scenario& scenario);
/// Things lying on the floor, drawn with a polygon offset: the arena's boundary tape,
/// checkerboards and floor patches. World frame.
MeshBuilder build_floor_decals(const Scenario& scenario, const std::vector<Checkerboard>& boards,
                               const std::vector<FloorPatch>& patches);

/// The box in its own frame (centre of the footprint at the origin, long axis along x), with
/// cube markers if it has them.
MeshBuilder build_box(const BoxConfig& box);
/// The box's patch markers (top and side faces), drawn with a polygon offset. Box frame.
MeshBuilder build_box_patches(const BoxConfig& box);
/// The goal in its own frame.
MeshBuilder build_goal(const GoalConfig& goal);
/// A Khepera IV body with its top LED colour as a disc on top, in its own frame.
MeshBuilder build_robot(const RobotModel& model, Rgb8 led);

}  // namespace coop::sim::render
