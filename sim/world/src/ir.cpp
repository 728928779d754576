// The IR ring: ray casts over each sensor's narrow cone, and the manual's response curve.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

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

/// Sensor directions, CCW from the robot's heading (K-Team's manual; docs/physics.md, "IR ring").
constexpr std::array<double, IrReadings::kCount> kIrAngles_rad = {
    2.356194490192345,   1.5707963267948966,  0.7853981633974483, 0.0,
    -0.7853981633974483, -1.5707963267948966, -2.356194490192345, 3.141592653589793};

/// Every fixture whose bounding box meets a query box, except the querying robot's and sensors.
class Gather : public b2QueryCallback {
 public:
  Gather(const b2Body* self, std::vector<b2Fixture*>& out) : self_(self), out_(out) {}
  bool ReportFixture(b2Fixture* fixture) override {
    if (fixture->GetBody() != self_ && !fixture->IsSensor()) out_.push_back(fixture);
    return true;
  }

 private:
  const b2Body* self_;
  std::vector<b2Fixture*>& out_;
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

void World::Impl::init_ir_rays() {
  const RobotModel& m = sc.robot_model;
  for (int k = 0; k < IrReadings::kCount; ++k) {
    const double axis = kIrAngles_rad[k];
    ir_origins[k].Set(static_cast<float>(m.ir_ring_radius_m * std::cos(axis)),
                      static_cast<float>(m.ir_ring_radius_m * std::sin(axis)));
    for (int j = 0; j < kIrRaysPerSensor; ++j) {
      const double spread = kIrRaysPerSensor == 1 ? 0.0 : 2.0 * j / (kIrRaysPerSensor - 1) - 1.0;
      const double a = axis + spread * m.ir_cone_half_angle_rad;
      ir_dirs[k][j].Set(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)));
    }
  }
}

// Nearest of a sensor's rays against one fixture: polygons by their true outline (a sensor
// pressed into the outline, within Box2D's slop, reads distance 0), discs as they are.
double World::Impl::ray_distance(b2Fixture* f, const b2Vec2& origin,
                                 const b2Vec2 (&ends)[kIrRaysPerSensor]) const {
  const std::uintptr_t tag = f->GetUserData().pointer;
  const b2Shape* shape = tag ? &outlines[tag - 1] : f->GetShape();
  const b2Transform& xf = f->GetBody()->GetTransform();
  if (tag && shape->TestPoint(xf, origin)) return 0.0;
  double nearest = kIrMaxRange_m;
  for (int j = 0; j < kIrRaysPerSensor; ++j) {
    b2RayCastInput in;
    in.p1 = origin;
    in.p2 = ends[j];
    in.maxFraction = 1.0f;
    b2RayCastOutput hit;
    if (shape->RayCast(&hit, in, xf, 0)) nearest = std::min(nearest, hit.fraction * kIrMaxRange_m);
  }
  return nearest;
}

// One tree query per robot gathers what is in range; each sensor's rays are then cast against
// those fixtures directly (cheaper than a tree traversal per ray).
IrReadings World::Impl::read_ir(const RobotState& r) {
  const RobotModel& m = sc.robot_model;
  IrReadings out;
  out.stamp_s = steps * dt;
  const b2Transform& xf = r.body->GetTransform();
  const float reach = static_cast<float>(m.ir_ring_radius_m + kIrMaxRange_m);
  b2AABB around;
  around.lowerBound = xf.p - b2Vec2(reach, reach);
  around.upperBound = xf.p + b2Vec2(reach, reach);
  ir_candidates.clear();
  Gather gather(r.body, ir_candidates);
  world.QueryAABB(&gather, around);

  const float range = static_cast<float>(kIrMaxRange_m);
  for (int k = 0; k < IrReadings::kCount; ++k) {
    double nearest = kIrMaxRange_m;
    if (!ir_candidates.empty()) {
      const b2Vec2 origin = b2Mul(xf, ir_origins[k]);
      b2Vec2 ends[kIrRaysPerSensor];
      b2AABB cone;
      cone.lowerBound = cone.upperBound = origin;
      for (int j = 0; j < kIrRaysPerSensor; ++j) {
        ends[j] = origin + range * b2Mul(xf.q, ir_dirs[k][j]);
        cone.lowerBound = b2Min(cone.lowerBound, ends[j]);
        cone.upperBound = b2Max(cone.upperBound, ends[j]);
      }
      for (b2Fixture* f : ir_candidates) {
        if (!b2TestOverlap(cone, f->GetAABB(0))) continue;
        nearest = std::min(nearest, ray_distance(f, origin, ends));
      }
    }
    const double value = ir_value_at_distance(nearest) + m.ir_noise_sd * ir_rng.normal();
    out.value[k] = static_cast<std::uint16_t>(std::lround(std::clamp(value, 0.0, 1023.0)));
  }
  return out;
}

}  // namespace coop::sim
