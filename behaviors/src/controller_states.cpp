// The docking and pushing states: APPROACH, REPOSITION, READY TO PUSH, ALIGN BOX,
// COOPERATIVE PUSH, BACKOFF, JERK, STOPPED, and the steps they share.
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "states.hpp"

namespace coop {
namespace states {

void IrBaseline::save(const IrReadings& ir) {
  value_ = {{ir.value[IrReadings::kFrontLeft], ir.value[IrReadings::kFront],
             ir.value[IrReadings::kFrontRight]}};
}

bool IrBaseline::moved(const IrReadings& ir, double threshold) const {
  const int now[3] = {ir.value[IrReadings::kFrontLeft], ir.value[IrReadings::kFront],
                      ir.value[IrReadings::kFrontRight]};
  for (int i = 0; i < 3; ++i) {
    if (std::abs(now[i] - value_[i]) > threshold) return true;
  }
  return false;
}

void PushSettle::start(const StateContext& c, double now_s) {
  end_s_ = now_s;
  end_seq_ = c.senses().points.seq;
}

bool PushSettle::settled(const StateContext& c, double now_s) const {
  const Senses& s = c.senses();
  const double settle_s = c.params().settle_s;
  if (s.blind) return now_s >= end_s_ + settle_s;  // no frame to wait for
  return now_s >= end_s_ + settle_s && s.points.seq != end_seq_ &&
         s.points.stamp_s >= end_s_ + settle_s && s.box.valid;
}

bool PushSettle::gave_up(const StateContext& c, double now_s) const {
  if (c.senses().blind) return false;
  return now_s >= end_s_ + c.params().settle_s + c.params().observer_wait_s;
}

SquareUp::Result SquareUp::step(StateContext& c, double now_s) {
  const BehaviorParams& p = c.params();
  if (step_ == Step::kPulse) {
    if (now_s < deadline_s_) return Result::kMoving;
    // Pause as long as the pulse lasted, so the next decision reads the IR at rest.
    c.drive(0.0, 0.0);
    step_ = Step::kPause;
    deadline_s_ = now_s + p.reposition_pulse_s;
    return Result::kMoving;
  }
  if (step_ == Step::kPause && now_s < deadline_s_) return Result::kMoving;
  step_ = Step::kDecide;
  const int diff = c.ir_diff();
  if (c.ir_front() <= p.max_ir_threshold) {
    // Not yet close: creep on, steering gently toward the nearer (higher) diagonal.
    const double u =
        std::min(p.creep_steer_max, std::max(-p.creep_steer_max, diff / p.creep_steer_ir_span));
    c.drive(p.creep_speed_mps * (1.0 - u), p.creep_speed_mps * (1.0 + u));
    return Result::kMoving;
  }
  const bool slanted_at_end = !c.facing_flat_face();
  if (slanted_at_end && !c.grazing_box_end()) return Result::kNotAFace;
  if (c.docked()) return Result::kDocked;  // never at a slant: no diagonal on a face
  // Close: square up with turn pulses toward the higher diagonal. Near square the readings
  // differ less: shorter pulses, so the robot does not swing past the band. At the box's end
  // met at a slant the outer diagonal looks past the end and the inner one along the face:
  // turning toward the outer (lower) one squares the robot, with whole pulses.
  const bool turn_left = (diff > 0) != slanted_at_end;
  const double v = turn_left ? p.turn_speed_mps : -p.turn_speed_mps;
  const double scale = slanted_at_end
                           ? 1.0
                           : std::min(1.0, std::max(p.square_pulse_min_fraction,
                                                    std::abs(diff) / p.square_pulse_ir_span));
  c.drive(-v, v);
  step_ = Step::kPulse;
  deadline_s_ = now_s + scale * p.reposition_pulse_s;
  return Result::kMoving;
}

void Approach::enter(StateContext& c, double now_s, bool /*resuming*/) {
  deadline_s_ = now_s + c.params().approach_timeout_s;
  last_red_s_ = now_s;
}

Next Approach::tick(StateContext& c, double now_s) {
  const BehaviorParams& p = c.params();
  const RedBlob& blob = c.blob();
  if (c.ir_front_max() >= p.min_ir_threshold) {
    return go_to(BehaviorState::kReposition, "IR front >= I_min");
  }
  if (now_s >= deadline_s_) return go_to(BehaviorState::kBackoff, "approach timeout");
  if (blob.seen) {
    last_red_s_ = now_s;
    // Braitenberg: red on the left (column < 0) speeds the right wheel up, and vice versa.
    const double v = p.cruise_speed_mps;
    const double bias = p.steer_gain * v * blob.column;
    c.drive(v + bias, v - bias);
  } else if (now_s - last_red_s_ >= p.red_lost_s) {
    return go_to(BehaviorState::kSearch, "red lost");
  }
  // Red missing for less than red_lost_s: keep the last command (one bad frame is not a loss).
  return stay();
}

void Reposition::enter(StateContext& c, double now_s, bool /*resuming*/) {
  deadline_s_ = now_s + c.params().reposition_timeout_s;
  square_.reset();
}

Next Reposition::tick(StateContext& c, double now_s) {
  if (now_s >= deadline_s_) return go_to(BehaviorState::kBackoff, "reposition timeout");
  switch (square_.step(c, now_s)) {
    case SquareUp::Result::kDocked:
      return go_to(BehaviorState::kReadyToPush, "IR front > max, FL ~ FR");
    case SquareUp::Result::kNotAFace:
      if (beyond_box_end(c)) {
        c.around_to_long_face = true;
        return go_to(BehaviorState::kGoAround, "narrow obstacle at the box's end: go round");
      }
      return go_to(BehaviorState::kBackoff, "narrow obstacle, not the box");
    case SquareUp::Result::kMoving:
      break;
  }
  return stay();
}

bool Reposition::beyond_box_end(const StateContext& c) const {
  // The box's end face is narrower than the robot: no square docking there. The Observer tells
  // the end from a narrow obstacle elsewhere (the peer): our marker lies past one of the box's.
  const Senses& s = c.senses();
  if (c.params().narrow_end_go_around == 0 || !s.self.valid || !s.box.valid) return false;
  if (!(distance_px(s.points.marker_a, s.points.marker_b) > 0.0)) return false;
  const double f = along_box_fraction(s.points, s.self);
  return f < 0.0 || f > 1.0;
}

void ReadyToPush::enter(StateContext& c, double now_s, bool /*resuming*/) {
  c.backoff_streak = 0;  // docked: the robot is not stuck
  deadline_s_ = now_s + c.params().observer_wait_s;
}

Next ReadyToPush::tick(StateContext& c, double now_s) {
  const BehaviorParams& p = c.params();
  const Senses& s = c.senses();
  c.drive(0.0, 0.0);
  if (!c.docked(p.ir_hysteresis)) return go_to(BehaviorState::kReposition, "not docked");
  // Blind, the controller lets us tick only on an aligned last Δ or a WAITING peer.
  if (s.blind) {
    return go_to(BehaviorState::kCooperativePush, c.decided.delta_px <= p.d1d2_threshold_px
                                                      ? "observer lost: last delta aligned"
                                                      : "observer lost: the peer waits to push");
  }
  if (!s.box.valid) {
    // Never decide on garbage: wait for a frame with both markers and the goal.
    if (now_s < deadline_s_) return stay();
    if (p.unseen_box_trial_push != 0 && c.unseen_box_streak >= p.backoff_stuck_count) {
      // Docked again and again, and a marker stays hidden: turn the box by trial instead.
      c.unseen_box_streak = 0;
      c.align_by_trial = true;
      return go_to(BehaviorState::kAlignBox, "no Observer points again: align by trial");
    }
    ++c.unseen_box_streak;
    return go_to(BehaviorState::kBackoff, "no Observer points");
  }
  c.unseen_box_streak = 0;
  if (p.peer_ahead_backoff != 0 && docked_behind_peer(c)) {
    return go_to(BehaviorState::kBackoff, "the peer ahead, not the box");
  }
  // The thesis's wrong-side rule, once more now that the robot touches a face: one that slid
  // round the box's end onto the goal side would push the box away from the goal.
  if (s.self.valid && docked_on_goal_side(s.points, s.self, p.wrong_side_margin_px)) {
    return go_to(BehaviorState::kGoAround, "docked on the goal side");
  }
  c.decided = s.box;
  if (s.box.delta_px <= p.d1d2_threshold_px) {
    return go_to(BehaviorState::kCooperativePush, "delta <= threshold");
  }
  return go_to(BehaviorState::kAlignBox, "delta > threshold");
}

bool ReadyToPush::docked_behind_peer(const StateContext& c) const {
  const Senses& s = c.senses();
  if (!s.self.valid) return false;
  for (const RobotPoint& r : s.points.robots) {
    if (r.robot_id != c.robot_id() && r.point.valid && peer_ahead(s.points, s.self, r.point))
      return true;
  }
  return false;
}

void AlignBox::enter(StateContext& c, double now_s, bool /*resuming*/) {
  step_ = Step::kDecide;
  entered_s_ = now_s;
  by_trial_ = c.align_by_trial;
  c.align_by_trial = false;
}

Next AlignBox::tick(StateContext& c, double now_s) {
  if (c.senses().blind) {
    // Only ticked blind with a WAITING peer: it decided "aligned" on a later frame; join it.
    return go_to(BehaviorState::kReadyToPush, "observer lost: the peer waits to push");
  }
  switch (step_) {
    case Step::kDecide:
      return decide(c, now_s);
    case Step::kPush:
      if (c.lower_id_peer_active()) {
        // Both went ACTIVE in the same instant: the lower robot id keeps the turn.
        c.drive(0.0, 0.0);
        wait_for_peer(c);
        return stay();
      }
      if (now_s < push_end_s_) return stay();
      c.drive(0.0, 0.0);
      step_ = Step::kSettle;
      settle_.start(c, now_s);
      return stay();
    case Step::kSettle:
      return settle(c, now_s);
    case Step::kSquare:
      return square_up(c, now_s);
    case Step::kWait:
      c.drive(0.0, 0.0);
      c.set_status(Status::kInactive);
      if (baseline_.moved(c.senses().ir, c.params().ir_change_threshold)) {
        return go_to(BehaviorState::kReposition, "IR changed: box moved");
      }
      if (!c.any_peer(Status::kActive) && now_s >= yield_until_s_) {
        return go_to(BehaviorState::kReadyToPush, "peer not active");
      }
      return stay();
  }
  return stay();
}

Next AlignBox::decide(StateContext& c, double now_s) {
  const BehaviorParams& p = c.params();
  const BoxMeasure& box = c.senses().box;
  if (yield_pending_ && p.align_yield_docked != 0) {
    // Back at the box after yielding: now leave the peer its turn.
    yield_until_s_ = now_s + p.align_yield_s;
  }
  yield_pending_ = false;
  const bool held = c.any_peer(Status::kActive) || now_s < yield_until_s_;
  if (!held && box.valid && memory_says_wrong_end(c)) yield_until_s_ = now_s + p.align_yield_s;
  if (held || now_s < yield_until_s_) {
    wait_for_peer(c);
    return stay();
  }
  if (!box.valid && !by_trial_) {
    if (now_s >= entered_s_ + p.observer_wait_s) {
      return go_to(BehaviorState::kBackoff, "no Observer points");
    }
    return stay();
  }
  c.set_status(Status::kActive);
  saved_ = box;
  start_push(c, now_s);
  return stay();
}

Next AlignBox::settle(StateContext& c, double now_s) {
  const BehaviorParams& p = c.params();
  const BoxMeasure& box = c.senses().box;
  if (!settle_.settled(c, now_s)) {
    if (settle_.gave_up(c, now_s)) {
      return go_to(BehaviorState::kReadyToPush, "no Observer points after push");
    }
    return stay();
  }
  // Pushed by trial with no Δ to compare: READY TO PUSH decides on the points it now has.
  if (!saved_.valid) return go_to(BehaviorState::kReadyToPush, "points after a trial push");
  if (box.delta_px <= p.d1d2_threshold_px) return go_to(BehaviorState::kReadyToPush, "aligned");
  if (box.delta_px < saved_.delta_px - p.progress_min_px) {
    // Δ shrank: this end is the right one. The box turned under the robot: square up to
    // its face again (the thesis's loop re-docks before every push), keeping the turn.
    saved_ = box;
    step_ = Step::kSquare;
    square_.reset();
    square_end_s_ = now_s + p.reposition_timeout_s;
    return stay();
  }
  yield_until_s_ = now_s + p.align_yield_s;
  yield_pending_ = true;
  c.wrong_end.sign = saved_.d1_px > saved_.d2_px ? 1 : -1;
  c.wrong_end.left_turn = false;
  return go_to(BehaviorState::kBackoff, "delta did not shrink: yield");
}

Next AlignBox::square_up(StateContext& c, double now_s) {
  const SquareUp::Result result =
      now_s >= square_end_s_ ? SquareUp::Result::kNotAFace : square_.step(c, now_s);
  if (result == SquareUp::Result::kDocked) {
    start_push(c, now_s);
  } else if (result == SquareUp::Result::kNotAFace) {
    return go_to(BehaviorState::kBackoff, "lost the box face while aligning");
  }
  return stay();
}

void AlignBox::start_push(StateContext& c, double now_s) {
  ++c.pushes;
  c.drive(c.params().push_speed_mps, c.params().push_speed_mps);
  step_ = Step::kPush;
  push_end_s_ = now_s + c.params().align_push_s;
}

void AlignBox::wait_for_peer(StateContext& c) {
  c.set_status(Status::kInactive);
  baseline_.save(c.senses().ir);
  step_ = Step::kWait;
}

bool AlignBox::memory_says_wrong_end(StateContext& c) {
  WrongEndMemory& memory = c.wrong_end;
  if (c.params().remember_wrong_end == 0 || memory.sign == 0) return false;
  const BoxMeasure& box = c.senses().box;
  const int sign = box.d1_px > box.d2_px ? 1 : -1;
  if (sign != memory.sign || memory.left_turn) {
    memory.forget();  // tilted the other way, or the peer had its turn: try by trial again
    return false;
  }
  memory.left_turn = true;
  return true;
}

void CooperativePush::enter(StateContext& c, double now_s, bool /*resuming*/) {
  wait_again(c, now_s);
}

void CooperativePush::wait_again(StateContext& c, double now_s) {
  c.set_status(Status::kWaiting);
  step_ = Step::kWait;
  wait_end_s_ = now_s + c.params().peer_wait_timeout_s;
  baseline_.save(c.senses().ir);
}

Next CooperativePush::tick(StateContext& c, double now_s) {
  switch (step_) {
    case Step::kWait:
      return wait(c, now_s);
    case Step::kPush:
      // Keep publishing WAITING so a peer that is a tick late still sees us ready.
      c.set_status(Status::kWaiting);
      if (now_s < push_end_s_) return stay();
      c.drive(0.0, 0.0);
      c.set_status(Status::kInactive);
      step_ = Step::kSettle;
      settle_.start(c, now_s);
      return stay();
    case Step::kSettle:
      c.set_status(Status::kInactive);
      if (!settle_.settled(c, now_s)) {
        if (settle_.gave_up(c, now_s)) {
          return go_to(BehaviorState::kReadyToPush, "no Observer points after push");
        }
        return stay();
      }
      return push_done(c, now_s);
  }
  return stay();
}

Next CooperativePush::wait(StateContext& c, double now_s) {
  const BehaviorParams& p = c.params();
  const BoxMeasure& box = c.push_measure();
  c.drive(0.0, 0.0);
  c.set_status(Status::kWaiting);
  // Start check first: a peer that started a tick earlier moves the box a little.
  if (c.push_vote_carried() && box.valid) {
    c.decided = box;
    saved_ = box;
    ++c.pushes;
    last_push_s_ = push_duration_s(p, box.d1_px, box.d2_px);
    c.drive(p.push_speed_mps, p.push_speed_mps);
    step_ = Step::kPush;
    push_end_s_ = now_s + last_push_s_;
  } else if (baseline_.moved(c.senses().ir, p.ir_change_threshold)) {
    return go_to(BehaviorState::kBackoff, "box moved while waiting");
  } else if (now_s >= wait_end_s_) {
    return go_to(BehaviorState::kBackoff, "peer wait timeout");
  }
  return stay();
}

Next CooperativePush::push_done(StateContext& c, double now_s) {
  const BehaviorParams& p = c.params();
  const BoxMeasure& box = c.senses().box;
  c.wrong_end.forget();
  if (c.senses().blind) return blind_push_done(c, now_s);
  const bool progress = box.mean_px() < saved_.mean_px() - p.progress_min_px;
  stalled_pushes_ = progress ? 0 : stalled_pushes_ + 1;
  if (stalled_pushes_ >= p.stalled_push_limit) {
    // Pushing gets nowhere: back off to see the box again (the side test follows).
    stalled_pushes_ = 0;
    return go_to(BehaviorState::kBackoff, "pushes made no progress");
  }
  if (box.delta_px <= p.d1d2_threshold_px && progress) {
    if (backoff_after_this_push(c)) {
      return go_to(BehaviorState::kBackoff, "push done: back off to see the box");
    }
    // Still aligned and closer: wait for the peer again and push again.
    wait_again(c, now_s);
    return stay();
  }
  return go_to(BehaviorState::kReadyToPush, box.delta_px > p.d1d2_threshold_px
                                                ? "delta above threshold after push"
                                                : "no progress after push");
}

// Blind, a push cannot be judged (the eye is dark in contact, the IR reads the face whether or
// not the box slid): it counts as progress, and observer_fallback_max_s bounds how many follow.
Next CooperativePush::blind_push_done(StateContext& c, double now_s) {
  stalled_pushes_ = 0;
  if (backoff_after_this_push(c)) {
    return go_to(BehaviorState::kBackoff, "blind push done: back off to see the box");
  }
  wait_again(c, now_s);
  return stay();
}

bool CooperativePush::backoff_after_this_push(const StateContext& c) const {
  const BehaviorParams& p = c.params();
  const Senses& s = c.senses();
  if (p.backoff_after_push != 2) return p.backoff_after_push != 0;
  // Needed when the IR no longer shows the face square ahead, or the robot has slid from its end
  // of the box towards the middle (its next push would turn the box): re-dock from a distance.
  if (!c.docked(p.ir_hysteresis) || !s.self.valid || !s.points.marker_a.valid ||
      !s.points.marker_b.valid || distance_px(s.points.marker_a, s.points.marker_b) <= 0.0)
    return true;
  const double f = along_box_fraction(s.points, s.self);
  return std::min(f, 1.0 - f) > p.backoff_end_fraction;
}

void Backoff::enter(StateContext& c, double now_s, bool resuming) {
  const BehaviorParams& p = c.params();
  if (!resuming) ++c.backoff_streak;
  const double speed = std::max(p.cruise_speed_mps, 1e-6);
  c.drive(-p.cruise_speed_mps, -p.cruise_speed_mps);
  end_s_ = now_s + p.backoff_distance_m / speed;
  look_end_s_ = end_s_ + p.backoff_look_m / speed;
}

Next Backoff::tick(StateContext& c, double now_s) {
  const BehaviorParams& p = c.params();
  if (now_s < end_s_) return stay();
  if (c.backoff_streak >= p.backoff_stuck_count) {
    c.drive(0.0, 0.0);
    c.backoff_streak = 0;
    return go_to(BehaviorState::kJerk, "stuck: backoffs in a row");
  }
  if (c.blob().seen) {
    c.drive(0.0, 0.0);
    return red_seen(c);
  }
  // Backed off to see the box again and saw no red: near the box its end can lie outside the
  // lens (the markers at 60-90 degrees off the heading), so reverse on while looking, as long
  // as the rear IR shows nothing behind.
  if (now_s < look_end_s_ && clear_behind(c)) {
    c.drive(-p.cruise_speed_mps, -p.cruise_speed_mps);
    return stay();
  }
  c.drive(0.0, 0.0);
  return go_to(BehaviorState::kSearch, "backed off, no red");
}

bool Backoff::clear_behind(const StateContext& c) const {
  const IrReadings& ir = c.senses().ir;
  const int behind =
      std::max(std::max(ir.value[IrReadings::kBackLeft], ir.value[IrReadings::kBack]),
               ir.value[IrReadings::kBackRight]);
  return behind < c.params().min_ir_threshold;
}

void Jerk::enter(StateContext& c, double now_s, bool /*resuming*/) {
  pulse_ = 0;
  pulse_end_s_ = now_s + c.params().jerk_pulse_s;
  c.drive(-c.params().turn_speed_mps, c.params().turn_speed_mps);
}

Next Jerk::tick(StateContext& c, double now_s) {
  const BehaviorParams& p = c.params();
  if (now_s < pulse_end_s_) return stay();
  ++pulse_;
  if (pulse_ >= p.jerk_pulses) return go_to(BehaviorState::kBackoff, "jerk done");
  // Alternate: even pulses turn left, odd pulses turn right.
  const double v = pulse_ % 2 == 0 ? p.turn_speed_mps : -p.turn_speed_mps;
  c.drive(-v, v);
  pulse_end_s_ = now_s + p.jerk_pulse_s;
  return stay();
}

void Stopped::enter(StateContext& /*c*/, double /*now_s*/, bool /*resuming*/) {}

Next Stopped::tick(StateContext& c, double /*now_s*/) {
  c.drive(0.0, 0.0);
  if (c.senses().observer_fresh) return go_to(resume_, "observer fresh", true);
  return stay();
}

}  // namespace states
}  // namespace coop
