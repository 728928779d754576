#include "coop/mock/mock_robot.hpp"

#include <algorithm>
#include <cmath>

namespace coop {
namespace mock {

PixelPoint Kinematics::pixel() const {
  PixelPoint p;
  p.valid = true;
  p.x_px = origin_x_px + x_m * px_per_m;
  p.y_px = mirrored ? origin_y_px + y_m * px_per_m : origin_y_px - y_m * px_per_m;
  return p;
}

void Kinematics::advance(const WheelCommand& command, double dt_s) {
  // Exact arc integration of a unicycle: stays right for spins in place.
  const double v = 0.5 * (command.left_mps + command.right_mps);
  const double omega = (command.right_mps - command.left_mps) / wheel_base_m;
  if (std::fabs(omega) < 1e-12) {
    x_m += v * std::cos(theta_rad) * dt_s;
    y_m += v * std::sin(theta_rad) * dt_s;
  } else {
    const double theta1 = theta_rad + omega * dt_s;
    x_m += v / omega * (std::sin(theta1) - std::sin(theta_rad));
    y_m -= v / omega * (std::cos(theta1) - std::cos(theta_rad));
    theta_rad = theta1;
  }
}

MockRobot::MockRobot(int id) : id_(id) {
  wheels_impl_.owner = this;
  ir_impl_.owner = this;
  camera_impl_.owner = this;
  led_impl_.owner = this;
  observer_impl_.owner = this;
  peers_impl_.owner = this;
  ir_.value.fill(100);
}

Robot MockRobot::robot() {
  Robot r;
  r.id = id_;
  r.wheels = &wheels_impl_;
  r.ir = &ir_impl_;
  r.camera = &camera_impl_;
  r.led = &led_impl_;
  r.observer = &observer_impl_;
  r.peers = &peers_impl_;
  return r;
}

void MockRobot::set_ir(int index, int value) {
  if (index < 0 || index >= IrReadings::kCount) return;
  ir_.value[static_cast<std::size_t>(index)] =
      static_cast<std::uint16_t>(std::min(std::max(value, 0), 1023));
}

void MockRobot::set_front_ir(int front_left, int front, int front_right, int floor) {
  for (int i = 0; i < IrReadings::kCount; ++i) set_ir(i, floor);
  set_ir(IrReadings::kFrontLeft, front_left);
  set_ir(IrReadings::kFront, front);
  set_ir(IrReadings::kFrontRight, front_right);
}

void MockRobot::set_frame(const ImageRgb& frame) {
  const std::uint32_t seq = frame_.seq + 1;
  frame_ = frame;
  frame_.seq = seq;
}

void MockRobot::set_observer(const ObserverPoints& points) {
  observer_ = points;
  if (kinematic_) put_marker();
}

void MockRobot::set_peer(int robot_id, Status status, double stamp_s, int votes) {
  for (PeerStatus& p : peers_) {
    if (p.robot_id == robot_id) {
      p.status = status;
      p.stamp_s = stamp_s;
      p.votes = votes;
      return;
    }
  }
  PeerStatus p;
  p.robot_id = robot_id;
  p.status = status;
  p.stamp_s = stamp_s;
  p.votes = votes;
  peers_.push_back(p);
}

void MockRobot::enable_kinematics(const Kinematics& start) {
  kinematic_ = true;
  kinematics_ = start;
  put_marker();
}

void MockRobot::advance(double dt_s, double now_s) {
  if (!kinematic_) return;
  kinematics_.advance(wheels(), dt_s);
  ++observer_.seq;
  observer_.stamp_s = now_s;
  put_marker();
}

void MockRobot::put_marker() {
  for (RobotPoint& r : observer_.robots) {
    if (r.robot_id == id_) {
      r.point = kinematics_.pixel();
      return;
    }
  }
  RobotPoint r;
  r.robot_id = id_;
  r.point = kinematics_.pixel();
  observer_.robots.push_back(r);
}

WheelCommand MockRobot::wheels() const {
  return wheel_log_.empty() ? WheelCommand{} : wheel_log_.back();
}

Status MockRobot::last_status() const {
  return published_.empty() ? Status::kInactive : published_.back();
}

void MockRobot::WheelsImpl::set_speeds(double left_mps, double right_mps) {
  WheelCommand c;
  c.left_mps = left_mps;
  c.right_mps = right_mps;
  owner->wheel_log_.push_back(c);
}

IrReadings MockRobot::IrImpl::read() {
  return owner->ir_;
}

const ImageRgb& MockRobot::CameraImpl::latest() {
  ++owner->camera_reads_;
  return owner->frame_;
}

void MockRobot::LedImpl::set(Rgb8 colour) {
  owner->led_ = colour;
}

ObserverPoints MockRobot::ObserverImpl::latest() {
  return owner->observer_;
}

void MockRobot::PeersImpl::publish(Status own, int votes) {
  owner->published_.push_back(own);
  owner->last_votes_ = votes;
}

std::vector<PeerStatus> MockRobot::PeersImpl::peers() {
  return owner->peers_;
}

void link_peers(MockRobot& a, MockRobot& b, double now_s) {
  a.set_peer(b.id(), b.last_status(), now_s, b.last_votes());
  b.set_peer(a.id(), a.last_status(), now_s, a.last_votes());
}

ImageRgb solid_frame(int width_px, int height_px, Rgb8 colour) {
  ImageRgb f;
  f.width_px = std::max(width_px, 0);
  f.height_px = std::max(height_px, 0);
  f.rgb.resize(static_cast<std::size_t>(f.width_px) * static_cast<std::size_t>(f.height_px) * 3);
  for (std::size_t i = 0; i + 2 < f.rgb.size(); i += 3) {
    f.rgb[i] = colour.r;
    f.rgb[i + 1] = colour.g;
    f.rgb[i + 2] = colour.b;
  }
  return f;
}

void fill_rect(ImageRgb& frame, int x0, int y0, int x1, int y1, Rgb8 colour) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, frame.width_px);
  y1 = std::min(y1, frame.height_px);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const std::size_t i =
          (static_cast<std::size_t>(y) * static_cast<std::size_t>(frame.width_px) +
           static_cast<std::size_t>(x)) *
          3;
      frame.rgb[i] = colour.r;
      frame.rgb[i + 1] = colour.g;
      frame.rgb[i + 2] = colour.b;
    }
  }
}

ObserverPoints make_points(double ax_px, double ay_px, double bx_px, double by_px, double goal_x_px,
                           double goal_y_px, std::uint32_t seq, double stamp_s) {
  ObserverPoints p;
  p.marker_a = PixelPoint{ax_px, ay_px, true};
  p.marker_b = PixelPoint{bx_px, by_px, true};
  p.goal = PixelPoint{goal_x_px, goal_y_px, true};
  p.seq = seq;
  p.stamp_s = stamp_s;
  return p;
}

}  // namespace mock
}  // namespace coop
