#include "coop/behaviors/params.hpp"

#include <cmath>
#include <sstream>

#include "coop/platform/units.hpp"

namespace coop {
namespace {

#define COOP_REAL(key, lo, hi, doc) \
  { #key, lo, hi, false, &BehaviorParams::key, nullptr, doc }
#define COOP_INT(key, lo, hi, doc) \
  { #key, lo, hi, true, nullptr, &BehaviorParams::key, doc }

const BehaviorParamInfo kTable[] = {
    COOP_REAL(d1d2_threshold_px, 1.0, 500.0, "Δτ, pixels"),
    COOP_REAL(push_gain_s_per_px, 0.0, 1.0, "k of the push duration, s/px"),
    COOP_REAL(push_min_s, 0.1, 60.0, "T_min, s"),
    COOP_REAL(push_max_s, 0.1, 60.0, "T_max, s"),
    COOP_REAL(align_push_s, 0.1, 60.0, "ALIGN BOX push time, s"),
    COOP_REAL(min_ir_threshold, 0.0, 1023.0, "I_min, IR units"),
    COOP_REAL(max_ir_threshold, 0.0, 1023.0, "push-contact IR, IR units"),
    COOP_REAL(ir_diff_threshold, 0.0, 1023.0, "δ, IR units"),
    COOP_REAL(ir_change_threshold, 0.0, 1023.0, "box-moved IR change, IR units"),
    COOP_REAL(peer_wait_timeout_s, 0.0, 600.0, "peer wait timeout, s"),
    COOP_REAL(reposition_timeout_s, 0.0, 600.0, "reposition timeout, s"),
    COOP_REAL(approach_timeout_s, 0.0, 600.0, "approach timeout, s"),
    COOP_REAL(backoff_distance_m, 0.0, 1.0, "backoff distance, m"),
    COOP_REAL(backoff_look_m, 0.0, 1.0, "backoff: farther reverse while no red is seen, m"),
    COOP_REAL(cruise_speed_mps, 0.0, kKh4MaxSpeedMps, "cruise speed, m/s"),
    COOP_REAL(push_speed_mps, 0.0, kKh4MaxSpeedMps, "push speed, m/s"),
    COOP_REAL(creep_speed_mps, 0.0, kKh4MaxSpeedMps, "creep speed, m/s"),
    COOP_REAL(turn_speed_mps, 0.0, kKh4MaxSpeedMps, "turn wheel speed, m/s"),
    COOP_REAL(steer_gain, 0.0, 2.0, "approach steering bias, fraction of cruise"),
    COOP_REAL(jerk_pulse_s, 0.01, 10.0, "jerk pulse, s"),
    COOP_INT(jerk_pulses, 1, 100, "pulses per jerk"),
    COOP_REAL(search_probe_s, 0.1, 60.0, "search heading probe, s"),
    COOP_REAL(search_drive_s, 0.1, 60.0, "search forward leg, s"),
    COOP_REAL(go_around_distance_m, 0.0, 1.0, "go-around clearance, m"),
    COOP_REAL(observer_max_age_s, 0.0, 60.0, "Observer staleness limit, s"),
    COOP_REAL(red_min_fraction, 0.0, 1.0, "eye red fraction, 0–1"),
    COOP_REAL(wheel_base_m, 0.01, 1.0, "axle length for timed spins, m"),
    COOP_REAL(red_hue_tolerance_rad, 0.0, 3.1416, "eye red hue tolerance, rad"),
    COOP_REAL(red_min_saturation, 0.0, 1.0, "eye red saturation, 0–1"),
    COOP_REAL(red_min_value, 0.0, 1.0, "eye red value, 0–1"),
    COOP_REAL(eye_centre_band, 0.0, 1.0, "eye centre band, fraction of half-width"),
    COOP_REAL(dark_max_value, 0.0, 1.0, "eye blind below this mean value, 0–1"),
    COOP_REAL(red_lost_s, 0.0, 60.0, "red lost for this long → SEARCH, s"),
    COOP_REAL(search_heading_tolerance_rad, 0.0, 3.1416, "search bearing tolerance, rad"),
    COOP_REAL(search_min_move_px, 0.0, 500.0, "search heading probe minimum move, px"),
    COOP_REAL(wrong_side_margin_px, 0.0, 500.0, "wrong-side axis margin, px"),
    COOP_REAL(ir_hysteresis, 0.0, 1023.0, "docked hysteresis, IR units"),
    COOP_REAL(ir_edge_level, 0.0, 1023.0, "diagonal IR past the box end, IR units"),
    COOP_REAL(ir_edge_max_diagonal, 0.0, 1023.0,
              "other diagonal when docked at the box end, IR units"),
    COOP_REAL(ir_face_min_diagonal, 0.0, 1023.0, "a diagonal at least this when docked, IR units"),
    COOP_REAL(reposition_pulse_s, 0.01, 10.0, "reposition squaring pulse, s"),
    COOP_REAL(creep_steer_ir_span, 1.0, 5000.0,
              "reposition creep: FL − FR that steers fully, IR units"),
    COOP_REAL(creep_steer_max, 0.0, 1.0,
              "reposition creep: largest steering, fraction of creep speed"),
    COOP_REAL(square_pulse_ir_span, 1.0, 5000.0,
              "reposition: FL − FR difference for a whole squaring pulse, IR units"),
    COOP_REAL(square_pulse_min_fraction, 0.01, 1.0,
              "reposition: shortest squaring pulse, fraction of the pulse"),
    COOP_REAL(settle_s, 0.0, 60.0, "settle after a push, s"),
    COOP_REAL(observer_wait_s, 0.0, 600.0, "wait for valid Observer points, s"),
    COOP_REAL(align_yield_s, 0.0, 600.0, "align yield hold-off, s"),
    COOP_REAL(progress_min_px, 0.0, 500.0, "progress threshold, px"),
    COOP_INT(backoff_stuck_count, 1, 100, "backoffs in a row before a jerk"),
    COOP_INT(stalled_push_limit, 1, 100, "pushes without progress before a backoff"),
    COOP_INT(backoff_after_push, 0, 2,
             "1: back off and re-dock after every push; 2: only when not docked at an end"),
    COOP_REAL(backoff_end_fraction, 0.0, 0.5,
              "backoff_after_push 2: the end zone, of the marker separation"),
    COOP_INT(remember_wrong_end, 0, 1, "1: remember a wrong-end ALIGN push"),
    COOP_INT(narrow_end_go_around, 0, 1, "1: at the box's narrow end, go round to a long face"),
    COOP_INT(align_yield_docked, 0, 1, "1: an ALIGN yield runs from the re-dock"),
    COOP_INT(unseen_box_trial_push, 0, 1,
             "1: no Observer points on several dockings in a row: one ALIGN push by trial"),
    COOP_INT(peer_ahead_backoff, 0, 1, "1: docked with the peer between us and the box: back off"),
    COOP_INT(observer_fallback, 0, 1,
             "Observer lost: 0 stop and wait; 1 carry on with the eye, the IR and the last delta"),
    COOP_REAL(observer_fallback_max_s, 0.0, 86400.0,
              "observer_fallback 1: carry on without the Observer at most this long, s"),
    COOP_REAL(go_around_max_range, 0.1, 100.0, "go-around range from the box, marker separations"),
    COOP_REAL(go_around_timeout_s, 0.0, 600.0, "go-around timeout, s"),
    COOP_REAL(go_around_extra_s, 0.0, 60.0, "go-around extra follow time, s"),
    COOP_REAL(go_around_lost_s, 0.0, 600.0, "go-around lost-box timeout, s"),
    COOP_REAL(go_around_lost_ratio, 1.0, 10.0,
              "go-around: box out of IR range beyond this many clearances"),
    COOP_REAL(go_around_speed_fraction, 0.01, 1.0, "go-around speed, fraction of cruise"),
    COOP_REAL(go_around_steer_max, 0.0, 1.0, "go-around largest steering, fraction of its speed"),
    COOP_REAL(go_around_arc_fraction, 0.0, 1.0,
              "go-around side lost: right wheel, fraction of its speed"),
    COOP_REAL(peer_max_age_s, 0.05, 600.0, "a peer flag older than this counts as INACTIVE, s"),
    COOP_INT(push_vote_k, 0, 20,
             "push when this many robots (self included) are WAITING; 0: all peers WAITING"),
};

#undef COOP_REAL
#undef COOP_INT

}  // namespace

const BehaviorParamInfo* behavior_param_table(std::size_t* count) {
  *count = sizeof(kTable) / sizeof(kTable[0]);
  return kTable;
}

const BehaviorParamInfo* find_behavior_param(const std::string& key) {
  for (const auto& info : kTable) {
    if (key == info.key) return &info;
  }
  return nullptr;
}

std::string set_behavior_param(BehaviorParams& params, const std::string& key, double value) {
  const BehaviorParamInfo* info = find_behavior_param(key);
  if (!info) return "unknown behaviour parameter '" + key + "'";
  std::ostringstream why;
  if (!std::isfinite(value) || value < info->min_value || value > info->max_value) {
    why << key << " = " << value << " is out of range [" << info->min_value << ", "
        << info->max_value << "]";
    return why.str();
  }
  if (info->is_integer) {
    if (value != std::floor(value)) return key + " must be a whole number";
    params.*(info->int_field) = static_cast<int>(value);
  } else {
    params.*(info->real_field) = value;
  }
  return std::string();
}

std::string check_behavior_params(const BehaviorParams& params) {
  if (params.push_min_s > params.push_max_s) return "push_min_s must not exceed push_max_s";
  if (params.min_ir_threshold > params.max_ir_threshold) {
    return "min_ir_threshold must not exceed max_ir_threshold";
  }
  return std::string();
}

}  // namespace coop
