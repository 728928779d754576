// The finding states: SEARCH (heading by trial from Observer positions) and GO AROUND BOX
// (IR wall following around the box to the side away from the goal).
#include <algorithm>
#include <cmath>

#include "coop/behaviors/controller.hpp"

namespace coop {
namespace {

double clamp(double x, double lo, double hi) {
  return std::min(std::max(x, lo), hi);
}

}  // namespace

void Controller::search_random_spin(double now_s) {
  // The heading is unknown: spin a random amount, then probe with a short straight leg.
  const double angle = rng_.uniform() * kPi;
  const double sign = rng_.uniform() < 0.5 ? -1.0 : 1.0;
  spin(sign * angle, now_s);
  leg_s_ = params_.search_probe_s;
  last_turn_img_rad_ = 0.0;
}

void Controller::search_start_leg(double duration_s, double now_s) {
  leg_start_ = self_;
  phase_ = Phase::kStraight;
  phase_deadline_s_ = now_s + duration_s;
  drive(params_.cruise_speed_mps, params_.cruise_speed_mps);
}

void Controller::search_end_leg(double now_s) {
  drive(0.0, 0.0);
  const PixelPoint end = self_;
  heading_known_ =
      leg_start_.valid && end.valid && distance_px(end, leg_start_) >= params_.search_min_move_px;
  if (!heading_known_) {
    search_random_spin(now_s);
    return;
  }
  heading_img_rad_ = image_angle_rad(leg_start_, end);
  const PixelPoint centroid = box_centroid(points_);
  if (!centroid.valid) {
    // The Observer does not see the box: explore with long legs.
    search_random_spin(now_s);
    leg_s_ = params_.search_drive_s;
    return;
  }
  const double error = wrap_angle_rad(image_angle_rad(end, centroid) - heading_img_rad_);
  // Check the last turn: a turn the right way leaves a small error; one the wrong way leaves
  // one as large as before (the image may be mirrored): correct the sign.
  if (std::fabs(last_turn_img_rad_) > params_.search_heading_tolerance_rad &&
      std::fabs(error) > 0.5 * std::fabs(last_turn_img_rad_)) {
    ccw_per_image_rad_ = -ccw_per_image_rad_;
  }
  if (std::fabs(error) <= params_.search_heading_tolerance_rad) {
    last_turn_img_rad_ = 0.0;
    search_start_leg(params_.search_drive_s, now_s);
  } else {
    last_turn_img_rad_ = error;
    spin(ccw_per_image_rad_ * error, now_s);
    leg_s_ = params_.search_probe_s;
  }
}

bool Controller::box_found_decide(double now_s) {
  if (self_.valid && box_.valid &&
      robot_on_wrong_side(points_, self_, params_.wrong_side_margin_px)) {
    enter(BehaviorState::kGoAround, "red seen, wrong side", now_s);
    return true;
  }
  enter(BehaviorState::kApproach, "red seen", now_s);
  return false;
}

void Controller::tick_search(double now_s) {
  if (blob_.seen) {
    box_found_decide(now_s);
    return;
  }
  if (blob_.dark && ir_front() > params_.max_ir_threshold) {
    // Pressed against something, the eye sees nothing: back off to see again.
    enter(BehaviorState::kBackoff, "eye blind in contact", now_s);
    return;
  }
  switch (phase_) {
    case Phase::kSpin:
      if (now_s >= phase_deadline_s_) search_start_leg(leg_s_, now_s);
      return;
    case Phase::kStraight:
      // Something (not red) in the way ends the leg early.
      if (now_s >= phase_deadline_s_ || ir_front_max() >= params_.min_ir_threshold) {
        search_end_leg(now_s);
      }
      return;
    default:
      search_random_spin(now_s);
      return;
  }
}

void Controller::tick_go_around(double now_s) {
  if (now_s >= state_deadline_s_) {
    enter(BehaviorState::kSearch, "go-around timeout", now_s);
    return;
  }
  const double target = ir_value_at_distance(params_.go_around_distance_m);
  const double lost = ir_value_at_distance(2.5 * params_.go_around_distance_m);
  const int left_front = ir_.value[IrReadings::kFrontLeft];
  const int front = ir_.value[IrReadings::kFront];
  const int right_front = ir_.value[IrReadings::kFrontRight];
  const int right = ir_.value[IrReadings::kRight];
  const double v = 0.5 * params_.cruise_speed_mps;

  switch (phase_) {
    case Phase::kMain:  // close in on the box, steering at the red
      if (ir_front_max() >= target) {
        spin(0.5 * kPi, now_s);  // put the box on our right
        ga_contact_s_ = now_s;
        return;
      }
      if (blob_.seen) {
        const double bias = params_.steer_gain * v * blob_.column;
        drive(v + bias, v - bias);
      } else {
        drive(v, v);
      }
      if (now_s - ga_contact_s_ >= params_.go_around_lost_s && !blob_.seen) {
        enter(BehaviorState::kSearch, "go-around: box not reached", now_s);
      }
      return;
    case Phase::kSpin:
      if (now_s >= phase_deadline_s_) {
        phase_ = Phase::kStraight;
        ga_contact_s_ = now_s;
      }
      return;
    case Phase::kTurnIn:
      if (now_s < phase_deadline_s_) return;
      if (blob_.seen) {
        enter(BehaviorState::kApproach, "far side reached, red seen", now_s);
      } else {
        enter(BehaviorState::kSearch, "far side reached, no red", now_s);
      }
      return;
    default:
      break;
  }

  // Follow the outline with the box on the right, like wall following.
  if (std::max(std::max(left_front, front), std::max(right_front, right)) >= lost) {
    ga_contact_s_ = now_s;
  }
  if (front >= target || left_front >= target) {
    drive(-params_.turn_speed_mps, params_.turn_speed_mps);  // blocked ahead: turn left
  } else if (right >= lost || right_front >= lost) {
    const double u = clamp(2.0 * (std::max(right, right_front) - target) / target, -0.8, 0.8);
    drive(v * (1.0 - u), v * (1.0 + u));  // too near → veer left, too far → veer right
  } else {
    drive(v, 0.25 * v);  // lost the side: arc right around the box's end
  }
  if (now_s - ga_contact_s_ >= params_.go_around_lost_s) {
    enter(BehaviorState::kSearch, "go-around: lost the box", now_s);
    return;
  }
  if (self_.valid && box_.valid &&
      distance_px(self_, box_centroid(points_)) >
          params_.go_around_max_range * distance_px(points_.marker_a, points_.marker_b)) {
    enter(BehaviorState::kSearch, "go-around: left the box", now_s);
    return;
  }

  const bool correct = self_.valid && box_.valid &&
                       !robot_on_wrong_side(points_, self_, params_.wrong_side_margin_px);
  if (!correct) {
    ga_correct_since_s_ = -1.0;
  } else if (ga_correct_since_s_ < 0.0) {
    ga_correct_since_s_ = now_s;
  } else if (now_s - ga_correct_since_s_ >= params_.go_around_extra_s) {
    spin(-0.5 * kPi, now_s);  // face the box again
    phase_ = Phase::kTurnIn;
  }
}

}  // namespace coop
