#include "coop/sim/projected/solids.hpp"

#include <algorithm>
#include <cmath>

#include "coop/platform/math.hpp"

namespace coop::sim::projected {
namespace {

/// Places object-frame points at a floor pose.
struct Placer {
  Pose2 pose;
  cv::Vec3d at(double x, double y, double z) const {
    const double c = std::cos(pose.theta), s = std::sin(pose.theta);
    return {pose.x + c * x - s * y, pose.y + s * x + c * y, z};
  }
  cv::Vec3d dir(double x, double y, double z) const {
    const double c = std::cos(pose.theta), s = std::sin(pose.theta);
    return {c * x - s * y, s * x + c * y, z};
  }
};

/// An axis-aligned block in the object frame [x0, x1] × [y0, y1] × [z0, z1]: 8 corners, 12 edges.
Solid block(const Placer& p, double x0, double y0, double z0, double x1, double y1, double z1) {
  Solid s;
  for (int i = 0; i < 8; ++i)
    s.corners.push_back(p.at((i & 1) ? x1 : x0, (i & 2) ? y1 : y0, (i & 4) ? z1 : z0));
  for (int i = 0; i < 8; ++i)
    for (int bit : {1, 2, 4})
      if (!(i & bit)) s.edges.push_back({i, i | bit});
  return s;
}

/// The five faces of a block that can be seen (not the bottom), all of class `cls`.
void block_faces(const Placer& p, double x0, double y0, double z0, double x1, double y1, double z1,
                 FaceClass cls, Solid& s) {
  auto face = [&](std::vector<cv::Vec3d> v, cv::Vec3d n) {
    s.faces.push_back(Face{std::move(v), p.dir(n[0], n[1], n[2]), cls, -1});
  };
  face({p.at(x0, y0, z1), p.at(x1, y0, z1), p.at(x1, y1, z1), p.at(x0, y1, z1)}, {0, 0, 1});
  face({p.at(x0, y0, z0), p.at(x1, y0, z0), p.at(x1, y0, z1), p.at(x0, y0, z1)}, {0, -1, 0});
  face({p.at(x1, y1, z0), p.at(x0, y1, z0), p.at(x0, y1, z1), p.at(x1, y1, z1)}, {0, 1, 0});
  face({p.at(x1, y0, z0), p.at(x1, y1, z0), p.at(x1, y1, z1), p.at(x1, y0, z1)}, {1, 0, 0});
  face({p.at(x0, y1, z0), p.at(x0, y0, z0), p.at(x0, y0, z1), p.at(x0, y1, z1)}, {-1, 0, 0});
}

/// A rectangle on a face: centre c, half extents along u and v (object frame), normal n.
Face rect_face(const Placer& p, cv::Vec3d c, cv::Vec3d u, cv::Vec3d v, cv::Vec3d n, FaceClass cls) {
  Face f;
  for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
    const cv::Vec3d q = c + a * u + b * v;
    f.vertices.push_back(p.at(q[0], q[1], q[2]));
  }
  f.normal = p.dir(n[0], n[1], n[2]);
  f.cls = cls;
  return f;
}

}  // namespace

std::vector<Solid> scene_solids(const Scenario& sc, const WorldSnapshot& snap, int sides) {
  std::vector<Solid> out;
  const BoxConfig& box = sc.box;
  const MarkerConfig& mk = box.markers;
  const Placer bp{snap.box.pose};
  const double hl = 0.5 * box.length_m, hw = 0.5 * box.width_m, h = box.height_m;

  Solid body = block(bp, -hl, -hw, 0, hl, hw, h);
  if (mk.kind == MarkerKind::kPatch) {
    // As build_box_patches: top patches cut to the box's width, side patches from the top edge.
    const double s = mk.size_m, along = hl - mk.inset_m, across = std::min(s, box.width_m);
    const double z0 = std::max(0.0, h - s);
    for (int k = 0; k < 2; ++k) {
      const FaceClass cls = k == 0 ? FaceClass::kMarkerA : FaceClass::kMarkerB;
      const double x = k == 0 ? along : -along;
      if (mk.on_top)
        body.faces.push_back(
            rect_face(bp, {x, 0, h}, {0.5 * s, 0, 0}, {0, 0.5 * across, 0}, {0, 0, 1}, cls));
      if (mk.on_sides)
        for (double side : {1.0, -1.0})
          body.faces.push_back(rect_face(bp, {x, side * hw, 0.5 * (z0 + h)}, {0.5 * s, 0, 0},
                                         {0, 0, 0.5 * (h - z0)}, {0, side, 0}, cls));
    }
  }
  out.push_back(std::move(body));
  if (mk.kind == MarkerKind::kCube) {
    const double s = mk.size_m;
    Solid a = block(bp, hl, -0.5 * s, 0, hl + s, 0.5 * s, s);
    block_faces(bp, hl, -0.5 * s, 0, hl + s, 0.5 * s, s, FaceClass::kMarkerA, a);
    out.push_back(std::move(a));
    Solid b = block(bp, -hl - s, -0.5 * s, 0, -hl, 0.5 * s, s);
    block_faces(bp, -hl - s, -0.5 * s, 0, -hl, 0.5 * s, s, FaceClass::kMarkerB, b);
    out.push_back(std::move(b));
  }

  const Placer gp{snap.goal};
  const double gx = 0.5 * sc.goal.size_x_m, gy = 0.5 * sc.goal.size_y_m, gh = sc.goal.height_m;
  Solid goal = block(gp, -gx, -gy, 0, gx, gy, gh);
  block_faces(gp, -gx, -gy, 0, gx, gy, gh, FaceClass::kGoal, goal);
  out.push_back(std::move(goal));

  const double r = sc.robot_model.body_radius_m, rh = sc.robot_model.body_height_m;
  // The prism circumscribes the renderer's 32-gon, the LED disc is its 0.3 r centre disc.
  const double rc = r / std::cos(kPi / sides), led = 0.3 * r;
  for (std::size_t i = 0; i < snap.robots.size(); ++i) {
    const Placer rp{snap.robots[i].pose};
    Solid s;
    s.robot = static_cast<int>(i);
    Face disc;
    disc.normal = {0, 0, 1};
    disc.cls = FaceClass::kLed;
    disc.robot = static_cast<int>(i);
    for (int k = 0; k < sides; ++k) {
      const double a = 2 * kPi * k / sides;
      s.corners.push_back(rp.at(rc * std::cos(a), rc * std::sin(a), 0));
      s.corners.push_back(rp.at(rc * std::cos(a), rc * std::sin(a), rh));
      disc.vertices.push_back(rp.at(led * std::cos(a), led * std::sin(a), rh));
      const int b = 2 * k, nb = 2 * ((k + 1) % sides);
      s.edges.push_back({b, b + 1});
      s.edges.push_back({b, nb});
      s.edges.push_back({b + 1, nb + 1});
    }
    s.faces.push_back(std::move(disc));
    out.push_back(std::move(s));
  }
  for (Solid& s : out) {
    cv::Vec3d lo = s.corners[0], hi = s.corners[0];
    for (const cv::Vec3d& c : s.corners)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], c[k]);
        hi[k] = std::max(hi[k], c[k]);
      }
    s.centre = 0.5 * (lo + hi);
    s.radius = 0.5 * cv::norm(hi - lo);
  }
  return out;
}

}  // namespace coop::sim::projected
