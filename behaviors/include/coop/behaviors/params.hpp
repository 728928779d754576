// Behaviour parameters, shared by scenario files and robot files under the same keys. C++14.
#pragma once

#include <cstddef>
#include <string>

namespace coop {

/// Every tunable of the thesis's state machine (docs/behaviors.md). SI units; pixels where the
/// quantity lives in the Observer's image; IR values on the sensor's 0–1023 scale.
struct BehaviorParams {
  double d1d2_threshold_px = 30.0;  ///< Δτ: |D1 − D2| at or below which the box counts as aligned
  double push_gain_s_per_px = 0.01;  ///< k in T = clamp(k·(D1+D2)/2, T_min, T_max)
  double push_min_s = 4.0;           ///< T_min
  double push_max_s = 6.0;           ///< T_max
  double align_push_s = 2.0;         ///< fixed push time of one ALIGN BOX attempt
  double min_ir_threshold = 250.0;   ///< I_min: front IR at which APPROACH hands over to REPOSITION
  double max_ir_threshold = 900.0;   ///< front IR at which the robot is close enough to push
  double ir_diff_threshold = 80.0;   ///< δ: |IR_FL − IR_FR| small enough to be square to the box
  double ir_change_threshold = 120.0;  ///< change of the front IR that means the box moved
  double peer_wait_timeout_s = 15.0;   ///< COOPERATIVE PUSH: wait this long for the peer
  double reposition_timeout_s = 10.0;  ///< REPOSITION gives up and backs off after this
  double approach_timeout_s = 30.0;    ///< APPROACH gives up and backs off after this
  double backoff_distance_m = 0.04;    ///< BACKOFF reverses this far
  double cruise_speed_mps = 0.08;      ///< APPROACH / SEARCH forward speed
  double push_speed_mps = 0.06;        ///< pushing speed (ALIGN and COOPERATIVE)
  double creep_speed_mps = 0.02;       ///< REPOSITION creep speed
  double turn_speed_mps = 0.04;        ///< wheel speed when turning in place
  double steer_gain = 0.6;             ///< APPROACH Braitenberg bias, fraction of cruise speed
  /// BACKOFF, no red seen at backoff_distance_m: reverse up to this much farther while looking
  /// for it (the thesis backs off "to see the box again"); 0: look only once, then SEARCH.
  double backoff_look_m = 0.0;
  /// Length of one JERK wheel pulse. Under the Khepera's speed-profile ramp (0.20 m/s²) a
  /// ±turn_speed_mps swing takes 0.4 s: a shorter pulse never reverses the wheels.
  double jerk_pulse_s = 0.4;
  int jerk_pulses = 4;                 ///< pulses in one JERK
  double search_probe_s = 1.0;         ///< SEARCH: heading probe drive time
  double search_drive_s = 4.0;         ///< SEARCH: forward leg time
  double go_around_distance_m = 0.06;  ///< GO AROUND BOX: distance kept from the box (IR ≈ 380)
  double observer_max_age_s = 1.0;     ///< Observer points older than this are stale: stop and wait
  double red_min_fraction = 0.002;     ///< eye: fraction of red pixels that counts as "red seen"

