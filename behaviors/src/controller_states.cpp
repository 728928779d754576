// The docking and pushing states: APPROACH, REPOSITION, READY TO PUSH, ALIGN BOX,
// COOPERATIVE PUSH, BACKOFF, JERK.
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "coop/behaviors/controller.hpp"

namespace coop {

void Controller::tick_approach(double now_s) {
  if (ir_front_max() >= params_.min_ir_threshold) {
    enter(BehaviorState::kReposition, "IR front >= I_min", now_s);
    return;
  }
  if (now_s >= state_deadline_s_) {
    enter(BehaviorState::kBackoff, "approach timeout", now_s);
    return;
  }
  if (blob_.seen) {
    last_red_s_ = now_s;
    // Braitenberg: red on the left (column < 0) speeds the right wheel up, and vice versa.
    const double v = params_.cruise_speed_mps;
    const double bias = params_.steer_gain * v * blob_.column;
    drive(v + bias, v - bias);
  } else if (now_s - last_red_s_ >= params_.red_lost_s) {
    enter(BehaviorState::kSearch, "red lost", now_s);
  }
  // Red missing for less than red_lost_s: keep the last command (one bad frame is not a loss).
}

void Controller::tick_reposition(double now_s) {
  if (now_s >= state_deadline_s_) {
    enter(BehaviorState::kBackoff, "reposition timeout", now_s);
    return;
  }
  switch (square_up(now_s)) {
    case Squaring::kDocked:
      enter(BehaviorState::kReadyToPush, "IR front > max, FL ~ FR", now_s);
      return;
    case Squaring::kNotAFace:
      enter(BehaviorState::kBackoff, "narrow obstacle, not the box", now_s);
      return;
    case Squaring::kMoving:
      return;
  }
}

Controller::Squaring Controller::square_up(double now_s) {
  if (square_phase_ == Phase::kPulse) {
    if (now_s < square_deadline_s_) return Squaring::kMoving;
    // Pause as long as the pulse lasted, so the next decision reads the IR at rest.
    drive(0.0, 0.0);
    square_phase_ = Phase::kWait;
    square_deadline_s_ = now_s + params_.reposition_pulse_s;
    return Squaring::kMoving;
  }
  if (square_phase_ == Phase::kWait && now_s < square_deadline_s_) return Squaring::kMoving;
  square_phase_ = Phase::kMain;
  const int diff = ir_diff();
  if (ir_front() <= params_.max_ir_threshold) {
    // Not yet close: creep on, steering gently toward the nearer (higher) diagonal.
    const double u = std::min(0.5, std::max(-0.5, diff / 1000.0));
    drive(params_.creep_speed_mps * (1.0 - u), params_.creep_speed_mps * (1.0 + u));
    return Squaring::kMoving;
  }
  const bool slanted_at_end = !facing_flat_face();
  if (slanted_at_end && !grazing_box_end()) return Squaring::kNotAFace;
  if (docked()) return Squaring::kDocked;  // never at a slant: no diagonal on a face
  // Close: square up with turn pulses toward the higher diagonal. Near square the readings
  // differ less: shorter pulses, so the robot does not swing past the band. At the box's end
  // met at a slant the outer diagonal looks past the end and the inner one along the face:
  // turning toward the outer (lower) one squares the robot, with whole pulses.
  const bool turn_left = (diff > 0) != slanted_at_end;
  const double v = turn_left ? params_.turn_speed_mps : -params_.turn_speed_mps;
  const double scale = slanted_at_end ? 1.0 : std::min(1.0, std::max(0.3, std::abs(diff) / 500.0));
  drive(-v, v);
  square_phase_ = Phase::kPulse;
  square_deadline_s_ = now_s + scale * params_.reposition_pulse_s;
  return Squaring::kMoving;
}

void Controller::tick_ready(double now_s) {
  drive(0.0, 0.0);
  if (!docked(params_.ir_hysteresis)) {
    enter(BehaviorState::kReposition, "not docked", now_s);
    return;
  }
  if (!box_.valid) {
    // Never decide on garbage: wait for a frame with both markers and the goal.
    if (now_s >= state_deadline_s_) enter(BehaviorState::kBackoff, "no Observer points", now_s);
    return;
  }
  // The thesis's wrong-side rule, once more now that the robot touches a face: one that slid
  // round the box's end onto the goal side would push the box away from the goal.
  if (self_.valid && docked_on_goal_side(points_, self_, params_.wrong_side_margin_px)) {
    enter(BehaviorState::kGoAround, "docked on the goal side", now_s);
    return;
  }
  if (box_.delta_px <= params_.d1d2_threshold_px) {
    enter(BehaviorState::kCooperativePush, "delta <= threshold", now_s);
  } else {
    enter(BehaviorState::kAlignBox, "delta > threshold", now_s);
  }
}

void Controller::tick_align(double now_s) {
  switch (phase_) {
    case Phase::kMain: {  // decide whose turn it is
      const bool held = any_peer(Status::kActive) || now_s < yield_until_s_;
      if (!held && box_.valid && memory_says_wrong_end())
        yield_until_s_ = now_s + params_.align_yield_s;
      if (held || now_s < yield_until_s_) {
        status_ = Status::kInactive;
        save_ir_baseline();
        phase_ = Phase::kWait;
        return;
      }
      if (!box_.valid) {
        if (now_s >= entered_s_ + params_.observer_wait_s) {
          enter(BehaviorState::kBackoff, "no Observer points", now_s);
        }
        return;
      }
      status_ = Status::kActive;
      saved_ = box_;
      start_align_push(now_s);
      return;
    }
    case Phase::kPush:
      if (lower_id_peer_active()) {
        // Both went ACTIVE in the same instant: the lower robot id keeps the turn.
        drive(0.0, 0.0);
        status_ = Status::kInactive;
        save_ir_baseline();
        phase_ = Phase::kWait;
        return;
      }
      if (now_s < phase_deadline_s_) return;
      drive(0.0, 0.0);
      phase_ = Phase::kSettle;
      push_end_s_ = now_s;
      push_end_seq_ = points_.seq;
      return;
    case Phase::kSettle: {
      if (!settled(now_s)) {
        if (now_s >= push_end_s_ + params_.settle_s + params_.observer_wait_s) {
          status_ = Status::kInactive;
          enter(BehaviorState::kReadyToPush, "no Observer points after push", now_s);
        }
        return;
      }
      if (box_.delta_px <= params_.d1d2_threshold_px) {
        status_ = Status::kInactive;
        enter(BehaviorState::kReadyToPush, "aligned", now_s);
      } else if (box_.delta_px < saved_.delta_px - params_.progress_min_px) {
        // Δ shrank: this end is the right one. The box turned under the robot: square up to
        // its face again (the thesis's loop re-docks before every push), keeping the turn.
        saved_ = box_;
        phase_ = Phase::kSquare;
        square_phase_ = Phase::kMain;
        state_deadline_s_ = now_s + params_.reposition_timeout_s;
      } else {
        status_ = Status::kInactive;
        yield_until_s_ = now_s + params_.align_yield_s;
        wrong_end_sign_ = saved_.d1_px > saved_.d2_px ? 1 : -1;
        left_turn_for_memory_ = false;
        enter(BehaviorState::kBackoff, "delta did not shrink: yield", now_s);
      }
      return;
    }
    case Phase::kSquare:
      align_square_up(now_s);
      return;
    case Phase::kWait:
      drive(0.0, 0.0);
      status_ = Status::kInactive;
      if (box_moved()) {
        enter(BehaviorState::kReposition, "IR changed: box moved", now_s);
      } else if (!any_peer(Status::kActive) && now_s >= yield_until_s_) {
        enter(BehaviorState::kReadyToPush, "peer not active", now_s);
      }
      return;
    default:
      phase_ = Phase::kMain;
      return;
  }
}

void Controller::start_align_push(double now_s) {
  drive(params_.push_speed_mps, params_.push_speed_mps);
  phase_ = Phase::kPush;
  phase_deadline_s_ = now_s + params_.align_push_s;
}

void Controller::align_square_up(double now_s) {
  const Squaring result = now_s >= state_deadline_s_ ? Squaring::kNotAFace : square_up(now_s);
  if (result == Squaring::kDocked) {
    start_align_push(now_s);
  } else if (result == Squaring::kNotAFace) {
    status_ = Status::kInactive;
    enter(BehaviorState::kBackoff, "lost the box face while aligning", now_s);
  }
}

void Controller::tick_cooperative(double now_s) {
  switch (phase_) {
    case Phase::kWait:
      drive(0.0, 0.0);
      status_ = Status::kWaiting;
      // Start check first: a peer that started a tick earlier moves the box a little.
      if (all_peers(Status::kWaiting) && box_.valid) {
        saved_ = box_;
        last_push_s_ = push_duration_s(params_, box_.d1_px, box_.d2_px);
        drive(params_.push_speed_mps, params_.push_speed_mps);
        phase_ = Phase::kPush;
        phase_deadline_s_ = now_s + last_push_s_;
      } else if (box_moved()) {
        status_ = Status::kInactive;
        enter(BehaviorState::kBackoff, "box moved while waiting", now_s);
      } else if (now_s >= state_deadline_s_) {
        status_ = Status::kInactive;
        enter(BehaviorState::kBackoff, "peer wait timeout", now_s);
      }
      return;
    case Phase::kPush:
      // Keep publishing WAITING so a peer that is a tick late still sees us ready.
      status_ = Status::kWaiting;
      if (now_s < phase_deadline_s_) return;
      drive(0.0, 0.0);
      status_ = Status::kInactive;
      phase_ = Phase::kSettle;
      push_end_s_ = now_s;
      push_end_seq_ = points_.seq;
      return;
    case Phase::kSettle:
      status_ = Status::kInactive;
      if (!settled(now_s)) {
        if (now_s >= push_end_s_ + params_.settle_s + params_.observer_wait_s) {
          enter(BehaviorState::kReadyToPush, "no Observer points after push", now_s);
        }
        return;
      }
      cooperative_push_done(now_s);
      return;
    default:
      phase_ = Phase::kWait;
      return;
  }
}

bool Controller::memory_says_wrong_end() {
  if (params_.remember_wrong_end == 0 || wrong_end_sign_ == 0) return false;
  const int sign = box_.d1_px > box_.d2_px ? 1 : -1;
  if (sign != wrong_end_sign_ || left_turn_for_memory_) {
    forget_wrong_end();  // tilted the other way, or the peer had its turn: try by trial again
    return false;
  }
  left_turn_for_memory_ = true;
  return true;
}

void Controller::forget_wrong_end() {
  wrong_end_sign_ = 0;
  left_turn_for_memory_ = false;
}

void Controller::cooperative_push_done(double now_s) {
  forget_wrong_end();
  const bool progress = box_.mean_px() < saved_.mean_px() - params_.progress_min_px;
  stalled_pushes_ = progress ? 0 : stalled_pushes_ + 1;
  if (stalled_pushes_ >= params_.stalled_push_limit) {
    // Pushing gets nowhere: back off to see the box again (the side test follows).
    stalled_pushes_ = 0;
    enter(BehaviorState::kBackoff, "pushes made no progress", now_s);
  } else if (box_.delta_px <= params_.d1d2_threshold_px && progress) {
    if (backoff_after_this_push()) {
      enter(BehaviorState::kBackoff, "push done: back off to see the box", now_s);
      return;
    }
    // Still aligned and closer: wait for the peer again and push again.
    status_ = Status::kWaiting;
    phase_ = Phase::kWait;
    state_deadline_s_ = now_s + params_.peer_wait_timeout_s;
    save_ir_baseline();
  } else {
    enter(BehaviorState::kReadyToPush,
          box_.delta_px > params_.d1d2_threshold_px ? "delta above threshold after push"
                                                    : "no progress after push",
          now_s);
  }
}

bool Controller::backoff_after_this_push() const {
  if (params_.backoff_after_push != 2) return params_.backoff_after_push != 0;
  // Needed when the IR no longer shows the face square ahead, or the robot has slid from its end
  // of the box towards the middle (its next push would turn the box): re-dock from a distance.
  if (!docked(params_.ir_hysteresis) || !self_.valid || !points_.marker_a.valid ||
      !points_.marker_b.valid || distance_px(points_.marker_a, points_.marker_b) <= 0.0)
    return true;
  const double f = along_box_fraction(points_, self_);
  return std::min(f, 1.0 - f) > params_.backoff_end_fraction;
}

void Controller::tick_backoff(double now_s) {
  if (now_s < phase_deadline_s_) return;
  drive(0.0, 0.0);
  if (backoff_streak_ >= params_.backoff_stuck_count) {
    backoff_streak_ = 0;
    enter(BehaviorState::kJerk, "stuck: backoffs in a row", now_s);
  } else if (blob_.seen) {
    box_found_decide(now_s);
  } else {
    enter(BehaviorState::kSearch, "backed off, no red", now_s);
  }
}

void Controller::tick_jerk(double now_s) {
  if (now_s < phase_deadline_s_) return;
  ++jerk_index_;
  if (jerk_index_ >= params_.jerk_pulses) {
    enter(BehaviorState::kBackoff, "jerk done", now_s);
    return;
  }
  // Alternate: even pulses turn left, odd pulses turn right.
  const double v = jerk_index_ % 2 == 0 ? params_.turn_speed_mps : -params_.turn_speed_mps;
  drive(-v, v);
  phase_deadline_s_ = now_s + params_.jerk_pulse_s;
}

}  // namespace coop
