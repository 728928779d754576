// The thesis's behaviour-based state machine for one robot. C++14; sees only platform/.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "coop/behaviors/box_math.hpp"
#include "coop/behaviors/params.hpp"
#include "coop/behaviors/red_blob.hpp"
#include "coop/platform/robot.hpp"

namespace coop {

enum class BehaviorState : std::uint8_t {
  kSearch,
  kApproach,
  kReposition,
  kReadyToPush,
  kAlignBox,
  kCooperativePush,
  kBackoff,
  kGoAround,
  kJerk,
  kStopped,  ///< waiting for fresh Observer data (stale feed)
};
constexpr int kBehaviorStateCount = 10;

const char* to_string(BehaviorState state);
const char* to_string(Status status);

/// One logged transition: when, from, to, and the stimulus that caused it.
struct Transition {
  double time_s;
  BehaviorState from;
  BehaviorState to;
  std::string stimulus;
};

class Controller {
 public:
  /// `seed` drives the controller's own random choices (SEARCH's probe direction), so a trial
  /// is reproducible. `initial` lets experiments A–D start docked (READY TO PUSH / REPOSITION).
  Controller(const BehaviorParams& params, int robot_id, std::uint64_t seed,
             BehaviorState initial = BehaviorState::kSearch);

  /// One control tick at time `now_s` (seconds, the platform's clock, non-decreasing):
  /// reads the robot's sensors, updates the state machine, commands the wheels. Never blocks.
  void tick(double now_s, Robot& robot);

  BehaviorState state() const;
  Status status() const;  ///< our coordination flag as last published
  const std::vector<Transition>& transitions() const;
  /// Seconds spent in each state so far, indexed by BehaviorState.
  const std::vector<double>& time_in_state_s() const;

  /// D1, D2 and Δ as last computed from the Observer's points (for logs).
  const BoxMeasure& last_measure() const { return measure_; }
  /// The push duration T of the last COOPERATIVE PUSH, seconds (0 before the first).
  double last_push_duration_s() const { return last_push_s_; }
  /// The eye's last red-blob result.
  const RedBlob& last_blob() const { return blob_; }
  /// BACKOFFs in a row since the robot last docked (READY TO PUSH).
  int backoff_streak() const { return backoff_streak_; }
  /// SEARCH's last heading estimate, radians in Observer image axes (atan2(dy, dx), y down);
  /// meaningful only when search_heading_known().
  double search_heading_image_rad() const { return heading_img_rad_; }
  bool search_heading_known() const { return heading_known_; }
  /// The wheel command of the last tick, m/s.
  double command_left_mps() const { return cmd_left_mps_; }
  double command_right_mps() const { return cmd_right_mps_; }
  /// Times a peer's flag went stale (older than peer_max_age_s) and was taken as INACTIVE.
  int peer_flags_expired() const { return peer_flags_expired_; }

 private:
  // Steps inside a state; each has a deadline on the passed-in clock.
  enum class Phase : std::uint8_t {
    kMain,
    kSpin,
    kStraight,
    kPulse,
    kPush,
    kSettle,
    kWait,
    kTurnIn,
    kSquare
  };

  void sense(double now_s, Robot& robot);
  void expire_stale_peers(double now_s);
  void enter(BehaviorState next, const char* stimulus, double now_s, bool resuming = false);
  void drive(double left_mps, double right_mps);
  void spin(double ccw_rad, double now_s);  ///< timed spin in place, sets the phase deadline

  void tick_search(double now_s);
  void tick_approach(double now_s);
  void tick_reposition(double now_s);
  enum class Squaring : std::uint8_t { kMoving, kDocked, kNotAFace };
  /// One step of creeping up to the box and squaring up to its face (REPOSITION, and ALIGN
  /// between its pushes); its own phase, so a state can square up inside one of its steps.
  Squaring square_up(double now_s);
  void tick_ready(double now_s);
  void tick_align(double now_s);
  void start_align_push(double now_s);
  void align_square_up(double now_s);  ///< ALIGN between pushes: square up, then push again
  void tick_cooperative(double now_s);
  void cooperative_push_done(double now_s);  ///< after a push: again, READY, or BACKOFF
  bool memory_says_wrong_end();  ///< remember_wrong_end: leave this ALIGN turn to the peer?
  void forget_wrong_end();
  bool backoff_after_this_push() const;
  void tick_backoff(double now_s);
  void tick_go_around(double now_s);
  void tick_jerk(double now_s);
  void tick_stopped(double now_s);

