#include "coop/trial/placement.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "coop/trial/rng.hpp"

namespace coop::trial {
namespace {

using sim::Pose2;
using sim::Vec2;

// --- 2-D convex geometry: rectangles as 4-gons, robots as circles. ---

using Quad = std::array<Vec2, 4>;

Quad rect_corners(const Pose2& pose, double size_x, double size_y) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const double hx = size_x / 2, hy = size_y / 2;
  Quad q;
  const double sx[4] = {hx, -hx, -hx, hx};
  const double sy[4] = {hy, hy, -hy, -hy};
  for (int i = 0; i < 4; ++i)
    q[i] = Vec2{pose.x + c * sx[i] - s * sy[i], pose.y + s * sx[i] + c * sy[i]};
  return q;
}

double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
Vec2 sub(Vec2 a, Vec2 b) {
  return Vec2{a.x - b.x, a.y - b.y};
}

double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = sub(b, a), ap = sub(p, a);
  const double len2 = dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(dot(ap, ab) / len2, 0.0, 1.0) : 0.0;
  const Vec2 d{ap.x - t * ab.x, ap.y - t * ab.y};
  return std::sqrt(dot(d, d));
}

bool point_in_quad(Vec2 p, const Quad& q) {
  // Corners are in a consistent winding; inside if on the same side of every edge.
  int sign = 0;
  for (int i = 0; i < 4; ++i) {
    const Vec2 a = q[i], b = q[(i + 1) % 4];
    const double cross = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
    const int s = cross > 0 ? 1 : (cross < 0 ? -1 : 0);
    if (s == 0) continue;
    if (sign == 0)
      sign = s;
    else if (s != sign)
      return false;
  }
  return true;
}

// Signed-ish distance: 0 when overlapping, else the gap between the two shapes.
double quad_quad_distance(const Quad& a, const Quad& b) {
  for (const Vec2& p : a)
    if (point_in_quad(p, b)) return 0.0;
  for (const Vec2& p : b)
    if (point_in_quad(p, a)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      best = std::min(best, point_segment_distance(a[i], b[j], b[(j + 1) % 4]));
      best = std::min(best, point_segment_distance(b[i], a[j], a[(j + 1) % 4]));
    }
  // Edges can cross with no corner inside (a thin box across another): check crossings.
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const Vec2 p = a[i], r = sub(a[(i + 1) % 4], p), q = b[j], s = sub(b[(j + 1) % 4], q);
      const double den = r.x * s.y - r.y * s.x;
      if (den == 0) continue;
      const Vec2 qp = sub(q, p);
      const double t = (qp.x * s.y - qp.y * s.x) / den, u = (qp.x * r.y - qp.y * r.x) / den;
      if (t >= 0 && t <= 1 && u >= 0 && u <= 1) return 0.0;
    }
  return best;
}

double circle_quad_distance(Vec2 c, double radius, const Quad& q) {
  if (point_in_quad(c, q)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i)
    best = std::min(best, point_segment_distance(c, q[i], q[(i + 1) % 4]));
  return std::max(0.0, best - radius);
}

double circle_circle_distance(Vec2 a, double ra, Vec2 b, double rb) {
  const Vec2 d = sub(a, b);
  return std::max(0.0, std::sqrt(dot(d, d)) - ra - rb);
}

// Distance from a shape's extreme extent to the arena walls (negative = outside).
double quad_wall_clearance(const Quad& q, const sim::ArenaConfig& arena) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vec2& p : q)
    best = std::min({best, p.x, p.y, arena.width_m - p.x, arena.length_m - p.y});
  return best;
}

double circle_wall_clearance(Vec2 c, double r, const sim::ArenaConfig& arena) {
  return std::min({c.x, c.y, arena.width_m - c.x, arena.length_m - c.y}) - r;
}

double draw(Rng& rng, const std::optional<sim::Range>& range, double fixed) {
  return range ? rng.uniform(range->min, range->max) : fixed;
}

}  // namespace

Vec2 away_from_goal_normal(const Pose2& box, const Pose2& goal) {
  Vec2 n{-std::sin(box.theta), std::cos(box.theta)};
  const double side = n.x * (goal.x - box.x) + n.y * (goal.y - box.y);
  if (side > 0) n = Vec2{-n.x, -n.y};
  return n;
}

std::vector<Pose2> docked_robot_poses(const sim::Scenario& scenario, const Pose2& box,
                                      const Pose2& goal, int robot_count) {
  const Vec2 n = away_from_goal_normal(box, goal);
  const Vec2 u{std::cos(box.theta), std::sin(box.theta)};
  const double off = scenario.box.width_m / 2 + scenario.robot_model.body_radius_m + kDockGapM;
  const double heading = std::atan2(-n.y, -n.x);  // facing the box
  std::vector<Pose2> poses;
  for (int k = 0; k < robot_count; ++k) {
    // Two robots: one at each end (-f, +f); one robot: the centre.
    const double f =
        robot_count == 1 ? 0.0 : kDockEndFraction * (2.0 * k / (robot_count - 1) - 1.0);
    const double along = f * scenario.box.length_m;
    poses.push_back(
        Pose2{box.x + n.x * off + u.x * along, box.y + n.y * off + u.y * along, heading});
  }
  return poses;
}

