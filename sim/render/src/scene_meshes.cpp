#include "scene_meshes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace coop::sim::render {
namespace {

constexpr double kTile_m = 0.6096;  // 2 ft floor tiles: few vertices (the eyes pay per vertex)
constexpr double kTape_m = 0.05;    // boundary tape width
constexpr double kWallThickness_m = 0.019;
constexpr Rgb8 kTape{215, 185, 60};
constexpr Rgb8 kArenaWall{200, 186, 152};  // plywood
constexpr Rgb8 kRoomWall{204, 202, 194};
constexpr Rgb8 kSkirting{88, 84, 80};
constexpr Rgb8 kBoardWhite{236, 236, 232};
constexpr Rgb8 kBoardBlack{22, 22, 24};
constexpr Rgb8 kRobotBody{52, 52, 58};
constexpr Rgb8 kRobotTop{118, 120, 126};

// Smooth value noise in [−1, 1] from an integer lattice hash (a fixed look, not seeded).
double lattice(int i, int j) {
  std::uint32_t h =
      static_cast<std::uint32_t>(i) * 73856093u ^ static_cast<std::uint32_t>(j) * 19349663u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return (h & 0xffff) / 32767.5 - 1.0;
}

double value_noise(double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const int i = static_cast<int>(fx), j = static_cast<int>(fy);
  double tx = x - fx, ty = y - fy;
  tx = tx * tx * (3.0 - 2.0 * tx);
  ty = ty * ty * (3.0 - 2.0 * ty);
  const double a = lattice(i, j) + tx * (lattice(i + 1, j) - lattice(i, j));
  const double b = lattice(i, j + 1) + tx * (lattice(i + 1, j + 1) - lattice(i, j + 1));
  return a + ty * (b - a);
}

Rgb8 scaled(Rgb8 c, double k) {
  auto ch = [k](std::uint8_t v) {
    return static_cast<std::uint8_t>(std::clamp(std::lround(v * k), 0L, 255L));
  };
  return {ch(c.r), ch(c.g), ch(c.b)};
}

// Floor brightness at a point: a slow mottle plus wear, about ±6 %.
double mottle(double x, double y) {
  return 1.0 + 0.045 * value_noise(x / 0.9, y / 0.9) +
         0.02 * value_noise(x / 0.23 + 17.0, y / 0.23);
}

void floor_tiles(MeshBuilder& m, const RoomBounds& room, Rgb8 base) {
  const int nx = static_cast<int>(std::ceil((room.x_max - room.x_min) / kTile_m));
  const int ny = static_cast<int>(std::ceil((room.y_max - room.y_min) / kTile_m));
  const double x0 = std::floor(room.x_min / kTile_m) * kTile_m;
  const double y0 = std::floor(room.y_min / kTile_m) * kTile_m;
  constexpr int kSub = 1;  // quads per tile side (vertex count is what the eyes pay for)
  for (int i = 0; i <= nx; ++i) {
    for (int j = 0; j <= ny; ++j) {
      const double tone = 1.0 + 0.022 * lattice(i + 1000, j - 1000);
      for (int a = 0; a < kSub; ++a) {
        for (int b = 0; b < kSub; ++b) {
          const double s = kTile_m / kSub;
          const double xa = x0 + i * kTile_m + a * s, ya = y0 + j * kTile_m + b * s;
          const P3 p[4] = {{xa, ya, 0}, {xa + s, ya, 0}, {xa + s, ya + s, 0}, {xa, ya + s, 0}};
          Rgb8 c[4];
          for (int k = 0; k < 4; ++k) c[k] = scaled(base, tone * mottle(p[k].x, p[k].y));
          m.quad4(p[0], p[1], p[2], p[3], {0, 0, 1}, c);
        }
      }
    }
  }
}

void room_walls(MeshBuilder& m, const RoomBounds& r) {
  const double t = 0.1, skirt = 0.1;
  m.block({r.x_min - t, r.y_min - t, 0}, {r.x_min, r.y_max + t, r.height}, kRoomWall);
  m.block({r.x_max, r.y_min - t, 0}, {r.x_max + t, r.y_max + t, r.height}, kRoomWall);
  m.block({r.x_min - t, r.y_min - t, 0}, {r.x_max + t, r.y_min, r.height}, kRoomWall);
  m.block({r.x_min - t, r.y_max, 0}, {r.x_max + t, r.y_max + t, r.height}, kRoomWall);
  // Skirting boards, just proud of the walls.
  const double e = 0.004;
  m.block({r.x_min, r.y_min, 0}, {r.x_min + e, r.y_max, skirt}, kSkirting);
  m.block({r.x_max - e, r.y_min, 0}, {r.x_max, r.y_max, skirt}, kSkirting);
  m.block({r.x_min, r.y_min, 0}, {r.x_max, r.y_min + e, skirt}, kSkirting);
  m.block({r.x_min, r.y_max - e, 0}, {r.x_max, r.y_max, skirt}, kSkirting);
}

void checkerboard(MeshBuilder& m, const Checkerboard& b) {
  const double w = b.squares_x * b.square_m, h = b.squares_y * b.square_m;
  const double c = std::cos(b.pose.theta), s = std::sin(b.pose.theta);
  auto rect = [&](double x0, double y0, double x1, double y1, Rgb8 colour) {
    const double mx = 0.5 * (x0 + x1), my = 0.5 * (y0 + y1);
    m.flat_rect(b.pose.x + c * mx - s * my, b.pose.y + s * mx + c * my, 0.0, x1 - x0, y1 - y0,
                b.pose.theta, colour);
  };
  const double hw = 0.5 * w, hh = 0.5 * h, mg = b.margin_m;
  // White margin as four strips around the squares (no overlap, so one decal layer suffices).
  rect(-hw - mg, -hh - mg, hw + mg, -hh, kBoardWhite);
  rect(-hw - mg, hh, hw + mg, hh + mg, kBoardWhite);
  rect(-hw - mg, -hh, -hw, hh, kBoardWhite);
  rect(hw, -hh, hw + mg, hh, kBoardWhite);
  for (int i = 0; i < b.squares_x; ++i)
    for (int j = 0; j < b.squares_y; ++j)
      rect(-hw + i * b.square_m, -hh + j * b.square_m, -hw + (i + 1) * b.square_m,
           -hh + (j + 1) * b.square_m, (i + j) % 2 == 0 ? kBoardBlack : kBoardWhite);
}

}  // namespace