  // Added by the behaviours work (the thesis leaves these open).
  double wheel_base_m = 0.1054;          ///< axle length, for timed spins (Khepera IV: 105.4 mm)
  double red_hue_tolerance_rad = 0.349;  ///< eye: |hue| ≤ this counts as red (20°, as the Observer)
  double red_min_saturation = 0.47;      ///< eye: HSV saturation 0–1 a red pixel needs
  double red_min_value = 0.27;           ///< eye: HSV value 0–1 a red pixel needs
  double eye_centre_band = 0.15;  ///< eye: |blob column| ≤ this (−1 left … +1 right) is "centre"
  double dark_max_value = 0.08;  ///< eye: mean value 0–1 below which the frame is blind
  double red_lost_s = 0.5;       ///< APPROACH: red gone this long → SEARCH
  double search_heading_tolerance_rad = 0.35;  ///< SEARCH: bearing error small enough to drive on
  double search_min_move_px = 4.0;     ///< SEARCH: displacement needed to trust a heading estimate
  double wrong_side_margin_px = 10.0;  ///< wrong-side test: goal this far off the box axis, pixels
  double ir_hysteresis = 30.0;         ///< READY TO PUSH stays docked within this IR slack
  double ir_edge_level = 130.0;        ///< a diagonal IR below this sees past the box's end
  double ir_edge_max_diagonal =
      550.0;  ///< docked at the box's end: the other diagonal at most this
  /// Docked needs a diagonal at least this high (a flat face within about 10 cm): pressed
  /// against the round peer both diagonals read near the floor baseline (about 90).
  double ir_face_min_diagonal = 200.0;
  double reposition_pulse_s = 0.15;  ///< REPOSITION: one squaring turn pulse
  /// REPOSITION creep: steering u = clamp((FL − FR) / creep_steer_ir_span, ±creep_steer_max);
  /// the wheels run at creep_speed_mps · (1 ∓ u). The span is in IR units, u a fraction.
  double creep_steer_ir_span = 1000.0;
  double creep_steer_max = 0.5;
  /// REPOSITION squaring: a turn pulse lasts reposition_pulse_s · clamp(|FL − FR| /
  /// square_pulse_ir_span, square_pulse_min_fraction, 1): shorter near square, so the robot
  /// does not swing past the band. The span is in IR units.
  double square_pulse_ir_span = 500.0;
  double square_pulse_min_fraction = 0.3;
  double settle_s = 0.5;         ///< after a push: let the box stop before reading the Observer
  double observer_wait_s = 5.0;  ///< wait this long for valid Observer points, then give up
  double align_yield_s = 3.0;    ///< ALIGN: after yielding, leave the peer this long to start
  double progress_min_px = 2.0;  ///< change of Δ or box distance that counts as progress, pixels
  int backoff_stuck_count = 3;   ///< BACKOFFs in a row (no docking between) that lead to JERK
  /// COOPERATIVE PUSHes in a row without progress after which the robot backs off to look
  /// again (a robot on the wrong side, or a stuck box), instead of docking and pushing again.
  int stalled_push_limit = 2;
  /// 1: after every COOPERATIVE PUSH that made progress, BACKOFF and dock again before the next
  /// (the thesis's loop: in contact the eye is blind, so the robot backs off to see the box
  /// again); 0: stay docked and push again at once; 2: back off only when needed: not docked
  /// square by the IR, or not at an end of the box by the Observer (`backoff_end_fraction`).
  int backoff_after_push = 0;
  /// With backoff_after_push 2: a robot whose Observer point projects onto the marker line
  /// within this fraction of the marker separation from either marker is at an end.
  double backoff_end_fraction = 0.3;
  /// 1: remember a wrong-end ALIGN push (the thesis's future work): while the box is tilted
  /// the same way (sign of D1 − D2) the robot leaves the next ALIGN turn to its peer once,
  /// then tries again; forgotten after GO AROUND BOX and a COOPERATIVE PUSH. 0: the thesis.
  int remember_wrong_end = 0;
  /// 1: REPOSITION that meets a narrow obstacle while the Observer puts the robot beyond one of
  /// the box's ends (the end face, narrower than the robot, cannot be docked at) goes round the
  /// box (GO AROUND BOX) to a long face instead of backing off to re-approach the same end.
  /// 0: BACKOFF (the thesis's "narrow obstacle").
  int narrow_end_go_around = 0;
  /// 1: an ALIGN push that did not shrink Δ yields to the peer for `align_yield_s` from when
  /// the robot is docked again (READY TO PUSH → ALIGN BOX), so the peer really has its turn;
  /// 0: from the yield itself, which the BACKOFF and re-dock after the push use up.
  int align_yield_docked = 0;
  /// 1: docked, READY TO PUSH that has backed off for "no Observer points" `backoff_stuck_count`
  /// times in a row (a marker stays hidden: the box lies end-on to the camera) makes one ALIGN
  /// push by trial, as ALIGN does (SPEC §5: aligning is by trial and error), to turn the box
  /// into a pose the Observer can see; the peer's turn and hold-off are kept. 0: back off again.
  int unseen_box_trial_push = 0;
  /// 1: docked, READY TO PUSH backs off when the Observer puts the peer between the robot and
  /// the box (SPEC §5: BACKOFF "to make sure it is not the peer ahead"; the IR took the peer's
  /// back for the box's face). 0: the IR's word stands.
  int peer_ahead_backoff = 0;
  /// What a robot does when the Observer's points go stale (the thesis's future work,
  /// docs/future-work.md): 0 stops and waits for them (the thesis); 1 carries on with its own
  /// eye and IR, keeping the last good Δ decision: it re-docks and pushes together with its peer
  /// as long as that decision was "aligned", and stops where the Observer is indispensable
  /// (ALIGN BOX, GO AROUND BOX, a last Δ above Δτ). Fresh points end it.
  int observer_fallback = 0;
  /// observer_fallback 1: carry on without the Observer at most this long, then stop and wait
  /// (the robots cannot tell where the box is going: a bound on how far they push it blind).
  double observer_fallback_max_s = 300.0;
  double go_around_timeout_s = 60.0;  ///< GO AROUND BOX gives up (→ SEARCH) after this
  double go_around_extra_s =
      3.0;  ///< GO AROUND BOX: keep following this long once on the right side
  double go_around_lost_s = 6.0;  ///< GO AROUND BOX: box out of IR range this long → SEARCH
  /// GO AROUND BOX: the box is out of IR range beyond this multiple of go_around_distance_m.
  double go_around_lost_ratio = 2.5;
  double go_around_speed_fraction = 0.5;  ///< GO AROUND BOX speed, fraction of cruise_speed_mps
  /// GO AROUND BOX wall following: the largest steering, fraction of the go-around speed.
  double go_around_steer_max = 0.8;
  /// GO AROUND BOX, side lost: the right wheel runs at this fraction of the go-around speed (an
  /// arc right around the box's end).
  double go_around_arc_fraction = 0.25;
  /// A peer's flag not heard for this long counts as INACTIVE: a silent peer (lost datagrams, a
  /// dead robot) can never hold us waiting as ACTIVE or lure us into pushing as WAITING.
  double peer_max_age_s = 1.0;
  /// COOPERATIVE PUSH starts when this many robots, ourselves included, are WAITING (a k-of-N
  /// vote; stale peers do not count). 0: when every peer heard is WAITING (the thesis's rule).
  int push_vote_k = 0;
  /// GO AROUND BOX: farther from the box centroid than this many marker separations (Observer
  /// image) means the robot is following a wall, not the box → SEARCH.
  double go_around_max_range = 1.0;
};

/// One parameter's key, bounds and place in BehaviorParams: one table serves every loader.
struct BehaviorParamInfo {
  const char* key;
  double min_value;
  double max_value;
  bool is_integer;
  double BehaviorParams::*real_field;  ///< set when !is_integer
  int BehaviorParams::*int_field;      ///< set when is_integer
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
