// Internal: triangle-list builders for the scene's simple solids, in an object frame (metres,
// z up).
#pragma once

#include <vector>

#include "coop/platform/types.hpp"
#include "gl.hpp"

namespace coop::sim::render {

struct P3 {
  double x = 0.0, y = 0.0, z = 0.0;
};

class MeshBuilder {
 public:
  /// A planar quad a-b-c-d (either winding in; stored counter-clockwise seen from the side the
  /// normal points to, for back-face culling) with one normal and colour.
  void quad(P3 a, P3 b, P3 c, P3 d, P3 normal, Rgb8 colour);
  /// A quad with a colour per corner (the floor's mottling).
  void quad4(P3 a, P3 b, P3 c, P3 d, P3 normal, const Rgb8 colours[4]);
  /// An axis-aligned solid from (x0, y0, z0) to (x1, y1, z1), every face but the bottom.
  void block(P3 lo, P3 hi, Rgb8 colour);
  /// A horizontal rectangle at height z, centred at (cx, cy), rotated by theta (radians).
  void flat_rect(double cx, double cy, double z, double size_x, double size_y, double theta,
                 Rgb8 colour);
  /// A horizontal disc at height z.
  void disc(double cx, double cy, double z, double radius, int segments, Rgb8 colour);
  /// A vertical cylinder standing on z = 0 (side and top; smooth side normals). The top is a
  /// ring in `top` around a centre disc of `centre_radius` in `centre` (no coplanar overlap).
  void cylinder(double radius, double height, int segments, Rgb8 side, Rgb8 top,
                double centre_radius, Rgb8 centre);

  const std::vector<Vertex>& vertices() const { return v_; }
  bool empty() const { return v_.empty(); }

 private:
  void vertex(P3 p, P3 n, Rgb8 c);
  std::vector<Vertex> v_;
};

}  // namespace coop::sim::render
