#include "coop/trial/placement.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "coop/sim/clearance.hpp"
#include "coop/trial/rng.hpp"

namespace coop::trial {
namespace {

using sim::circle_circle_distance;
using sim::circle_quad_distance;
using sim::circle_wall_clearance;
using sim::Pose2;
using sim::Quad;
using sim::quad_quad_distance;
using sim::quad_wall_clearance;
using sim::rect_corners;
using sim::Vec2;

const char* docked_note(bool docked) {
  return docked ? "robots docked behind the box; " : "";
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
  const sim::Randomisation& rz = sc.experiment.randomise;
  const double clear = rz.min_clearance_m;
  const double r = sc.robot_model.body_radius_m;
  const bool robots_drawn = rz.robot_x || rz.robot_y || rz.robot_theta;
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
    // A robot placed by hand may stand against the box (as the loader allows), never in it.
    if (!p.docked && circle_quad_distance(c, r, box) < (robots_drawn ? clear : 1e-9))
      return name + "–box";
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
  const bool drawn = rz.box_x || rz.box_y || rz.box_theta || rz.goal_x || rz.goal_y || rz.robot_x ||
                     rz.robot_y || rz.robot_theta;
  if (!drawn) {
    // Nothing is drawn: every attempt is the same placement, so say what collides in it.
    msg << sc.source_file << ": the placement collides (" << docked_note(rz.dock_robots_behind_box)
        << "min_clearance_m " << rz.min_clearance_m << " m):";
  } else {
    msg << sc.source_file << ": no collision-free placement in " << kMaxPlacementAttempts
        << " draws (placement seed " << seed << ", derived from the trial seed; the "
        << "experiment.randomise ranges and min_clearance_m " << rz.min_clearance_m
        << " m leave no room). Conflicts:";
  }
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
