// The Khepera IV drive, the bumps that trap it, and the box's floor friction.
#include <algorithm>
#include <cmath>

#include "world_impl.hpp"

namespace coop::sim {

using namespace detail;

namespace {

double clamp_abs(double v, double limit) {
  return std::clamp(v, -limit, limit);
}

int sign_of(double v) {
  return v > 0.0 ? 1 : (v < 0.0 ? -1 : 0);
}

}  // namespace

void World::Impl::drive_robot(RobotState& r) {
  const RobotModel& m = sc.robot_model;
  // Speed-profile mode: the wheel set-points ramp towards the command.
  const double dv = m.accel_limit_mps2 * dt;
  r.ramp_l += clamp_abs(r.cmd_l - r.ramp_l, dv);
  r.ramp_r += clamp_abs(r.cmd_r - r.ramp_r, dv);
  // Correlated multiplicative noise: the rim speed drifts around the set-point.
  const double a = std::exp(-dt / m.wheel_speed_noise_tau_s), b = std::sqrt(1.0 - a * a);
  const double sd = m.wheel_speed_noise_frac;
  r.noise_l = a * r.noise_l + b * sd * drive_rng.normal();
  r.noise_r = a * r.noise_r + b * sd * drive_rng.normal();
  r.wheel_l = r.ramp_l * (1.0 + r.noise_l);
  r.wheel_r = r.ramp_r * (1.0 + r.noise_r);

  b2Body* body = r.body;
  const b2Vec2 fwd = body->GetTransform().q.GetXAxis();
  const b2Vec2 left(-fwd.y, fwd.x);
  const b2Vec2 vel = body->GetLinearVelocity();
  const double v_fwd = b2Dot(vel, fwd), v_lat = b2Dot(vel, left);
  const double omega = body->GetAngularVelocity();
  const double mass = body->GetMass(), inertia = body->GetInertia(), B = m.wheel_base_m;

  // Motor control: a proportional part that would reach the wheel speeds in one step, plus an
  // integral part that takes up a steady load (a pushed box) so the speed does not sag under
  // it, like the Khepera's wheel PID. Bounded per wheel by the motor and by tyre grip, scaled
  // together so that a saturated drive keeps its turn/forward mix.
  const double force = mass * ((r.wheel_l + r.wheel_r) / 2 - v_fwd) / dt;
  const double torque = inertia * ((r.wheel_r - r.wheel_l) / B - omega) / dt;
  const double p_l = force / 2 - torque / B, p_r = force / 2 + torque / B;
  const double grip_n = sc.floor.robot_mu * mass * kGravity_mps2;
  const double f_max = std::min(m.max_drive_force_n, grip_n / 2);
  r.integral_l = r.ramp_l == 0.0 ? 0.0 : clamp_abs(r.integral_l + kDriveIntegralGain * p_l, f_max);
  r.integral_r = r.ramp_r == 0.0 ? 0.0 : clamp_abs(r.integral_r + kDriveIntegralGain * p_r, f_max);
  double f_l = p_l + r.integral_l, f_r = p_r + r.integral_r;
  const double biggest = std::max(std::abs(f_l), std::abs(f_r));
  if (biggest > f_max) {
    f_l *= f_max / biggest;
    f_r *= f_max / biggest;
  }
  const b2Vec2 at_l = body->GetWorldPoint(b2Vec2(0.0f, static_cast<float>(B / 2)));
  const b2Vec2 at_r = body->GetWorldPoint(b2Vec2(0.0f, static_cast<float>(-B / 2)));
  body->ApplyForce(static_cast<float>(f_l) * fwd, at_l, true);
  body->ApplyForce(static_cast<float>(f_r) * fwd, at_r, true);
  // The tyres do not slip sideways unless pushed harder than their grip.
  const double f_lat = clamp_abs(-mass * v_lat / dt, grip_n);
  body->ApplyForceToCenter(static_cast<float>(f_lat) * left, true);

  if (r.trapped) check_jerk(r, f_l, f_r);
}

// A trapped robot escapes by a jerk: a drive effort above the bump's hold force whose direction
// reverses on either wheel within kJerkWindow_s of the previous strong effort.
void World::Impl::check_jerk(RobotState& r, double f_l, double f_r) {
  if (std::abs(f_l) + std::abs(f_r) <= sc.floor.bumps[r.trap_bump].hold_force_n) return;
  const double time = steps * dt;
  const int s_l = sign_of(f_l), s_r = sign_of(f_r);
  const bool reversed =
      (s_l != 0 && s_l == -r.strong_sign_l) || (s_r != 0 && s_r == -r.strong_sign_r);
  if (reversed && time - r.strong_time_s <= kJerkWindow_s) {
    world.DestroyJoint(r.hold);
    r.hold = nullptr;
    r.trapped = false;
    r.immune_until_s[r.trap_bump] = time + kBumpImmunity_s;
    r.trap_bump = -1;
  }
  r.strong_sign_l = s_l;
  r.strong_sign_r = s_r;
  r.strong_time_s = time;
}

void World::Impl::update_bumps(RobotState& r) {
  if (r.trapped) return;
  const double time = steps * dt;
  const b2Vec2 c = r.body->GetPosition();
  for (std::size_t i = 0; i < sc.floor.bumps.size(); ++i) {
    const Bump& bump = sc.floor.bumps[i];
    const double dx = c.x - bump.centre.x, dy = c.y - bump.centre.y;
    if (dx * dx + dy * dy >= bump.radius_m * bump.radius_m || time < r.immune_until_s[i]) continue;
    b2FrictionJointDef jd;
    jd.Initialize(ground, r.body, c);
    jd.maxForce = static_cast<float>(kTrapHoldForce_n);
    jd.maxTorque = static_cast<float>(kTrapHoldTorque_nm);
    r.hold = world.CreateJoint(&jd);
    r.trapped = true;
    r.trap_bump = static_cast<int>(i);
    r.strong_sign_l = r.strong_sign_r = 0;  // only a reversal after the trap counts
    return;
  }
}

double World::Impl::floor_mu_at(const b2Vec2& p) const {
  double mu = sc.floor.box_mu;
  for (const FrictionPatch& patch : sc.floor.patches) {  // later patches win
    const Rect& a = patch.area;
    if (p.x >= a.x_min && p.x <= a.x_max && p.y >= a.y_min && p.y <= a.y_max) mu = patch.mu;
  }
  return mu;
}

void World::Impl::update_box_friction() {
  for (Anchor& a : anchors) {
    const double mu = floor_mu_at(box->GetWorldPoint(a.local));
    a.joint->SetMaxForce(static_cast<float>(mu * a.normal_n));
  }
}

}  // namespace coop::sim