  void search_random_spin(double now_s);
  void search_end_leg(double now_s);
  void search_start_leg(double duration_s, double now_s);
  bool box_found_decide(double now_s);  ///< red (re)found: picks GO AROUND or APPROACH

  // Queries on this tick's readings.
  int ir_front() const;
  int ir_front_max() const;  ///< largest of front-left, front and front-right
  int ir_diff() const;       ///< IR_FL − IR_FR
  /// IR_FRONT > max and |IR_FL − IR_FR| ≤ δ (or a diagonal sees past the box's end); `slack`
  /// widens both bands (hysteresis once docked).
  bool docked(double slack = 0.0) const;
  /// Front against something, no diagonal on a flat face, one diagonal above the floor: the box's
  /// end met at a slant (against the round peer both diagonals read the floor).
  bool grazing_box_end() const;
  /// A diagonal sees a flat face: against the round peer (or a post) both diagonals read
  /// near the floor baseline although the front sensor is pressed against it.
  bool facing_flat_face() const;
  void save_ir_baseline();
  bool box_moved() const;  ///< a front IR changed by more than ir_change_threshold
  bool any_peer(Status status) const;
  bool all_peers(Status status) const;
  bool lower_id_peer_active() const;
  bool settled(double now_s) const;  ///< settle time over and a fresh valid Observer frame

  BehaviorParams params_;
  RedBlobConfig blob_config_;
  int robot_id_;
  SplitMix64 rng_;

  BehaviorState state_;
  BehaviorState resume_state_;
  Status status_ = Status::kInactive;
  std::vector<Transition> transitions_;
  std::vector<double> time_in_state_s_;
  bool ticked_ = false;
  double last_tick_s_ = 0.0;

  // This tick's readings.
  ObserverPoints points_;
  bool observer_fresh_ = false;
  BoxMeasure box_;      ///< this tick's D1, D2, Δ (may be invalid)
  BoxMeasure measure_;  ///< last valid one
  PixelPoint self_;     ///< our top marker in the Observer image
  IrReadings ir_;
  RedBlob blob_;
  std::uint32_t blob_seq_ = 0;
  std::vector<PeerStatus> peers_;
  std::vector<int> stale_peers_;  ///< ids whose flag is stale now
  int peer_flags_expired_ = 0;
  double cmd_left_mps_ = 0.0;
  double cmd_right_mps_ = 0.0;

  // The current state's step.
  Phase phase_ = Phase::kMain;
  double phase_deadline_s_ = 0.0;
  double state_deadline_s_ = 0.0;      ///< the state's timeout
  Phase square_phase_ = Phase::kMain;  ///< square_up's own step
  double square_deadline_s_ = 0.0;
  double entered_s_ = 0.0;

  // Memory across steps.
  BoxMeasure saved_;  ///< D1, D2 saved before a push
  double last_push_s_ = 0.0;
  std::array<int, 3> ir_baseline_{};  ///< front-left, front, front-right
  std::uint32_t push_end_seq_ = 0;
  double push_end_s_ = 0.0;
  int backoff_streak_ = 0;
  int stalled_pushes_ = 0;  ///< COOPERATIVE PUSHes in a row that made no progress
  /// Sign of D1 − D2 when our ALIGN push last made Δ grow (0: nothing remembered), and
  /// whether we have already left one turn to the peer because of it.
  int wrong_end_sign_ = 0;
  bool left_turn_for_memory_ = false;
  double last_red_s_ = 0.0;
  double yield_until_s_ = -1.0;
  int jerk_index_ = 0;

  // SEARCH.
  PixelPoint leg_start_;
  double leg_s_ = 0.0;
  double heading_img_rad_ = 0.0;
  bool heading_known_ = false;
  double last_turn_img_rad_ = 0.0;
  /// Robot CCW rotation per radian of image angle: −1 for an unmirrored overhead view (y down);
  /// flipped when a turn moves the bearing error the wrong way (turn, check, correct).
  double ccw_per_image_rad_ = -1.0;

  // GO AROUND BOX.
  double ga_correct_since_s_ = -1.0;
  double ga_contact_s_ = 0.0;
};

}  // namespace coop
