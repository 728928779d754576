// The finding states: SEARCH (heading by trial from Observer positions) and GO AROUND BOX
// (IR wall following around the box to the side away from the goal).
#include <algorithm>
#include <cmath>

#include "states.hpp"

namespace coop {
namespace states {
namespace {

double clamp(double x, double lo, double hi) {
  return std::min(std::max(x, lo), hi);
}

}  // namespace

Next red_seen(const StateContext& c) {
  const Senses& s = c.senses();
  if (s.self.valid && s.box.valid &&
      robot_on_wrong_side(s.points, s.self, c.params().wrong_side_margin_px)) {
    return go_to(BehaviorState::kGoAround, "red seen, wrong side");
  }
  return go_to(BehaviorState::kApproach, "red seen");
}

void Search::enter(StateContext& c, double now_s, bool /*resuming*/) {
  heading_known_ = false;
  last_turn_img_rad_ = 0.0;
  random_spin(c, now_s);
}

void Search::spin(StateContext& c, double ccw_rad, double now_s) {
  step_ = Step::kSpin;
  step_deadline_s_ = now_s + c.spin(ccw_rad);
}

void Search::random_spin(StateContext& c, double now_s) {
  // The heading is unknown: spin a random amount, then probe with a short straight leg.
  const double angle = rng_.uniform() * kPi;
  const double sign = rng_.uniform() < 0.5 ? -1.0 : 1.0;
  spin(c, sign * angle, now_s);
  leg_s_ = c.params().search_probe_s;
  last_turn_img_rad_ = 0.0;
}

void Search::start_leg(StateContext& c, double duration_s, double now_s) {
  leg_start_ = c.senses().self;
  step_ = Step::kStraight;
  step_deadline_s_ = now_s + duration_s;
  c.drive(c.params().cruise_speed_mps, c.params().cruise_speed_mps);
}

void Search::end_leg(StateContext& c, double now_s) {
  const BehaviorParams& p = c.params();
  c.drive(0.0, 0.0);
  const PixelPoint end = c.senses().self;
  heading_known_ =
      leg_start_.valid && end.valid && distance_px(end, leg_start_) >= p.search_min_move_px;
  if (!heading_known_) {
    random_spin(c, now_s);
    return;
  }
  heading_img_rad_ = image_angle_rad(leg_start_, end);
  const PixelPoint centroid = box_centroid(c.senses().points);
  if (!centroid.valid) {
    // The Observer does not see the box: explore with long legs.
    random_spin(c, now_s);
    leg_s_ = p.search_drive_s;
    return;
  }
  const double error = wrap_angle_rad(image_angle_rad(end, centroid) - heading_img_rad_);
  // Check the last turn: a turn the right way leaves a small error; one the wrong way leaves
  // one as large as before (the image may be mirrored): correct the sign.
  if (std::fabs(last_turn_img_rad_) > p.search_heading_tolerance_rad &&
      std::fabs(error) > 0.5 * std::fabs(last_turn_img_rad_)) {
    ccw_per_image_rad_ = -ccw_per_image_rad_;
  }
  if (std::fabs(error) <= p.search_heading_tolerance_rad) {
    last_turn_img_rad_ = 0.0;
    start_leg(c, p.search_drive_s, now_s);
  } else {
    last_turn_img_rad_ = error;
    spin(c, ccw_per_image_rad_ * error, now_s);
    leg_s_ = p.search_probe_s;
  }
}

Next Search::tick(StateContext& c, double now_s) {
  const BehaviorParams& p = c.params();
  const RedBlob& blob = c.blob();
  if (blob.seen) return red_seen(c);
  if (blob.dark && c.ir_front() > p.max_ir_threshold) {
    // Pressed against something, the eye sees nothing: back off to see again.
    return go_to(BehaviorState::kBackoff, "eye blind in contact");
  }
  switch (step_) {
    case Step::kSpin:
      if (now_s >= step_deadline_s_) start_leg(c, leg_s_, now_s);
      break;
    case Step::kStraight:
      // Something (not red) in the way ends the leg early.
      if (now_s >= step_deadline_s_ || c.ir_front_max() >= p.min_ir_threshold) end_leg(c, now_s);
      break;
  }
  return stay();
}

void GoAround::enter(StateContext& c, double now_s, bool /*resuming*/) {
  c.wrong_end.forget();  // it will dock elsewhere
  to_long_face_ = c.around_to_long_face;
  c.around_to_long_face = false;
  side_ = 1;
  reversed_ = false;
  step_ = Step::kCloseIn;
  deadline_s_ = now_s + c.params().go_around_timeout_s;
  correct_since_s_ = -1.0;
  contact_s_ = now_s;
}

void GoAround::spin(StateContext& c, double ccw_rad, double now_s) {
  step_ = Step::kSpin;
  step_deadline_s_ = now_s + c.spin(ccw_rad);
}

Next GoAround::tick(StateContext& c, double now_s) {
  const BehaviorParams& p = c.params();
  if (now_s >= deadline_s_) return go_to(BehaviorState::kSearch, "go-around timeout");
  const double target = ir_value_at_distance(p.go_around_distance_m);
  switch (step_) {
    case Step::kCloseIn:
      return close_in(c, target, now_s);
    case Step::kSpin:
      if (now_s >= step_deadline_s_) {
        step_ = Step::kFollow;
        contact_s_ = now_s;
      }
      return stay();
    case Step::kTurnIn:
      if (now_s < step_deadline_s_) return stay();
      if (c.blob().seen) return go_to(BehaviorState::kApproach, "far side reached, red seen");
      return go_to(BehaviorState::kSearch, "far side reached, no red");
    case Step::kFollow:
      return follow(c, target, now_s);
  }
  return stay();
}

Next GoAround::close_in(StateContext& c, double target, double now_s) {
  // Close in on the box, steering at the red.
  const BehaviorParams& p = c.params();
  const RedBlob& blob = c.blob();
  if (c.ir_front_max() >= target) {
    spin(c, 0.5 * kPi, now_s);  // put the box on our right
    contact_s_ = now_s;
    return stay();
  }
  const double v = p.go_around_speed_fraction * p.cruise_speed_mps;
  if (blob.seen) {
    const double bias = p.steer_gain * v * blob.column;
    c.drive(v + bias, v - bias);
  } else {
    c.drive(v, v);
  }
  if (now_s - contact_s_ >= p.go_around_lost_s && !blob.seen) {
    return go_to(BehaviorState::kSearch, "go-around: box not reached");
  }
  return stay();
}

Next GoAround::follow(StateContext& c, double target, double now_s) {
  // Follow the outline with the box on one side (side_ +1: right), like wall following.
  const BehaviorParams& p = c.params();
  const Senses& s = c.senses();
  const bool right = side_ > 0;
  const double lost = ir_value_at_distance(p.go_around_lost_ratio * p.go_around_distance_m);
  const int far_front = s.ir.value[right ? IrReadings::kFrontLeft : IrReadings::kFrontRight];
  const int front = s.ir.value[IrReadings::kFront];
  const int near_front = s.ir.value[right ? IrReadings::kFrontRight : IrReadings::kFrontLeft];
  const int near = s.ir.value[right ? IrReadings::kRight : IrReadings::kLeft];
  const double v = p.go_around_speed_fraction * p.cruise_speed_mps;
  if (std::max(std::max(far_front, front), std::max(near_front, near)) >= lost) {
    contact_s_ = now_s;
  }
  if (front >= target || far_front >= target) {
    // Blocked ahead: turn away from the box side.
    drive_sided(c, -p.turn_speed_mps, p.turn_speed_mps);
  } else if (near >= lost || near_front >= lost) {
    const double u = clamp(2.0 * (std::max(near, near_front) - target) / target,
                           -p.go_around_steer_max, p.go_around_steer_max);
    drive_sided(c, v * (1.0 - u), v * (1.0 + u));  // too near → veer off, too far → veer in
  } else {
    drive_sided(c, v, p.go_around_arc_fraction * v);  // lost the side: arc round the box's end
  }
  if (now_s - contact_s_ >= p.go_around_lost_s) {
    return go_to(BehaviorState::kSearch, "go-around: lost the box");
  }
  if (s.self.valid && s.box.valid &&
      distance_px(s.self, box_centroid(s.points)) >
          p.go_around_max_range * distance_px(s.points.marker_a, s.points.marker_b)) {
    return go_to(BehaviorState::kSearch, "go-around: left the box");
  }
  bool correct =
      s.self.valid && s.box.valid && !robot_on_wrong_side(s.points, s.self, p.wrong_side_margin_px);
  if (to_long_face_ && s.self.valid && s.box.valid) {
    // Come from the box's narrow end: past an end is no place to dock, beside a long face is.
    const double f = along_box_fraction(s.points, s.self);
    const bool beside = f >= 0.0 && f <= 1.0;
    if (beside && !correct && !reversed_) {
      // Round the end onto the goal side: the short way to the far side is back round that end.
      reversed_ = true;
      side_ = -side_;
      correct_since_s_ = -1.0;
      step_ = Step::kSpin;
      step_deadline_s_ = now_s + c.spin(kPi);
      return stay();
    }
    correct = correct && beside;
  }
  if (!correct) {
    correct_since_s_ = -1.0;
  } else if (correct_since_s_ < 0.0) {
    correct_since_s_ = now_s;
  } else if (now_s - correct_since_s_ >= p.go_around_extra_s) {
    spin(c, -side_ * 0.5 * kPi, now_s);  // face the box again
    step_ = Step::kTurnIn;
  }
  return stay();
}

void GoAround::drive_sided(StateContext& c, double left_mps, double right_mps) {
  // Written for the box on the right; with it on the left the wheels swap.
  if (side_ > 0) {
    c.drive(left_mps, right_mps);
  } else {
    c.drive(right_mps, left_mps);
  }
}

}  // namespace states
}  // namespace coop
