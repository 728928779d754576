#include "coop/sim/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace coop::sim {
namespace {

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

}  // namespace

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

double quad_wall_clearance(const Quad& q, const ArenaConfig& arena) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vec2& p : q)
    best = std::min({best, p.x, p.y, arena.width_m - p.x, arena.length_m - p.y});
  return best;
}

double circle_wall_clearance(Vec2 c, double r, const ArenaConfig& arena) {
  return std::min({c.x, c.y, arena.width_m - c.x, arena.length_m - c.y}) - r;
}

}  // namespace coop::sim
