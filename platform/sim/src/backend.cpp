#include "coop/platform_sim/backend.hpp"

#include <algorithm>
#include <stdexcept>

#include "coop/platform/units.hpp"

namespace coop::platform_sim {

void SimWheels::set_speeds(double left_mps, double right_mps) {
  // The real robot gets integers: quantise exactly as the Khepera backend does.
  left_units_ = kh4_units_from_mps(left_mps);
  right_units_ = kh4_units_from_mps(right_mps);
  world_.set_wheel_speeds(robot_, mps_from_kh4_units(left_units_),
                          mps_from_kh4_units(right_units_));
}

IrReadings SimIrRing::read() {
  IrReadings r = world_.read_ir(robot_);
  r.stamp_s = world_.time_s();
  return r;
}

void SimTopLed::set(Rgb8 colour) {
  world_.set_top_led(robot_, colour);
}

SimCamera::SimCamera(sim::World& world, int robot_index, double rate_hz, EyeRenderFn render)
    : world_(world), robot_(robot_index), render_(std::move(render)) {
  if (!(rate_hz > 0.0)) throw std::invalid_argument("SimCamera: eye rate must be positive");
  period_s_ = 1.0 / rate_hz;
}

void SimCamera::take_due_frame() {
  const double now = world_.time_s();
  // A small tolerance keeps frames aligned with ticks despite rounding of the step sum.
  if (taken_ != 0 && now + 1e-9 < next_due_s_) return;
  due_ = world_.snapshot();
  due_drawn_ = false;
  ++taken_;
  // Next frame due one period after this one's due time (steady rate, no drift).
  while (next_due_s_ <= now + 1e-9) next_due_s_ += period_s_;
}

const ImageRgb& SimCamera::latest() {
  take_due_frame();
  if (!due_drawn_) {
    if (render_) render_(due_, robot_, frame_);
    frame_.stamp_s = due_.time_s;
    frame_.seq = taken_;
    due_drawn_ = true;
    ++drawn_;
  }
  return frame_;
}

void StatusBoard::publish(int robot_id, Status status, int votes, double now_s) {
  auto it = std::lower_bound(entries_.begin(), entries_.end(), robot_id,
                             [](const PeerStatus& p, int id) { return p.robot_id < id; });
  if (it == entries_.end() || it->robot_id != robot_id) {
    it = entries_.insert(it, PeerStatus{});
    it->robot_id = robot_id;
  }
  it->status = status;
  it->votes = votes;
  it->stamp_s = now_s;
}

std::vector<PeerStatus> StatusBoard::peers_of(int robot_id) const {
  std::vector<PeerStatus> out;
  out.reserve(entries_.size());
  for (const PeerStatus& p : entries_)
    if (p.robot_id != robot_id) out.push_back(p);
  return out;
}

void SimPeerLink::publish(Status own, int votes) {
  board_.publish(id_, own, votes, world_.time_s());
}

std::vector<PeerStatus> SimPeerLink::peers() {
  return board_.peers_of(id_);
}

SimRobot::SimRobot(sim::World& world, int robot_index, EyeRenderFn eye, ObserverFeed* observer,
                   PeerLink* peers)
    : wheels_(world, robot_index),
      ir_(world, robot_index),
      camera_(world, robot_index, world.scenario().eye.rate_hz, std::move(eye)),
      led_(world, robot_index) {
  robot_.id = world.scenario().robots.at(static_cast<std::size_t>(robot_index)).id;
  robot_.wheels = &wheels_;
  robot_.ir = &ir_;
  robot_.camera = &camera_;
  robot_.led = &led_;
  robot_.observer = observer;
  robot_.peers = peers;
}

}  // namespace coop::platform_sim