RoomBounds room_bounds(const Scenario& sc) {
  const double margin = 1.5;
  const Vec3& cam = sc.overhead.position;
  RoomBounds r{std::min(0.0, cam.x) - margin, std::min(0.0, cam.y) - margin,
               std::max(sc.arena.width_m, cam.x) + margin,
               std::max(sc.arena.length_m, cam.y) + margin, std::max(3.0, cam.z + 0.4)};
  return r;
}

MeshBuilder build_static_solids(const Scenario& sc) {
  MeshBuilder m;
  const RoomBounds room = room_bounds(sc);
  floor_tiles(m, room, sc.floor.colour);
  room_walls(m, room);
  if (sc.arena.walls) {
    const double W = sc.arena.width_m, L = sc.arena.length_m, t = kWallThickness_m;
    const double h = sc.arena.wall_height_m;
    m.block({-t, -t, 0}, {0, L + t, h}, kArenaWall);
    m.block({W, -t, 0}, {W + t, L + t, h}, kArenaWall);
    m.block({0, -t, 0}, {W, 0, h}, kArenaWall);
    m.block({0, L, 0}, {W, L + t, h}, kArenaWall);
  }
  return m;
}

MeshBuilder build_floor_decals(const Scenario& sc, const std::vector<Checkerboard>& boards,
                               const std::vector<FloorPatch>& patches) {
  MeshBuilder m;
  const double W = sc.arena.width_m, L = sc.arena.length_m, t = kTape_m;
  // Tape just inside the boundary.
  m.flat_rect(0.5 * W, 0.5 * t, 0.0, W, t, 0.0, kTape);
  m.flat_rect(0.5 * W, L - 0.5 * t, 0.0, W, t, 0.0, kTape);
  m.flat_rect(0.5 * t, 0.5 * L, 0.0, t, L - 2 * t, 0.0, kTape);
  m.flat_rect(W - 0.5 * t, 0.5 * L, 0.0, t, L - 2 * t, 0.0, kTape);
  for (const Checkerboard& b : boards) checkerboard(m, b);
  for (const FloorPatch& p : patches)
    m.flat_rect(p.pose.x, p.pose.y, 0.0, p.size_x_m, p.size_y_m, p.pose.theta, p.colour);
  return m;
}

MeshBuilder build_box(const BoxConfig& box) {
  MeshBuilder m;
  const double hl = 0.5 * box.length_m, hw = 0.5 * box.width_m;
  m.block({-hl, -hw, 0}, {hl, hw, box.height_m}, box.colour);
  const MarkerConfig& mk = box.markers;
  if (mk.kind == MarkerKind::kCube) {
    const double s = mk.size_m;
    m.block({hl, -0.5 * s, 0}, {hl + s, 0.5 * s, s}, mk.colour);
    m.block({-hl - s, -0.5 * s, 0}, {-hl, 0.5 * s, s}, mk.colour);
  }
  return m;
}

MeshBuilder build_box_patches(const BoxConfig& box) {
  MeshBuilder m;
  const MarkerConfig& mk = box.markers;
  if (mk.kind != MarkerKind::kPatch) return m;
  const double hl = 0.5 * box.length_m, hw = 0.5 * box.width_m, h = box.height_m;
  const double s = mk.size_m, along = hl - mk.inset_m;
  // A patch wider than the box (4.5 in on 4.4 in) is cut to the top face's width.
  const double across = std::min(s, box.width_m);
  const double z0 = std::max(0.0, h - s);  // side patches hang from the top edge
  for (double sign : {1.0, -1.0}) {
    const double x = sign * along;
    if (mk.on_top) m.flat_rect(x, 0.0, h, s, across, 0.0, mk.colour);
    if (mk.on_sides) {
      const double x0 = x - 0.5 * s, x1 = x + 0.5 * s;
      m.quad({x0, hw, z0}, {x1, hw, z0}, {x1, hw, h}, {x0, hw, h}, {0, 1, 0}, mk.colour);
      m.quad({x0, -hw, z0}, {x1, -hw, z0}, {x1, -hw, h}, {x0, -hw, h}, {0, -1, 0}, mk.colour);
    }
  }
  return m;
}

MeshBuilder build_goal(const GoalConfig& goal) {
  MeshBuilder m;
  const double hx = 0.5 * goal.size_x_m, hy = 0.5 * goal.size_y_m;
  m.block({-hx, -hy, 0}, {hx, hy, goal.height_m}, goal.colour);
  return m;
}

MeshBuilder build_robot(const RobotModel& model, Rgb8 led) {
  MeshBuilder m;
  m.cylinder(model.body_radius_m, model.body_height_m, 32, kRobotBody, kRobotTop,
             0.3 * model.body_radius_m, led);
  return m;
}

}  // namespace coop::sim::render
