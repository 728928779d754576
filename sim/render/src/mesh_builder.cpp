#include "mesh_builder.hpp"

#include <cmath>

#include "coop/platform/math.hpp"

namespace coop::sim::render {

void MeshBuilder::vertex(P3 p, P3 n, Rgb8 c) {
  v_.push_back(Vertex{{static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)},
                      {static_cast<float>(n.x), static_cast<float>(n.y), static_cast<float>(n.z)},
                      {c.r, c.g, c.b, 255}});
}

void MeshBuilder::quad(P3 a, P3 b, P3 c, P3 d, P3 normal, Rgb8 colour) {
  const Rgb8 colours[4] = {colour, colour, colour, colour};
  quad4(a, b, c, d, normal, colours);
}

void MeshBuilder::quad4(P3 a, P3 b, P3 c, P3 d, P3 normal, const Rgb8 colours[4]) {
  // Wind every face counter-clockwise seen from the side its normal points to, so back faces
  // can be culled.
  const P3 u{b.x - a.x, b.y - a.y, b.z - a.z}, v{c.x - a.x, c.y - a.y, c.z - a.z};
  const double facing = (u.y * v.z - u.z * v.y) * normal.x + (u.z * v.x - u.x * v.z) * normal.y +
                        (u.x * v.y - u.y * v.x) * normal.z;
  if (facing < 0.0) {
    const Rgb8 reversed[4] = {colours[0], colours[3], colours[2], colours[1]};
    quad4(a, d, c, b, normal, reversed);
    return;
  }
  vertex(a, normal, colours[0]);
  vertex(b, normal, colours[1]);
  vertex(c, normal, colours[2]);
  vertex(a, normal, colours[0]);
  vertex(c, normal, colours[2]);
  vertex(d, normal, colours[3]);
}

void MeshBuilder::block(P3 lo, P3 hi, Rgb8 colour) {
  const double x0 = lo.x, y0 = lo.y, z0 = lo.z, x1 = hi.x, y1 = hi.y, z1 = hi.z;
  quad({x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}, {0, 0, 1}, colour);
  quad({x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}, {0, -1, 0}, colour);
  quad({x0, y1, z0}, {x1, y1, z0}, {x1, y1, z1}, {x0, y1, z1}, {0, 1, 0}, colour);
  quad({x0, y0, z0}, {x0, y1, z0}, {x0, y1, z1}, {x0, y0, z1}, {-1, 0, 0}, colour);
  quad({x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}, {1, 0, 0}, colour);
}

void MeshBuilder::flat_rect(double cx, double cy, double z, double size_x, double size_y,
                            double theta, Rgb8 colour) {
  const double c = std::cos(theta), s = std::sin(theta);
  const double hx = 0.5 * size_x, hy = 0.5 * size_y;
  auto corner = [&](double dx, double dy) {
    return P3{cx + c * dx - s * dy, cy + s * dx + c * dy, z};
  };
  quad(corner(-hx, -hy), corner(hx, -hy), corner(hx, hy), corner(-hx, hy), {0, 0, 1}, colour);
}

void MeshBuilder::disc(double cx, double cy, double z, double radius, int segments, Rgb8 colour) {
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2.0 * kPi * i / segments, a1 = 2.0 * kPi * (i + 1) / segments;
    vertex({cx, cy, z}, {0, 0, 1}, colour);
    vertex({cx + radius * std::cos(a0), cy + radius * std::sin(a0), z}, {0, 0, 1}, colour);
    vertex({cx + radius * std::cos(a1), cy + radius * std::sin(a1), z}, {0, 0, 1}, colour);
  }
}

void MeshBuilder::cylinder(double radius, double height, int segments, Rgb8 side, Rgb8 top,
                           double centre_radius, Rgb8 centre) {
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2.0 * kPi * i / segments, a1 = 2.0 * kPi * (i + 1) / segments;
    const P3 n0{std::cos(a0), std::sin(a0), 0}, n1{std::cos(a1), std::sin(a1), 0};
    const P3 b0{radius * n0.x, radius * n0.y, 0}, b1{radius * n1.x, radius * n1.y, 0};
    const P3 t0{b0.x, b0.y, height}, t1{b1.x, b1.y, height};
    vertex(b0, n0, side);
    vertex(b1, n1, side);
    vertex(t1, n1, side);
    vertex(b0, n0, side);
    vertex(t1, n1, side);
    vertex(t0, n0, side);
    const P3 c0{centre_radius * n0.x, centre_radius * n0.y, height};
    const P3 c1{centre_radius * n1.x, centre_radius * n1.y, height};
    quad(c0, t0, t1, c1, {0, 0, 1}, top);
  }
  disc(0.0, 0.0, height, centre_radius, segments, centre);
}

}  // namespace coop::sim::render
