// The World: one fixed step, the snapshot and the state hash.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "world_impl.hpp"

namespace coop::sim {

using namespace detail;

namespace {

constexpr int kVelocityIterations = 8;
constexpr int kPositionIterations = 3;
/// The box "touches" the goal when their surfaces are closer than this (solver slop included).
constexpr double kTouchTolerance_m = 0.002;

double wrap_angle(double a) {
  return std::remainder(a, 2.0 * 3.141592653589793);
}

/// FNV-1a over raw bytes.
class Hasher {
 public:
  template <typename T>
  void add(const T& value) {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    for (unsigned char b : bytes) h_ = (h_ ^ b) * 0x100000001B3ull;
  }
  void add_body(const b2Body* body) {
    add(body->GetPosition().x);
    add(body->GetPosition().y);
    add(body->GetAngle());
    add(body->GetLinearVelocity().x);
    add(body->GetLinearVelocity().y);
    add(body->GetAngularVelocity());
  }
  void add_rng(const Rng& rng) {
    for (std::uint64_t w : rng.words()) add(w);
    add(rng.has_spare());
    add(rng.spare());
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xCBF29CE484222325ull;
};

// Streams of the world's seed (coop::stream_seed): wheel noise, IR noise.
constexpr std::uint64_t kDriveStream = 1;
constexpr std::uint64_t kIrStream = 2;

}  // namespace

World::Impl::Impl(const Scenario& s, std::uint64_t seed)
    : sc(s), drive_rng(stream_seed(seed, kDriveStream)), ir_rng(stream_seed(seed, kIrStream)) {
  // The loader validates ranges; a scenario built in code gets the same guard here.
  auto require_positive = [](double v, const char* key) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("World: ") + key + " must be positive, got " +
                                  std::to_string(v));
    }
  };
  require_positive(sc.timing.physics_hz, "timing.physics_hz");
  require_positive(sc.box.mass_kg, "box.mass_kg");
  require_positive(sc.box.length_m, "box.length_m");
  require_positive(sc.box.width_m, "box.width_m");
  require_positive(sc.robot_model.mass_kg, "robot_model.mass_kg");
  require_positive(sc.robot_model.body_radius_m, "robot_model.body_radius_m");
  require_positive(sc.robot_model.wheel_base_m, "robot_model.wheel_base_m");
  dt = 1.0 / sc.timing.physics_hz;
  world.SetAllowSleeping(false);
  b2BodyDef def;
  ground = world.CreateBody(&def);
  build_walls();
  build_box();
  build_goal();
  build_robots();
  init_ir_rays();
  for (RobotState& r : robots) update_bumps(r);
}

bool World::Impl::box_touches_goal() const {
  b2DistanceInput in;
  in.proxyB.Set(&goal_shape, 0);
  in.transformA = box->GetTransform();
  in.transformB = goal_xf;
  in.useRadii = true;
  for (const b2Fixture* f = box->GetFixtureList(); f; f = f->GetNext()) {
    in.proxyA.Set(f->GetShape(), 0);
    b2SimplexCache cache;
    cache.count = 0;
    b2DistanceOutput out;
    b2Distance(&out, &cache, &in);
    if (out.distance <= kTouchTolerance_m) return true;
  }
  return false;
}

World::World(const Scenario& scenario, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(scenario, seed)) {}

World::~World() = default;

void World::step() {
  Impl& w = *impl_;
  w.update_box_friction();
  for (RobotState& r : w.robots) w.drive_robot(r);
  w.world.Step(static_cast<float>(w.dt), kVelocityIterations, kPositionIterations);
  ++w.steps;
  for (RobotState& r : w.robots) w.update_bumps(r);
}

double World::time_s() const {
  return impl_->steps * impl_->dt;
}
double World::step_s() const {
  return impl_->dt;
}
const Scenario& World::scenario() const {
  return impl_->sc;
}
int World::robot_count() const {
  return static_cast<int>(impl_->robots.size());
}

namespace {
RobotState& robot_at(std::vector<RobotState>& robots, int i) {
  if (i < 0 || i >= static_cast<int>(robots.size())) {
    throw std::out_of_range("World: no robot index " + std::to_string(i));
  }
  return robots[static_cast<std::size_t>(i)];
}
}  // namespace

void World::set_wheel_speeds(int robot, double left_mps, double right_mps) {
  RobotState& r = robot_at(impl_->robots, robot);
  // NaN commands stop the robot rather than poisoning the solver.
  r.cmd_l = std::isfinite(left_mps) ? std::clamp(left_mps, -kKh4MaxSpeedMps, kKh4MaxSpeedMps) : 0.0;
  r.cmd_r =
      std::isfinite(right_mps) ? std::clamp(right_mps, -kKh4MaxSpeedMps, kKh4MaxSpeedMps) : 0.0;
}

void World::set_top_led(int robot, Rgb8 colour) {
  robot_at(impl_->robots, robot).led = colour;
}

IrReadings World::read_ir(int robot) {
  return impl_->read_ir(robot_at(impl_->robots, robot));
}

WorldSnapshot World::snapshot() const {
  const Impl& w = *impl_;
  WorldSnapshot s;
  s.time_s = time_s();
  s.step = w.steps;
  const b2Body* box = w.box;
  s.box.pose = Pose2{box->GetPosition().x, box->GetPosition().y, wrap_angle(box->GetAngle())};
  s.box.velocity = Vec2{box->GetLinearVelocity().x, box->GetLinearVelocity().y};
  s.box.omega_radps = box->GetAngularVelocity();
  s.goal = w.sc.goal.pose;
  s.box_touches_goal = w.box_touches_goal();
  for (const RobotState& r : w.robots) {
    const b2Body* b = r.body;
    RobotSnapshot rs;
    rs.id = r.id;
    rs.pose = Pose2{b->GetPosition().x, b->GetPosition().y, wrap_angle(b->GetAngle())};
    rs.velocity = Vec2{b->GetLinearVelocity().x, b->GetLinearVelocity().y};
    rs.omega_radps = b->GetAngularVelocity();
    rs.left_mps = r.wheel_l;
    rs.right_mps = r.wheel_r;
    rs.top_led = r.led;
    rs.trapped = r.trapped;
    for (const b2ContactEdge* e = b->GetContactList(); e; e = e->next) {
      if (e->other == box && e->contact->IsTouching()) rs.touching_box = true;
    }
    s.robots.push_back(rs);
  }
  return s;
}

std::uint64_t World::state_hash() const {
  const Impl& w = *impl_;
  Hasher h;
  h.add(w.steps);
  h.add_body(w.box);
  for (const RobotState& r : w.robots) {
    h.add_body(r.body);
    for (double v :
         {r.cmd_l, r.cmd_r, r.ramp_l, r.ramp_r, r.noise_l, r.noise_r, r.integral_l, r.integral_r}) {
      h.add(v);
    }
    h.add(r.trapped);
    h.add(r.trap_bump);
    h.add(r.strong_sign_l);
    h.add(r.strong_sign_r);
    h.add(r.strong_time_s);
    for (double t : r.immune_until_s) h.add(t);
  }
  h.add_rng(w.drive_rng);
  h.add_rng(w.ir_rng);
  return h.value();
}

}  // namespace coop::sim
