// The IR ring: ray casts over each sensor's narrow cone, and the manual's response curve.
#include <algorithm>
#include <array>
#include <cmath>

#include "world_impl.hpp"

namespace coop::sim {

using namespace detail;

namespace {

/// K-Team Khepera IV manual, white paper: distance (m) → value.
constexpr std::array<std::array<double, 2>, 14> kIrTable = {{{0.000, 1020},
                                                             {0.020, 1004},
                                                             {0.030, 980},
                                                             {0.035, 890},
                                                             {0.040, 766},
                                                             {0.045, 596},
                                                             {0.050, 493},
                                                             {0.060, 381},
                                                             {0.070, 321},
                                                             {0.080, 257},
                                                             {0.100, 199},
                                                             {0.120, 164},
                                                             {0.150, 135},
                                                             {0.200, 112}}};
/// Floor reflection with nothing in range: the offset b of a fit b + c/d² to the table's tail
/// (10–20 cm), which the table approaches.
constexpr double kIrBaseline = 83.0;

/// Sensor directions, CCW from the robot's heading (SPEC section 3).
constexpr std::array<double, IrReadings::kCount> kIrAngles_rad = {
    2.356194490192345,   1.5707963267948966,  0.7853981633974483, 0.0,
    -0.7853981633974483, -1.5707963267948966, -2.356194490192345, 3.141592653589793};

/// Nearest hit along a ray, ignoring the robot that casts it and sensor fixtures.
class NearestHit : public b2RayCastCallback {
 public:
  explicit NearestHit(const b2Body* self) : self_(self) {}
  float ReportFixture(b2Fixture* fixture, const b2Vec2&, const b2Vec2& normal,
                      float fraction) override {
    if (fixture->GetBody() == self_ || fixture->IsSensor()) return -1.0f;
    hit = true;
    this->fraction = fraction;
    this->normal = normal;
    polygon = fixture->GetType() == b2Shape::e_polygon;
    return fraction;  // clip the ray: later reports are nearer
  }
  bool hit = false;
  float fraction = 1.0f;
  b2Vec2 normal{0.0f, 0.0f};
  bool polygon = false;

 private:
  const b2Body* self_;
};

}  // namespace

double ir_value_at_distance(double distance_m) {
  if (distance_m <= kIrTable.front()[0]) return kIrTable.front()[1];
  for (std::size_t i = 1; i < kIrTable.size(); ++i) {
    if (distance_m <= kIrTable[i][0]) {
      const auto& a = kIrTable[i - 1];
      const auto& b = kIrTable[i];
      return a[1] + (b[1] - a[1]) * (distance_m - a[0]) / (b[0] - a[0]);
    }
  }
  // Past the table, fade linearly to the floor baseline at the end of the range.
  const auto& last = kIrTable.back();
  if (distance_m >= kIrMaxRange_m) return kIrBaseline;
  return last[1] + (kIrBaseline - last[1]) * (distance_m - last[0]) / (kIrMaxRange_m - last[0]);
}

IrReadings World::Impl::read_ir(const RobotState& r) {
  const RobotModel& m = sc.robot_model;
  IrReadings out;
  out.stamp_s = steps * dt;
  const b2Vec2 centre = r.body->GetPosition();
  const double heading = r.body->GetAngle();
  for (int k = 0; k < IrReadings::kCount; ++k) {
    const double axis = heading + kIrAngles_rad[k];
    const b2Vec2 origin(centre.x + static_cast<float>(m.ir_ring_radius_m * std::cos(axis)),
                        centre.y + static_cast<float>(m.ir_ring_radius_m * std::sin(axis)));
    double nearest = kIrMaxRange_m;
    for (int j = 0; j < kIrRaysPerSensor; ++j) {
      const double spread = kIrRaysPerSensor == 1 ? 0.0 : 2.0 * j / (kIrRaysPerSensor - 1) - 1.0;
      const double a = axis + spread * m.ir_cone_half_angle_rad;
      const b2Vec2 dir(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)));
      NearestHit hit(r.body);
      world.RayCast(&hit, origin, origin + static_cast<float>(kIrMaxRange_m) * dir);
      if (!hit.hit) continue;
      double d = hit.fraction * kIrMaxRange_m;
      // Box2D casts rays against a polygon's core; its surface is one skin further out.
      if (hit.polygon) d -= kSkin_m / std::max(std::abs(b2Dot(dir, hit.normal)), 0.25f);
      nearest = std::min(nearest, std::max(d, 0.0));
    }
    const double value = ir_value_at_distance(nearest) + m.ir_noise_sd * ir_rng.normal();
    out.value[k] = static_cast<std::uint16_t>(std::lround(std::clamp(value, 0.0, 1023.0)));
  }
  return out;
}

}  // namespace coop::sim
