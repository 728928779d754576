// The scene of one world snapshot as convex solids with flat faces, for projected sensing: what
// the renderer draws (sim/render/src/scene_meshes.cpp), reduced to what a colour threshold can
// see (the red markers, the green goal, the robots' top LEDs) and what hides it (the box, the
// marker cubes, the goal, the robots). Plain geometry: no GL, no pixels.
#pragma once

#include <array>
#include <vector>

#include <opencv2/core.hpp>

#include "coop/sim/scenario.hpp"
#include "coop/sim/world.hpp"

namespace coop::sim::projected {

/// What colour class a face shows to the Observer's thresholds.
enum class FaceClass { kNone, kMarkerA, kMarkerB, kGoal, kLed };

/// A flat convex polygon (world metres, counter-clockwise seen from outside).
struct Face {
  std::vector<cv::Vec3d> vertices;
  cv::Vec3d normal;  ///< outward unit normal
  FaceClass cls = FaceClass::kNone;
  int robot = -1;  ///< kLed: the snapshot's robot index
};

/// A convex solid: the faces that colour it (a patch lies on its solid's surface) and the
/// corners that bound it (its silhouette is their convex hull).
struct Solid {
  std::vector<cv::Vec3d> corners;
  std::vector<std::array<int, 2>> edges;  ///< corner index pairs, for clipping at a plane
  std::vector<Face> faces;                ///< coloured faces only
  int robot = -1;                         ///< a robot's body: its snapshot index
  cv::Vec3d centre;                       ///< a sphere around the corners (culling)
  double radius = 0;
};

/// Every solid of the snapshot: the box (with its patches), each marker cube, the goal, each
/// robot (a 16-sided prism with its top LED disc). `sides` sets the prism's sides.
std::vector<Solid> scene_solids(const Scenario& scenario, const WorldSnapshot& snapshot,
                                int sides = 16);

}  // namespace coop::sim::projected
