// The controller's frame: sensing, transitions, time accounting, status publishing.
// The states' own steps are in controller_states.cpp and controller_navigation.cpp.
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "coop/behaviors/controller.hpp"

namespace coop {

const char* to_string(BehaviorState state) {
  switch (state) {
    case BehaviorState::kSearch:
      return "SEARCH";
    case BehaviorState::kApproach:
      return "APPROACH OBJECT";
    case BehaviorState::kReposition:
      return "REPOSITION";
    case BehaviorState::kReadyToPush:
      return "READY TO PUSH";
    case BehaviorState::kAlignBox:
      return "ALIGN BOX";
    case BehaviorState::kCooperativePush:
      return "COOPERATIVE PUSH";
    case BehaviorState::kBackoff:
      return "BACKOFF";
    case BehaviorState::kGoAround:
      return "GO AROUND BOX";
    case BehaviorState::kJerk:
      return "JERK";
    case BehaviorState::kStopped:
      return "STOPPED";
  }
  return "?";
}

const char* to_string(Status status) {
  switch (status) {
    case Status::kInactive:
      return "INACTIVE";
    case Status::kWaiting:
      return "WAITING";
    case Status::kActive:
      return "ACTIVE";
  }
  return "?";
}

Controller::Controller(const BehaviorParams& params, int robot_id, std::uint64_t seed,
                       BehaviorState initial)
    : params_(params),
      blob_config_(RedBlobConfig::from_params(params)),
      robot_id_(robot_id),
      rng_(seed),
      state_(initial),
      resume_state_(initial),
      time_in_state_s_(kBehaviorStateCount, 0.0) {}

BehaviorState Controller::state() const {
  return state_;
}
Status Controller::status() const {
  return status_;
}
const std::vector<Transition>& Controller::transitions() const {
  return transitions_;
}
const std::vector<double>& Controller::time_in_state_s() const {
  return time_in_state_s_;
}

void Controller::tick(double now_s, Robot& robot) {
  if (ticked_) {
    time_in_state_s_[static_cast<int>(state_)] += std::max(0.0, now_s - last_tick_s_);
  } else {
    // The first tick runs the initial state's entry, so it starts with its deadlines set.
    ticked_ = true;
    const BehaviorState initial = state_;
    sense(now_s, robot);
    enter(initial, "start", now_s);
    transitions_.clear();
  }
  last_tick_s_ = now_s;
  sense(now_s, robot);

  if (!observer_fresh_ && state_ != BehaviorState::kStopped) {
    resume_state_ = state_;
    enter(BehaviorState::kStopped, "observer stale", now_s);
  } else {
    switch (state_) {
      case BehaviorState::kSearch:
        tick_search(now_s);
        break;
      case BehaviorState::kApproach:
        tick_approach(now_s);
        break;
      case BehaviorState::kReposition:
        tick_reposition(now_s);
        break;
      case BehaviorState::kReadyToPush:
        tick_ready(now_s);
        break;
      case BehaviorState::kAlignBox:
        tick_align(now_s);
        break;
      case BehaviorState::kCooperativePush:
        tick_cooperative(now_s);
        break;
      case BehaviorState::kBackoff:
        tick_backoff(now_s);
        break;
      case BehaviorState::kGoAround:
        tick_go_around(now_s);
        break;
      case BehaviorState::kJerk:
        tick_jerk(now_s);
        break;
      case BehaviorState::kStopped:
        tick_stopped(now_s);
        break;
    }
  }

  if (robot.wheels) robot.wheels->set_speeds(cmd_left_mps_, cmd_right_mps_);
  if (robot.peers) robot.peers->publish(status_);
}

void Controller::sense(double now_s, Robot& robot) {
  if (robot.observer) {
    points_ = robot.observer->latest();
  } else {
    points_ = ObserverPoints{};
  }
  observer_fresh_ = points_.seq != 0 && now_s - points_.stamp_s <= params_.observer_max_age_s;
  box_ = measure_box(points_);
  if (box_.valid) measure_ = box_;
  self_ = find_robot_point(points_, robot_id_);

  if (robot.ir) ir_ = robot.ir->read();

  if (robot.camera) {
    const ImageRgb& frame = robot.camera->latest();
    // One scan per new frame: the control rate may exceed the eye's frame rate.
    if (frame.seq != blob_seq_ || frame.seq == 0) {
      blob_ = detect_red_blob(frame, blob_config_);
      blob_seq_ = frame.seq;
    }
  } else {
    blob_ = RedBlob{};
    blob_.dark = true;
  }

  peers_.clear();
  if (robot.peers) {
    for (const PeerStatus& p : robot.peers->peers()) {
      if (p.robot_id != robot_id_) peers_.push_back(p);
    }
  }
  expire_stale_peers(now_s);
}

void Controller::expire_stale_peers(double now_s) {
  for (PeerStatus& p : peers_) {
    const auto known = std::find(stale_peers_.begin(), stale_peers_.end(), p.robot_id);
    if (now_s - p.stamp_s <= params_.peer_max_age_s) {
      if (known != stale_peers_.end()) stale_peers_.erase(known);
      continue;
    }
    p.status = Status::kInactive;
    if (known == stale_peers_.end()) {
      stale_peers_.push_back(p.robot_id);
      ++peer_flags_expired_;
    }
  }
}

void Controller::drive(double left_mps, double right_mps) {
  cmd_left_mps_ = left_mps;
  cmd_right_mps_ = right_mps;
}

void Controller::spin(double ccw_rad, double now_s) {
  const double omega = 2.0 * params_.turn_speed_mps / params_.wheel_base_m;  // rad/s in place
  const double duration = omega > 0.0 ? std::fabs(ccw_rad) / omega : 0.0;
  const double v = ccw_rad >= 0.0 ? params_.turn_speed_mps : -params_.turn_speed_mps;
  drive(-v, v);
  phase_ = Phase::kSpin;
  phase_deadline_s_ = now_s + duration;
}

void Controller::enter(BehaviorState next, const char* stimulus, double now_s, bool resuming) {
  transitions_.push_back(Transition{now_s, state_, next, stimulus});
  state_ = next;
  entered_s_ = now_s;
  phase_ = Phase::kMain;
  square_phase_ = Phase::kMain;
  drive(0.0, 0.0);
  switch (next) {
    case BehaviorState::kSearch:
      status_ = Status::kInactive;
      heading_known_ = false;
      last_turn_img_rad_ = 0.0;
      search_random_spin(now_s);
      break;
    case BehaviorState::kApproach:
      status_ = Status::kInactive;
      state_deadline_s_ = now_s + params_.approach_timeout_s;
      last_red_s_ = now_s;
      break;
    case BehaviorState::kReposition:
      status_ = Status::kInactive;
      state_deadline_s_ = now_s + params_.reposition_timeout_s;
      break;
    case BehaviorState::kReadyToPush:
      status_ = Status::kInactive;
      backoff_streak_ = 0;  // docked: the robot is not stuck
      state_deadline_s_ = now_s + params_.observer_wait_s;
      break;
    case BehaviorState::kAlignBox:
      status_ = Status::kInactive;
      break;
    case BehaviorState::kCooperativePush:
      status_ = Status::kWaiting;
      phase_ = Phase::kWait;
      state_deadline_s_ = now_s + params_.peer_wait_timeout_s;
      save_ir_baseline();
      break;
    case BehaviorState::kBackoff: {
      status_ = Status::kInactive;
      if (!resuming) ++backoff_streak_;
      const double speed = std::max(params_.cruise_speed_mps, 1e-6);
      drive(-params_.cruise_speed_mps, -params_.cruise_speed_mps);
      phase_deadline_s_ = now_s + params_.backoff_distance_m / speed;
      break;
    }
    case BehaviorState::kGoAround:
      status_ = Status::kInactive;
      forget_wrong_end();  // it will dock elsewhere
      state_deadline_s_ = now_s + params_.go_around_timeout_s;
      ga_correct_since_s_ = -1.0;
      ga_contact_s_ = now_s;
      break;
    case BehaviorState::kJerk:
      status_ = Status::kInactive;
      jerk_index_ = 0;
      phase_ = Phase::kPulse;
      phase_deadline_s_ = now_s + params_.jerk_pulse_s;
      drive(-params_.turn_speed_mps, params_.turn_speed_mps);
      break;
    case BehaviorState::kStopped:
      status_ = Status::kInactive;
      break;
  }
}

int Controller::ir_front() const {
  return ir_.value[IrReadings::kFront];
}

int Controller::ir_front_max() const {
  return std::max<int>(ir_.value[IrReadings::kFront], std::max(ir_.value[IrReadings::kFrontLeft],
                                                               ir_.value[IrReadings::kFrontRight]));
}

int Controller::ir_diff() const {
  return static_cast<int>(ir_.value[IrReadings::kFrontLeft]) -
         static_cast<int>(ir_.value[IrReadings::kFrontRight]);
}

bool Controller::facing_flat_face() const {
  return std::max(ir_.value[IrReadings::kFrontLeft], ir_.value[IrReadings::kFrontRight]) >=
         params_.ir_face_min_diagonal;
}

bool Controller::grazing_box_end() const {
  const int left = ir_.value[IrReadings::kFrontLeft];
  const int right = ir_.value[IrReadings::kFrontRight];
  return std::max(left, right) >= params_.ir_edge_level &&
         std::min(left, right) < params_.ir_edge_level;
}

bool Controller::docked(double slack) const {
  if (ir_front() <= params_.max_ir_threshold - slack) return false;
  if (!facing_flat_face()) return false;
  if (std::abs(ir_diff()) <= params_.ir_diff_threshold + slack) return true;
  // A diagonal that sees only the floor looks past the box's end: square-up by the diagonals
  // is impossible there, and the front sensor says we are at the box.
  // A high other diagonal means the robot is turned toward it: not square, keep squaring.
  const int left = ir_.value[IrReadings::kFrontLeft];
  const int right = ir_.value[IrReadings::kFrontRight];
  return std::min(left, right) < params_.ir_edge_level &&
         std::max(left, right) <= params_.ir_edge_max_diagonal + slack;
}

void Controller::save_ir_baseline() {
  ir_baseline_ = {{ir_.value[IrReadings::kFrontLeft], ir_.value[IrReadings::kFront],
                   ir_.value[IrReadings::kFrontRight]}};
}

bool Controller::box_moved() const {
  const int now[3] = {ir_.value[IrReadings::kFrontLeft], ir_.value[IrReadings::kFront],
                      ir_.value[IrReadings::kFrontRight]};
  for (int i = 0; i < 3; ++i) {
    if (std::abs(now[i] - ir_baseline_[i]) > params_.ir_change_threshold) return true;
  }
  return false;
}

bool Controller::any_peer(Status status) const {
  for (const PeerStatus& p : peers_) {
    if (p.status == status) return true;
  }
  return false;
}

bool Controller::all_peers(Status status) const {
  for (const PeerStatus& p : peers_) {
    if (p.status != status) return false;
  }
  return true;
}

bool Controller::lower_id_peer_active() const {
  for (const PeerStatus& p : peers_) {
    if (p.status == Status::kActive && p.robot_id < robot_id_) return true;
  }
  return false;
}

bool Controller::settled(double now_s) const {
  return now_s >= push_end_s_ + params_.settle_s && points_.seq != push_end_seq_ &&
         points_.stamp_s >= push_end_s_ + params_.settle_s && box_.valid;
}

void Controller::tick_stopped(double now_s) {
  drive(0.0, 0.0);
  if (observer_fresh_) enter(resume_state_, "observer fresh", now_s, true);
}

}  // namespace coop
