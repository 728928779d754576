#include "coop/behaviors/box_math.hpp"

#include <algorithm>
#include <cmath>

namespace coop {
namespace {

// z of (b − a) × (p − a).
double cross_px2(const PixelPoint& a, const PixelPoint& b, const PixelPoint& p) {
  return (b.x_px - a.x_px) * (p.y_px - a.y_px) - (b.y_px - a.y_px) * (p.x_px - a.x_px);
}

}  // namespace

double distance_px(const PixelPoint& a, const PixelPoint& b) {
  return std::hypot(a.x_px - b.x_px, a.y_px - b.y_px);
}

BoxMeasure measure_box(const ObserverPoints& points) {
  BoxMeasure m;
  if (!points.marker_a.valid || !points.marker_b.valid || !points.goal.valid) return m;
  m.valid = true;
  m.d1_px = distance_px(points.goal, points.marker_a);
  m.d2_px = distance_px(points.goal, points.marker_b);
  m.delta_px = std::fabs(m.d1_px - m.d2_px);
  return m;
}

double push_duration_s(const BehaviorParams& params, double d1_px, double d2_px) {
  const double t = params.push_gain_s_per_px * 0.5 * (d1_px + d2_px);
  return std::min(std::max(t, params.push_min_s), params.push_max_s);
}

PixelPoint box_centroid(const ObserverPoints& points) {
  PixelPoint c;
  c.valid = points.marker_a.valid && points.marker_b.valid;
  c.x_px = 0.5 * (points.marker_a.x_px + points.marker_b.x_px);
  c.y_px = 0.5 * (points.marker_a.y_px + points.marker_b.y_px);
  return c;
}

PixelPoint find_robot_point(const ObserverPoints& points, int robot_id) {
  for (const RobotPoint& r : points.robots) {
    if (r.robot_id == robot_id) return r.point;
  }
  return PixelPoint{};
}

namespace {

/// Signed distance of `p` from the line through the markers, pixels (axis_px > 0).
double off_axis_px(const ObserverPoints& points, const PixelPoint& p, double axis_px) {
  return cross_px2(points.marker_a, points.marker_b, p) / axis_px;
}

}  // namespace

bool robot_on_wrong_side(const ObserverPoints& points, const PixelPoint& robot, double margin_px) {
  const PixelPoint& a = points.marker_a;
  const PixelPoint& b = points.marker_b;
  const double axis_px = distance_px(a, b);
  if (axis_px > 0.0) {
    const double goal_off = off_axis_px(points, points.goal, axis_px);
    const double robot_off = off_axis_px(points, robot, axis_px);
    const PixelPoint mid = box_centroid(points);
    const double along = ((robot.x_px - mid.x_px) * (b.x_px - a.x_px) +
                          (robot.y_px - mid.y_px) * (b.y_px - a.y_px)) /
                         axis_px;
    if (std::fabs(goal_off) > margin_px)
      return goal_off * robot_off > 0.0 && std::fabs(along) <= 0.5 * axis_px + margin_px;
  }
  // The box points at the goal (or the markers coincide): no side to speak of.
  return distance_px(robot, points.goal) < distance_px(box_centroid(points), points.goal);
}

bool docked_on_goal_side(const ObserverPoints& points, const PixelPoint& robot, double margin_px) {
  const double axis_px = distance_px(points.marker_a, points.marker_b);
  if (!(axis_px > 0.0)) return false;
  const double goal_off = off_axis_px(points, points.goal, axis_px);
  const double robot_off = off_axis_px(points, robot, axis_px);
  return std::fabs(goal_off) > margin_px && std::fabs(robot_off) > margin_px &&
         goal_off * robot_off > 0.0;
}

bool peer_ahead(const ObserverPoints& points, const PixelPoint& robot, const PixelPoint& peer) {
  const double axis_px = distance_px(points.marker_a, points.marker_b);
  if (!(axis_px > 0.0)) return false;
  const double robot_off = off_axis_px(points, robot, axis_px);
  const double peer_off = off_axis_px(points, peer, axis_px);
  if (robot_off * peer_off <= 0.0) return false;
  const double apart_px = distance_px(robot, peer);
  return std::fabs(robot_off) - std::fabs(peer_off) > 0.5 * apart_px &&
         apart_px < std::fabs(robot_off);
}

double along_box_fraction(const ObserverPoints& points, const PixelPoint& robot) {
  const double ax = points.marker_b.x_px - points.marker_a.x_px;
  const double ay = points.marker_b.y_px - points.marker_a.y_px;
  const double rx = robot.x_px - points.marker_a.x_px, ry = robot.y_px - points.marker_a.y_px;
  return (rx * ax + ry * ay) / (ax * ax + ay * ay);
}

double image_angle_rad(const PixelPoint& from, const PixelPoint& to) {
  return std::atan2(to.y_px - from.y_px, to.x_px - from.x_px);
}

double wrap_angle_rad(double angle_rad) {
  double a = std::fmod(angle_rad, 2.0 * kPi);
  if (a <= -kPi) a += 2.0 * kPi;
  if (a > kPi) a -= 2.0 * kPi;
  return a;
}

double ir_value_at_distance(double distance_m) {
  // K-Team user manual, white paper: centimetres → value.
  static const double kCm[] = {0, 2, 3, 3.5, 4, 4.5, 5, 6, 7, 8, 10, 12, 15, 20};
  static const double kValue[] = {1020, 1004, 980, 890, 766, 596, 493,
                                  381,  321,  257, 199, 164, 135, 112};
  const int n = static_cast<int>(sizeof(kCm) / sizeof(kCm[0]));
  const double cm = distance_m * 100.0;
  if (cm <= kCm[0]) return kValue[0];
  for (int i = 1; i < n; ++i) {
    if (cm <= kCm[i]) {
      const double f = (cm - kCm[i - 1]) / (kCm[i] - kCm[i - 1]);
      return kValue[i - 1] + f * (kValue[i] - kValue[i - 1]);
    }
  }
  return kValue[n - 1];
}

}  // namespace coop
