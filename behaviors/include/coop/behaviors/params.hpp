// Behaviour parameters, shared by scenario files and robot files under the same keys. C++14.
#pragma once

#include <cstddef>
#include <string>

namespace coop {

/// Every tunable of the thesis's state machine (SPEC section 5). SI units; pixels where the
/// quantity lives in the Observer's image; IR values on the sensor's 0–1023 scale.
struct BehaviorParams {
  double d1d2_threshold_px = 30.0;       ///< Δτ: |D1 − D2| at or below which the box counts as aligned
  double push_gain_s_per_px = 0.01;      ///< k in T = clamp(k·(D1+D2)/2, T_min, T_max)
  double push_min_s = 4.0;               ///< T_min
  double push_max_s = 6.0;               ///< T_max
  double align_push_s = 2.0;             ///< fixed push time of one ALIGN BOX attempt
  double min_ir_threshold = 250.0;       ///< I_min: front IR at which APPROACH hands over to REPOSITION
  double max_ir_threshold = 900.0;       ///< front IR at which the robot is close enough to push
  double ir_diff_threshold = 80.0;       ///< δ: |IR_FL − IR_FR| small enough to be square to the box
  double ir_change_threshold = 120.0;    ///< change of the front IR that means the box moved
  double peer_wait_timeout_s = 15.0;     ///< COOPERATIVE PUSH: wait this long for the peer
  double reposition_timeout_s = 10.0;    ///< REPOSITION gives up and backs off after this
  double approach_timeout_s = 30.0;      ///< APPROACH gives up and backs off after this
  double backoff_distance_m = 0.04;      ///< BACKOFF reverses this far
  double cruise_speed_mps = 0.08;        ///< APPROACH / SEARCH forward speed
  double push_speed_mps = 0.06;          ///< pushing speed (ALIGN and COOPERATIVE)
  double creep_speed_mps = 0.02;         ///< REPOSITION creep speed
  double turn_speed_mps = 0.04;          ///< wheel speed when turning in place
  double steer_gain = 0.6;               ///< APPROACH Braitenberg bias, fraction of cruise speed
  double jerk_pulse_s = 0.3;             ///< length of one JERK wheel pulse
  int jerk_pulses = 4;                   ///< pulses in one JERK
  double search_probe_s = 1.0;           ///< SEARCH: heading probe drive time
  double search_drive_s = 4.0;           ///< SEARCH: forward leg time
  double go_around_distance_m = 0.12;    ///< GO AROUND BOX: distance kept from the box
  double observer_max_age_s = 1.0;       ///< Observer points older than this are stale: stop and wait
  double red_min_fraction = 0.002;       ///< eye: fraction of red pixels that counts as "red seen"
};

/// One parameter's key, bounds and place in BehaviorParams: one table serves every loader.
struct BehaviorParamInfo {
  const char* key;
  double min_value;
  double max_value;
  bool is_integer;
  double BehaviorParams::* real_field;  ///< set when !is_integer
  int BehaviorParams::* int_field;      ///< set when is_integer
  const char* doc;
};

/// The table of all parameters, and its length.
const BehaviorParamInfo* behavior_param_table(std::size_t* count);

/// Finds a parameter by key; nullptr if unknown.
const BehaviorParamInfo* find_behavior_param(const std::string& key);

/// Sets a parameter. Returns an empty string on success, else why not (unknown key, out of
/// range, not an integer).
std::string set_behavior_param(BehaviorParams& params, const std::string& key, double value);

/// Cross-field checks (T_min ≤ T_max, I_min ≤ I_max). Empty string if consistent.
std::string check_behavior_params(const BehaviorParams& params);

}  // namespace coop