std::string placement_conflict(const sim::Scenario& sc, const Placement& p) {
  const double clear = sc.experiment.randomise.min_clearance_m;
  const double r = sc.robot_model.body_radius_m;
  const Quad box = rect_corners(p.box, sc.box.length_m, sc.box.width_m);
  const Quad goal = rect_corners(p.goal, sc.goal.size_x_m, sc.goal.size_y_m);
  if (quad_wall_clearance(box, sc.arena) < clear) return "box–wall";
  if (quad_wall_clearance(goal, sc.arena) < 0.0) return "goal–wall";
  if (quad_quad_distance(box, goal) < clear) return "box–goal";
  for (std::size_t i = 0; i < p.robots.size(); ++i) {
    const Vec2 c{p.robots[i].x, p.robots[i].y};
    const std::string name = "robot " + std::to_string(sc.robots.at(i).id);
    // Docked robots touch the box by design; any other gap must keep the clearance.
    const double robot_clear = p.docked ? 0.0 : clear;
    if (circle_wall_clearance(c, r, sc.arena) < robot_clear) return name + "–wall";
    if (circle_quad_distance(c, r, goal) < robot_clear) return name + "–goal";
    if (!p.docked && circle_quad_distance(c, r, box) < clear) return name + "–box";
    if (p.docked && circle_quad_distance(c, r, box) < kDockGapM / 2) return name + "–box";
    for (std::size_t j = 0; j < i; ++j)
      if (circle_circle_distance(c, r, Vec2{p.robots[j].x, p.robots[j].y}, r) < robot_clear)
        return name + "–robot " + std::to_string(sc.robots.at(j).id);
  }
  return {};
}

Placement draw_placement(const sim::Scenario& sc, std::uint64_t seed) {
  const sim::Randomisation& rz = sc.experiment.randomise;
  Rng rng(seed);
  std::map<std::string, int> conflicts;
  const int n_robots = static_cast<int>(sc.robots.size());
  for (int attempt = 1; attempt <= kMaxPlacementAttempts; ++attempt) {
    Placement p;
    p.attempts = attempt;
    // Fixed draw order (box, goal, robots) so a seed always gives the same placement.
    p.box = Pose2{draw(rng, rz.box_x, sc.box.pose.x), draw(rng, rz.box_y, sc.box.pose.y),
                  draw(rng, rz.box_theta, sc.box.pose.theta)};
    p.goal = Pose2{draw(rng, rz.goal_x, sc.goal.pose.x), draw(rng, rz.goal_y, sc.goal.pose.y),
                   sc.goal.pose.theta};
    p.docked = rz.dock_robots_behind_box;
    if (p.docked) {
      p.robots = docked_robot_poses(sc, p.box, p.goal, n_robots);
    } else {
      for (const sim::RobotConfig& rc : sc.robots)
        p.robots.push_back(Pose2{draw(rng, rz.robot_x, rc.pose.x), draw(rng, rz.robot_y, rc.pose.y),
                                 draw(rng, rz.robot_theta, rc.pose.theta)});
    }
    const std::string conflict = placement_conflict(sc, p);
    if (conflict.empty()) return p;
    ++conflicts[conflict];
  }
  std::ostringstream msg;
  msg << sc.source_file << ": no collision-free placement in " << kMaxPlacementAttempts
      << " draws (seed " << seed << "; experiment.randomise ranges and min_clearance_m "
      << rz.min_clearance_m << " m leave no room). Conflicts:";
  for (const auto& [what, count] : conflicts) msg << ' ' << what << " ×" << count;
  throw PlacementError(msg.str());
}

sim::FloorConfig draw_floor(const sim::Scenario& sc, const Placement& p, std::uint64_t seed) {
  const sim::FloorRandomisation& fr = sc.experiment.randomise.floor;
  const double w = sc.arena.width_m, l = sc.arena.length_m;
  Rng rng(seed);
  sim::FloorConfig floor = sc.floor;
  for (int i = 0; i < fr.patches; ++i) {
    const double sx = rng.uniform(fr.patch_size_m.min, fr.patch_size_m.max);
    const double sy = rng.uniform(fr.patch_size_m.min, fr.patch_size_m.max);
    const double x = rng.uniform(0.0, w), y = rng.uniform(0.0, l);
    const double mu = rng.uniform(fr.patch_mu.min, fr.patch_mu.max);
    floor.patches.push_back(
        sim::FrictionPatch{sim::Rect{x - sx / 2, y - sy / 2, x + sx / 2, y + sy / 2}, mu});
  }
  const double keep_clear = sc.robot_model.body_radius_m + fr.bump_radius_m;
  for (int i = 0; i < fr.bumps; ++i) {
    sim::Bump bump;
    bump.radius_m = fr.bump_radius_m;
    bump.hold_force_n = rng.uniform(fr.bump_hold_force_n.min, fr.bump_hold_force_n.max);
    // Redraw the position (bounded) while it lies under a robot's start pose.
    for (int attempt = 0; attempt < 100; ++attempt) {
      bump.centre = Vec2{rng.uniform(0.0, w), rng.uniform(0.0, l)};
      const bool under_robot = std::any_of(p.robots.begin(), p.robots.end(), [&](const Pose2& r) {
        return std::hypot(r.x - bump.centre.x, r.y - bump.centre.y) < keep_clear;
      });
      if (!under_robot) break;
    }
    floor.bumps.push_back(bump);
  }
  return floor;
}

sim::Scenario apply_placement(const sim::Scenario& scenario, const Placement& p) {
  sim::Scenario out = scenario;
  out.box.pose = p.box;
  out.goal.pose = p.goal;
  for (std::size_t i = 0; i < out.robots.size() && i < p.robots.size(); ++i)
    out.robots[i].pose = p.robots[i];
  return out;
}

}  // namespace coop::trial
